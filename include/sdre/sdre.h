/** @file sdre.h @brief Umbrella header of the SDRE core. */
#ifndef SDRE_H
#define SDRE_H
#include "sdre_version.h"
#include "sdre_status.h"
#include "sdre_model.h"
#include "sdre_linalg.h"
#include "sdre_gain.h"
#include "sdre_trajectory.h"
#include "sdre_inverse.h"
#include "sdre_adaptation.h"
#include "sdre_hal.h"
#include "sdre_controller.h"
#endif
