/**
 * @file sdre_sim_campaign.h
 * @brief A fault campaign for soak runs: faults of every detector's kind injected into the rig at
 *        random times from a seed, each held for a random duration, removed, then reset through
 *        sdre_controller_reset() after a random delay (retried while a cause persists). Each
 *        injection must latch its expected fault bits before it is removed; a fault latched while
 *        nothing is injected counts as a false alarm (and is reset).
 *
 * One injection at a time. Time line of one: idle for 2-10 s (uniform), inject for the kind's
 * duration, remove, reset 0.2-1 s later (again every 0.5 s until every bit is cleared, at most
 * SDRE_SIM_CAMPAIGN_RESET_TRIES times), idle again.
 */
#ifndef SDRE_SIM_CAMPAIGN_H
#define SDRE_SIM_CAMPAIGN_H

#include <stdbool.h>
#include <stdint.h>
#include "sdre_controller.h"
#include "sdre_sim_prng.h"
#include "sdre_sim_rig.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The kinds of injection, one or more per detector. */
typedef enum sdre_sim_campaign_kind {
    SDRE_SIM_CAMPAIGN_POSITION_STUCK = 0,   /**< position reading frozen: POSITION_FROZEN */
    SDRE_SIM_CAMPAIGN_PRESSURE_A_STUCK,     /**< PRESSURE_A_FROZEN */
    SDRE_SIM_CAMPAIGN_PRESSURE_B_STUCK,     /**< PRESSURE_B_FROZEN */
    SDRE_SIM_CAMPAIGN_SPOOL_STUCK,          /**< SPOOL_FROZEN */
    SDRE_SIM_CAMPAIGN_POSITION_JUMP,        /**< position reading steps by 5 mm:
                                                 POSITION_RESIDUAL */
    SDRE_SIM_CAMPAIGN_POSITION_DRIFT,       /**< position reading drifts at 0.1 m/s:
                                                 POSITION_RESIDUAL */
    SDRE_SIM_CAMPAIGN_POSITION_NAN,         /**< POSITION_SENSOR */
    SDRE_SIM_CAMPAIGN_PRESSURE_B_RAIL,      /**< PRESSURE_B */
    SDRE_SIM_CAMPAIGN_SPOOL_RAIL,           /**< SPOOL_SENSOR */
    SDRE_SIM_CAMPAIGN_READ_DROPOUT,         /**< HAL_READ */
    SDRE_SIM_CAMPAIGN_READ_OVERRUN,         /**< OVERRUN */
    SDRE_SIM_CAMPAIGN_WRITE_ERROR,          /**< HAL_WRITE */
    SDRE_SIM_CAMPAIGN_ESTOP,                /**< ESTOP */
    SDRE_SIM_CAMPAIGN_VALVE_DEAD,           /**< valve input 0 V for 1.5 s: FOLLOWING_ERROR and
                                                 COMMAND_LIMIT */
    SDRE_SIM_CAMPAIGN_LOAD_PRESSURE,        /**< chamber A reading ramps up at 4 V/s (16 MPa/s):
                                                 LOAD_PRESSURE */
    SDRE_SIM_CAMPAIGN_STROKE,               /**< position reading steps to 0.195 m:
                                                 STROKE_LIMIT */
    SDRE_SIM_CAMPAIGN_SETPOINT_NAN,         /**< SETPOINT */
    SDRE_SIM_CAMPAIGN_CLOCK_STUCK,          /**< TIME */
    SDRE_SIM_CAMPAIGN_KIND_COUNT
} sdre_sim_campaign_kind;

/** Resets tried after one removal before the campaign counts it as stuck and clears by force. */
#define SDRE_SIM_CAMPAIGN_RESET_TRIES 20u

/** Campaign state and results. Zero-initialised means off. */
typedef struct sdre_sim_campaign {
    bool enabled;
    sdre_sim_prng prng;
    int stage;                        /**< 0 idle, 1 injected, 2 waiting for the reset */
    sdre_sim_campaign_kind kind;      /**< the current injection */
    uint32_t expected;                /**< its fault bits, all of which must latch */
    double next_s;                    /**< time of the next step of the stage (s) */
    double inject_s;                  /**< when the current injection began (s) */
    bool detected;                    /**< the current injection's bits have all latched */
    uint32_t tries;                   /**< resets tried since the removal */
    /* results */
    uint32_t injected;                /**< injections */
    uint32_t detected_count;          /**< injections whose bits all latched in time */
    uint32_t missed;                  /**< injections removed before their bits latched */
    uint32_t missed_kinds;            /**< bit k: kind k was missed at least once */
    uint32_t false_alarms;            /**< faults latched while nothing was injected */
    uint32_t false_alarm_faults;      /**< their bits */
    uint32_t resets;                  /**< sdre_controller_reset() calls */
    uint32_t resets_refused;          /**< calls that kept a bit latched (cause still there) */
    uint32_t forced_clears;           /**< removals after which every reset was refused */
    uint32_t per_kind[SDRE_SIM_CAMPAIGN_KIND_COUNT];       /**< injections per kind */
    double max_latency_s[SDRE_SIM_CAMPAIGN_KIND_COUNT];    /**< worst detection latency (s) */
} sdre_sim_campaign;

/** @brief Start a campaign seeded with @p seed, first injection 2-10 s after @p t0_s. */
void sdre_sim_campaign_start(sdre_sim_campaign *c, uint64_t seed, double t0_s);

/** @brief Before the controller's tick at @p t_s: inject or remove into @p rig; @p setpoint
 *         and @p time_s are the tick's, which the setpoint and clock kinds alter through the
 *         rig's setpoint_fault and clock_fault. */
void sdre_sim_campaign_before(sdre_sim_campaign *c, sdre_sim_rig *rig, double t_s);

/** @brief After the controller's tick: note detection from @p faults (latched bits), and reset
 *         @p ctl when it is time. */
void sdre_sim_campaign_after(sdre_sim_campaign *c, sdre_controller *ctl, double t_s,
                             uint32_t faults);

/** @brief Stable name of a kind ("position_stuck", ...); "unknown" outside the enum. */
const char *sdre_sim_campaign_kind_name(sdre_sim_campaign_kind kind);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SIM_CAMPAIGN_H */
