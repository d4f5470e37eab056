/**
 * @file fake_controller.h
 * @brief Stand-in for sdre_controller.c in the DS1103 program tests: follows the contract of
 *        sdre_controller.h (HAL error or overrun, E-stop, injected faults latch; a latched fault
 *        commands valve_safe_V; E-stop also drops the enable) and records what it was given.
 *        Its report carries the readings calibrated as the default rig's (0.02 m/V,
 *        4e6 Pa/V, 1 V/V) and the estimated state the test sets.
 */
#ifndef SDRE_FAKE_CONTROLLER_H
#define SDRE_FAKE_CONTROLLER_H

#include "sdre_controller.h"

#define FAKE_TIMES_KEPT 4096u

typedef struct fake_controller_state {
    /* set by the test */
    sdre_status init_status;      /* what sdre_controller_init returns */
    double command_V;             /* command while no fault is latched (V) */
    int command_enable;           /* enable while no fault is latched */
    int ignore_faults;            /* a broken controller: never commands the safe value */
    uint32_t inject_faults;       /* fault bits latched at the next step */
    double report_state[SDRE_MODEL_N]; /* estimated state put into every report */
    /* recorded */
    unsigned long steps;
    unsigned long inits;
    double times[FAKE_TIMES_KEPT];  /* time_s of the first steps */
    double last_time_s;
    int times_strictly_increasing;
    int times_exact;              /* every time_s == k * 1e-3 bit for bit, k = step index */
    double max_dev_from_k_over_1000; /* max |time_s - k / 1000.0| (s) */
    unsigned long setpoints_given;
    sdre_setpoint last_setpoint;
    sdre_hal_status last_read_status;
    sdre_hal_status last_write_status;
    unsigned long overrun_reads;
    sdre_hal_inputs last_inputs;
    unsigned long offset_calls;   /* sdre_controller_set_command_offset calls */
    double last_offset_V;         /* the offset of the last call (V) */
    double offset_at_step_V;      /* the offset the controller held at the last step (V) */
    int last_step_had_setpoint;   /* the last step got a setpoint (not NULL) */
} fake_controller_state;

extern fake_controller_state fake_controller;

/** @brief Defaults: init SDRE_OK, command 0 V enabled, nothing recorded. */
void fake_controller_reset(void);

#endif
