/**
 * @file sdre_controller.h
 * @brief The 1 kHz SDRE position controller: one sdre_controller_step() per tick.
 *
 * A tick is a pipeline of stages, each a module of its own (docs/design.md section 6):
 *
 *   acquisition  HAL read (V), calibration (SI), validity window per sensor
 *                (firmware/sdre_acquisition.c)
 *   estimation   SVFs for y, ydot and ve, vedot, low-pass for P_L, priming
 *                (sdre_estimator.h, firmware/sdre_estimator.c)
 *   reference    the demand from the setpoint: x_d = [ydot_d, y_d, 0, 0, 0] and u_ff = 0 (paper
 *                mode), or the model inverse's x_d and u_ff (tracking mode)
 *                (firmware/sdre_demand.c)
 *   law          SDC model -> gain K(x), the last valid one held on a non-OK status
 *                -> u = u_ff - K (x - x_d) (+ optional dead-band inverse) -> DAC limits
 *                (firmware/sdre_law.c)
 *   supervisor   time, E-stop, stroke limit, frozen-position plausibility, fault latch, safe
 *                command (firmware/sdre_supervisor.c)
 *   -> HAL write (V); the report is filled once, at the end, from the stages' results.
 *
 * Estimation: position and spool LVDT each pass a critically damped second-order state-variable
 * filter (SVF) discretised exactly for the tick with a first-order hold; its two states are the
 * filtered signal and its derivative, so ydot and vedot come out band-limited (noise gain bounded
 * by the bandwidth) instead of from a raw difference quotient, and a ramp's rate is exact.
 * P_L = P_A - P_B passes a first-order low-pass.
 *
 * Gain policy: when the gain is not SDRE_OK (the spool crosses the dead band twice per motion
 * cycle, so SDRE_NOT_STABILIZABLE is routine) the last valid gain is held and counted; the first
 * one is computed at init at the configured nominal state.
 *
 * Faults: a reading that is NaN, outside its ADC window or outside its sensor's range, a HAL
 * error or overrun, a non-monotonic time, the soft stroke limit, or the E-stop latch a fault bit;
 * so does a position transducer that freezes: the model's flow speed Psi(ve) ve
 * sqrt(P_s - |P_L|) / A_p stays above cfg.plausibility_speed_m_s while the estimated ydot stays
 * below cfg.plausibility_ratio of it for cfg.plausibility_ticks ticks. (A piston that is really
 * blocked builds pressure to P_s within milliseconds, which closes the flow and the check.)
 * Further detectors (docs/faults.md): a reading that stops changing by half an LSB (frozen), the
 * position reading's motion against the motion the flow implies (residual: a jump or a drift),
 * and limits on position, following error, load pressure and command, each with a configurable
 * sdre_fault_action. While a fault whose action is SDRE_ACTION_SAFE or SDRE_ACTION_VALVE_OFF is
 * latched the valve is commanded to its safe value (spool centred, no flow) and nothing measured
 * reaches the gain or the DAC; E-stop also drops the valve enable. sdre_controller_reset() clears
 * the faults whose cause has gone and starts the start-up sequence again (hold the measured
 * position, then approach the setpoint without a jump).
 */
#ifndef SDRE_CONTROLLER_H
#define SDRE_CONTROLLER_H

#include <stdint.h>
#include <stdbool.h>
#include "sdre_status.h"
#include "sdre_model.h"
#include "sdre_gain.h"
#include "sdre_hal.h"
#include "sdre_inverse.h"
#include "sdre_adaptation.h"
#include "sdre_estimator.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Fault bits (sdre_controller::faults_latched, sdre_tick_report::faults). */
enum {
    SDRE_FAULT_POSITION_SENSOR = 1u << 0, /**< position reading invalid */
    SDRE_FAULT_PRESSURE_A = 1u << 1,      /**< chamber A reading invalid */
    SDRE_FAULT_PRESSURE_B = 1u << 2,      /**< chamber B reading invalid */
    SDRE_FAULT_SPOOL_SENSOR = 1u << 3,    /**< spool LVDT reading invalid */
    SDRE_FAULT_HAL_READ = 1u << 4,        /**< backend could not read */
    SDRE_FAULT_HAL_WRITE = 1u << 5,       /**< backend could not write */
    SDRE_FAULT_OVERRUN = 1u << 6,         /**< real-time frame overrun */
    SDRE_FAULT_ESTOP = 1u << 7,           /**< E-stop pressed */
    SDRE_FAULT_STROKE_LIMIT = 0x100u,    /**< |y| beyond the soft stroke limit */
    SDRE_FAULT_TIME = 0x200u,            /**< time not finite or not increasing */
    SDRE_FAULT_SETPOINT = 0x400u,       /**< setpoint not finite or outside the stroke limit */
    SDRE_FAULT_COMMAND = 0x800u,        /**< the control law produced a non-finite command */
    SDRE_FAULT_POSITION_PLAUSIBILITY = 0x1000u, /**< the valve passes flow but the position
                                                      does not move: a frozen position
                                                      transducer */
    SDRE_FAULT_POSITION_FROZEN = 0x2000u,   /**< position reading has not changed by
                                                  cfg.frozen_change_V for cfg.frozen_ticks */
    SDRE_FAULT_PRESSURE_A_FROZEN = 0x4000u, /**< the same for chamber A */
    SDRE_FAULT_PRESSURE_B_FROZEN = 0x8000u, /**< the same for chamber B */
    SDRE_FAULT_SPOOL_FROZEN = 0x10000u,      /**< the same for the spool LVDT */
    SDRE_FAULT_POSITION_RESIDUAL = 0x20000u, /**< the position reading's motion departs from the
                                                  flow the valve and pressures imply (a jump or
                                                  a drift of the reading) */
    SDRE_FAULT_FOLLOWING_ERROR = 0x40000u,   /**< |y - y_d| above cfg.following_error_m */
    SDRE_FAULT_LOAD_PRESSURE = 0x80000u,     /**< |P_L| above cfg.load_pressure_limit_Pa */
    SDRE_FAULT_COMMAND_LIMIT = 0x100000u      /**< |u| before limits above cfg.command_limit_V */
};

/** Number of fault bits (SDRE_FAULT_* are the bits 0 .. SDRE_FAULT_COUNT - 1; from bit 8 on they
 *  are written in hex, so that no constant shifts 1u by more than its essential width). */
#define SDRE_FAULT_COUNT 21u

/** What the controller does while a fault is latched. Sensor, HAL, time, setpoint, command and
 *  plausibility faults always act as SDRE_ACTION_SAFE (nothing measured can be trusted, so no
 *  closed loop), the E-stop as SDRE_ACTION_VALVE_OFF; the four limit detectors take the action
 *  of their configuration field. With several faults latched the most severe (highest) acts. */
typedef enum sdre_fault_action {
    SDRE_ACTION_INDICATE = 0, /**< report the fault (latched bit) and keep controlling */
    SDRE_ACTION_HOLD = 1,     /**< closed-loop hold of the position estimated when it latched */
    SDRE_ACTION_STOP = 2,     /**< controlled stop: the reference decelerates from its speed at
                                   cfg.stop_deceleration_m_s2 to rest, then holds */
    SDRE_ACTION_SAFE = 3,     /**< safe command cfg.valve_safe_V (spool centred, no flow), valve
                                   enabled, no closed loop */
    SDRE_ACTION_VALVE_OFF = 4 /**< safe command and valve enable off (hydraulics off at the
                                   valve) */
} sdre_fault_action;

/** Where the supervisor's reference sequence is (sdre_supervisor_state::phase). */
typedef enum sdre_supervisor_phase {
    SDRE_PHASE_STARTUP_HOLD = 0, /**< after init or a reset: hold the measured position for
                                      cfg.startup_hold_s */
    SDRE_PHASE_APPROACH = 1,     /**< reference = setpoint + an offset that shrinks to 0 at
                                      cfg.startup_speed_m_s: no jump when following starts */
    SDRE_PHASE_FOLLOW = 2,       /**< the setpoint as given */
    SDRE_PHASE_HOLD = 3,         /**< a HOLD-action fault: hold hold_position_m */
    SDRE_PHASE_STOP = 4          /**< a STOP-action fault: ramp to rest, then hold */
} sdre_supervisor_phase;

/** The frozen-reading channels, in the order of sdre_supervisor_state::frozen_run. */
enum { SDRE_CHANNEL_POSITION = 0, SDRE_CHANNEL_PRESSURE_A = 1, SDRE_CHANNEL_PRESSURE_B = 2,
       SDRE_CHANNEL_SPOOL = 3, SDRE_CHANNEL_COUNT = 4 };

/** The supervisor's memory (a field of sdre_controller; read-only for the caller). */
typedef struct sdre_supervisor_state {
    double frozen_anchor_SI[SDRE_CHANNEL_COUNT]; /**< reading at the start of each channel's
                                                      current run without change (SI) */
    uint32_t frozen_run[SDRE_CHANNEL_COUNT];      /**< ticks since the reading last changed by
                                                      cfg.frozen_change_V (capped) */
    bool frozen_primed[SDRE_CHANNEL_COUNT];       /**< the channel's anchor holds a reading */
    double residual_fast_m;      /**< the last short block's residual: the position reading's
                                      motion beyond the interval the flow implies (m) */
    double residual_slow_decay;  /**< the forgetting of one long block,
                                      exp(-block / cfg.residual_slow_tau_s) (-) */
    double residual_slow_m;      /**< the long blocks' residuals summed with forgetting over
                                      cfg.residual_slow_tau_s (m) */
    double block_start_position_m[2]; /**< position reading at the start of the current short
                                           and long block (m) */
    double block_lo_m[2];        /**< flow-implied motion in each block so far, least (m) */
    double block_hi_m[2];        /**< ... most (m) */
    uint32_t block_ticks[2];     /**< ticks in each current block */
    bool residual_fault;         /**< the last block's verdict */
    double last_load_pressure_Pa; /**< previous raw P_A - P_B (Pa) */
    double last_flow_lo_m_s;     /**< previous flow-speed interval, lower end (m/s) */
    double last_flow_hi_m_s;     /**< ... upper end (m/s) */
    bool residual_primed;        /**< the three "last" fields hold a tick */
    uint32_t following_run;      /**< consecutive ticks beyond cfg.following_error_m */
    uint32_t pressure_run;       /**< consecutive ticks beyond cfg.load_pressure_limit_Pa */
    uint32_t command_run;        /**< consecutive ticks beyond cfg.command_limit_V */
    uint32_t active;             /**< SDRE_FAULT_* whose cause held on the last tick (what
                                      sdre_controller_reset() keeps latched) */
    sdre_supervisor_phase phase; /**< reference sequence */
    double phase_time_s;         /**< time spent in STARTUP_HOLD (s) */
    double hold_position_m;      /**< held position (m): STARTUP_HOLD, HOLD, end of STOP */
    double approach_offset_m;    /**< APPROACH: reference minus setpoint (m) */
    double stop_position_m;      /**< STOP: the ramp's position (m) */
    double stop_velocity_m_s;    /**< STOP: the ramp's speed (m/s) */
    double last_reference_m;     /**< last reference position handed to the law (m) */
    double last_reference_m_s;   /**< its velocity (m/s) */
    bool has_reference;          /**< last_reference_* hold a tick */
    bool hold_pending;           /**< STARTUP_HOLD: hold_position_m is taken from the next
                                      estimate (after init, after a reset from SAFE) */
    double last_command_V;       /**< last command written (V), for the slew-rate limit */
    bool has_command;            /**< last_command_V holds a command of the law */
} sdre_supervisor_state;

/** Calibration and validity window of one analogue input: SI = offset + scale * volts. */
typedef struct sdre_sensor_cal {
    double scale_SI_per_V; /**< sensitivity (SI unit per V) */
    double offset_SI;      /**< SI value at 0 V */
    double adc_min_V;      /**< lowest plausible reading (V); below: open wire or rail */
    double adc_max_V;      /**< highest plausible reading (V) */
    double min_SI;         /**< sensor range, lower end (SI) */
    double max_SI;         /**< sensor range, upper end (SI) */
} sdre_sensor_cal;

/** The control law of the tick. */
typedef enum sdre_control_mode {
    SDRE_MODE_PAPER = 0,   /**< the paper's law: u = -K(x) (x - x_d), x_d = [ydot_d, y_d, 0, 0, 0]
                                */
    SDRE_MODE_TRACKING = 1 /**< u = u_ff - K(x) (x - x_d) with x_d and u_ff from the model's
                                inverse along the reference (sdre_inverse.h, docs/tracking.md) */
} sdre_control_mode;

/** Controller configuration. sdre_controller_config_default() gives the paper's set-up. */
typedef struct sdre_controller_config {
    sdre_model_params model;      /**< the controller's model of the plant */
    double q;                     /**< position weight, Q = diag(0, q, 0, 0, 0) (V^2/m^2 units of
                                       the cost, with r) */
    double r;                     /**< input weight R = r (> 0) */
    sdre_gain_method method;      /**< gain route (default structured) */
    double tick_s;                /**< control period (s), 1e-3 */
    sdre_sensor_cal position;     /**< position transducer, SI = m */
    sdre_sensor_cal pressure_a;   /**< chamber A, SI = Pa */
    sdre_sensor_cal pressure_b;   /**< chamber B, SI = Pa */
    sdre_sensor_cal spool;        /**< spool LVDT, SI = V of spool position (model units) */
    double position_filter_hz;    /**< SVF bandwidth for y, ydot (Hz) */
    double spool_filter_hz;       /**< SVF bandwidth for ve, vedot (Hz) */
    double pressure_filter_hz;    /**< first-order low-pass for P_L (Hz) */
    double dac_min_V;             /**< DAC range, lower end (V) */
    double dac_max_V;             /**< DAC range, upper end (V) */
    double valve_safe_V;          /**< command that centres the spool: -v_e0 / k_e (V) */
    double stroke_limit_m;        /**< soft stroke limit on |y| (m) */
    double plausibility_speed_m_s; /**< frozen-sensor check: flow speed Q_L/A_p of the model
                                        above which the position must visibly move (m/s);
                                        0 disables the check */
    double plausibility_ratio;    /**< ... "visibly": |ydot estimate| below this fraction of
                                       the flow speed counts as not moving (-) */
    uint32_t plausibility_ticks;  /**< consecutive implausible ticks before the fault latches */
    double frozen_change_V;       /**< frozen reading: a change of at least this (V at the ADC,
                                       converted per channel with its scale) counts as alive;
                                       default half an LSB of a 16-bit +/-10 V ADC */
    uint32_t frozen_ticks;        /**< ticks without such a change before a *_FROZEN fault
                                       latches (0 disables the four checks) */
    uint32_t residual_block_ticks; /**< position residual: the motion of the reading is
                                       compared with the flow over short blocks of this many
                                       ticks (>= 1): a jump shows in one block ... */
    uint32_t residual_drift_block_ticks; /**< ... and over long blocks of this many (>= 1),
                                       whose residuals are summed: a drift shows in the sum */
    double residual_noise_m;      /**< ... the reading's noise allowance per block (m): 3 sigma
                                       of the difference of two readings */
    double residual_slow_tau_s;   /**< ... the long blocks' residuals summed with this
                                       forgetting time (s) */
    double residual_abs_m;        /**< ... fault when |residual| of a block or of the sum
                                       exceeds this (m; 0 disables) */
    double residual_rel;          /**< ... the plant's flow gains and dead-band edges may be off
                                       the model's by this fraction: increments inside the
                                       interval that allows count as explained (-, 0..1) */
    double following_error_m;     /**< |y estimate - y_d| above this (m; 0 disables) ... */
    uint32_t following_error_ticks; /**< ... for this many consecutive ticks: fault */
    sdre_fault_action following_error_action; /**< its action */
    double load_pressure_limit_Pa; /**< |P_L estimate| above this (Pa; 0 disables) ... */
    uint32_t load_pressure_ticks; /**< ... for this many consecutive ticks: fault */
    sdre_fault_action load_pressure_action; /**< its action */
    double command_limit_V;       /**< |u before limits| above this (V; 0 disables) ... */
    uint32_t command_limit_ticks; /**< ... for this many consecutive ticks: fault */
    sdre_fault_action command_limit_action; /**< its action */
    sdre_fault_action stroke_limit_action; /**< action of SDRE_FAULT_STROKE_LIMIT */
    double command_slew_V_per_s;  /**< the law's command changes by at most this per second
                                       (V/s; 0: no limit) */
    double stop_deceleration_m_s2; /**< controlled stop: deceleration of the reference (m/s^2) */
    double startup_hold_s;        /**< start-up: hold the measured position this long (s) */
    double startup_speed_m_s;     /**< start-up: the offset between the held position and the
                                       setpoint closes at this speed (m/s, >= 0; 0: no
                                       approach, the setpoint as soon as the hold ends) */
    double deadband_compensation; /**< fraction (0..1) of the model's dead band added to the
                                       command in the direction the law asks for: 0 is the
                                       paper's law (default); see sdre_controller_step() */
    double deadband_blend_V;      /**< |u| over which the compensation fades in from 0, so
                                       that it does not chatter around u = 0 (V, > 0) */
    double nominal_state[SDRE_MODEL_N]; /**< state of the initial gain (must be stabilizable) */
    sdre_control_mode mode;       /**< SDRE_MODE_PAPER (default) or SDRE_MODE_TRACKING */
    sdre_inverse_config inverse;  /**< tracking: the model inverse's smoothing and limits */
    double feedforward_lead_s;    /**< tracking: u_ff is the inverse this far ahead of the tick
                                       (s, >= 0; default half a tick: the DAC holds the command
                                       for one tick, its mean lies half a tick later) */
    sdre_adaptation_config adaptation; /**< tracking: flow-gain adaptation of the inverse */
    bool force_observer;          /**< tracking: the inverse's load pressure includes the
                                       specimen force estimated from the chamber pressures
                                       (sdre_force_observer, docs/tracking.md); default true */
    double force_observer_hz;     /**< the observer's bandwidth (Hz, > 0, 2 pi f tick < 1);
                                       default 12 */
    double force_observer_stick_m_s; /**< below this estimated speed the observer's friction
                                       may stick (m/s, > 0); default 0.002 */
} sdre_controller_config;

/** The reference of one tick: desired position and its time derivatives. The paper's law uses
 *  position and velocity; the tracking mode all six (0 where a source has no higher ones). */
typedef struct sdre_setpoint {
    double position_m;        /**< y_d (m) */
    double velocity_m_s;      /**< first derivative (m/s) */
    double acceleration_m_s2; /**< second (m/s^2) */
    double jerk_m_s3;         /**< third (m/s^3) */
    double snap_m_s4;         /**< fourth (m/s^4) */
    double crackle_m_s5;      /**< fifth (m/s^5) */
} sdre_setpoint;

/** Sine function generator: y_d = offset + amplitude sin(2 pi f t). */
typedef struct sdre_sine {
    double amplitude_m;  /**< (m) */
    double frequency_hz; /**< (Hz) */
    double offset_m;     /**< (m) */
} sdre_sine;

/** What a tick did. */
typedef enum sdre_tick_outcome {
    SDRE_TICK_CONTROL = 0,   /**< control law applied with a fresh gain */
    SDRE_TICK_HELD_GAIN = 1, /**< control law applied with the last valid gain */
    SDRE_TICK_SAFE = 2       /**< a fault is latched: safe valve command */
} sdre_tick_outcome;

/** Everything a tick computed, for logging. */
typedef struct sdre_tick_report {
    double time_s;                       /**< tick time (s) */
    double position_m;                   /**< calibrated position (m); 0 when invalid */
    double pressure_a_Pa;                /**< calibrated chamber A (Pa); 0 when invalid */
    double pressure_b_Pa;                /**< calibrated chamber B (Pa); 0 when invalid */
    double spool_V;                      /**< calibrated spool position (V); 0 when invalid */
    double state[SDRE_MODEL_N];          /**< estimated state x used by the law; on a safe tick
                                              the last good state */
    double reference[SDRE_MODEL_N];      /**< x_d */
    double gain[SDRE_MODEL_N];           /**< gain applied; on a safe tick the held gain as the
                                              tick found it */
    double u_unlimited_V;                /**< -K (x - x_d) (+ dead-band term) before limits (V);
                                              on a safe tick the safe command */
    double u_V;                          /**< command written (V) */
    sdre_status gain_status;             /**< status of this tick's gain computation;
                                              SDRE_NOT_STABILIZABLE on a safe tick */
    uint32_t faults;                     /**< latched fault bits, after this tick's write */
    sdre_tick_outcome outcome;
    bool saturated;                      /**< the command sent was at a DAC limit (u_V equal
                                              to dac_min_V or dac_max_V, after the slew limit);
                                              false on a safe tick */
    sdre_fault_action action;            /**< the action of the latched faults (INDICATE when
                                              none is latched) */
    sdre_supervisor_phase phase;         /**< the reference sequence after this tick */
    double position_residual_m[2];       /**< position residual: of the last short block, and
                                              the long blocks' sum (m) */
    double specimen_force_estimate_N;    /**< the force the specimen exerts on the rod,
                                              estimated from the chamber pressures and the
                                              position (sdre_force_observer, every mode); on a
                                              tick without valid readings the last estimate; 0
                                              before the first valid reading (N) */
} sdre_tick_report;

/** Ticks the tracking demand remembers. In the tracking mode the feed-forward's lead plus the
 *  lag of the spool's or of the pressure's estimate must stay below SDRE_DEMAND_HISTORY - 1
 *  ticks (sdre_controller_init() refuses it otherwise): at the defaults 2.6 ticks; at 1 kHz
 *  with the default lead a spool filter down to 22 Hz and a pressure filter down to 11 Hz (a
 *  tracking loop's filters sit far above: 150 and 100 Hz). A power of two: the ring's index
 *  arithmetic is a mask, not a division. */
#define SDRE_DEMAND_HISTORY 16u

/** The tracking demand's memory (firmware/sdre_demand.c): what the configuration fixes, and the
 *  model inverse's spool and pressure states of the last SDRE_DEMAND_HISTORY ticks, each the
 *  inverse at its tick plus the feed-forward's lead (the one evaluation of the tick); the
 *  entries at an estimate's lag are interpolated from them. */
typedef struct sdre_demand_memory {
    sdre_inverse_plan inverse_plan; /**< the inverse's constants for the configured model */
    double lag_s[3];           /**< lags of the position, pressure and spool estimates (s) */
    double lead_powers[6];     /**< lead^k / k!: the setpoint's Taylor series at the lead */
    double position_powers[6]; /**< (-lag)^k / k! at the position estimate's lag */
    uint32_t older[2];         /**< pressure, spool: ticks back to the older of the two entries
                                    that bracket the lag */
    double weight[2][4];       /**< pressure, spool: cubic Hermite weights of the older entry's
                                    value and rate and the newer's value and rate */
    double load_pressure_Pa[SDRE_DEMAND_HISTORY];        /**< P_L_d (Pa) */
    double load_pressure_rate_Pa_s[SDRE_DEMAND_HISTORY]; /**< dP_L_d/dt (Pa/s) */
    double spool_V[SDRE_DEMAND_HISTORY];                 /**< ve_d (V) */
    double spool_rate_V_s[SDRE_DEMAND_HISTORY];          /**< dve_d/dt (V/s) */
    double spool_acceleration_V_s2[SDRE_DEMAND_HISTORY]; /**< d2ve_d/dt2 (V/s^2) */
    uint32_t newest;           /**< index of the newest entry */
    bool primed;               /**< the history holds entries (false after init and after a
                                    refused reference: the next entry fills all of it) */
} sdre_demand_memory;

/** Controller state. Caller-owned; treat the fields as read-only. */
typedef struct sdre_controller {
    sdre_controller_config cfg;
    sdre_estimator estimator;            /**< estimation stage: filters, priming */
    double gain[SDRE_MODEL_N];           /**< last valid gain (held by the law) */
    double state[SDRE_MODEL_N];          /**< last good estimated state */
    sdre_gain_ws ws;                     /**< the law's gain workspace */
    sdre_adaptation adaptation;          /**< tracking: the inverse's flow-gain estimates */
    sdre_force_observer force_observer;  /**< the specimen-force estimate */
    sdre_model_params inverse_model;     /**< tracking: the model with the adapted valve
                                              fields (sdre_adaptation_write()) */
    sdre_demand_memory demand;           /**< tracking: the demand's lags and history */
    /* The supervisor's memory. */
    double last_time_s;                  /**< last accepted tick time (s) */
    bool has_time;                       /**< last_time_s holds an accepted time */
    uint32_t faults_latched;             /**< SDRE_FAULT_* bits, latched until
                                              sdre_controller_clear_faults() */
    uint32_t implausible_ticks;          /**< current run of frozen-position evidence */
    sdre_supervisor_state sup;           /**< the other detectors' memory, the reference
                                              sequence (start-up, hold, stop), the slew limit */
    /* Counters since init. */
    uint32_t ticks;                      /**< ticks stepped */
    uint32_t gain_holds;                 /**< ticks that used a held gain */
    uint32_t gain_failures;              /**< of those, ticks whose gain failed for a reason
                                              other than SDRE_NOT_STABILIZABLE */
    uint32_t fault_ticks;                /**< ticks in the safe state */
    uint32_t saturated_ticks;            /**< ticks whose command was at a DAC limit
                                              (sdre_tick_report::saturated) */
    double command_offset_V;             /**< added to the law's command before the limits
                                              (V; 0 after init): the commissioning profile's
                                              command chirp, sdre_controller_set_command_offset() */
} sdre_controller;

/** @brief The paper's set-up: default model, q = 1e6, r = 1, 160 Hz position filter (chosen in
 *         docs/sil.md), 1 kHz, +/-10 V sensors and DAC. */
void sdre_controller_config_default(sdre_controller_config *cfg);

/**
 * @brief Initialise @p c from @p cfg (copied) and compute the initial gain at cfg->nominal_state.
 * @return SDRE_OK; SDRE_INVALID_INPUT for NULL or an inconsistent configuration (bad model,
 *         r <= 0, q < 0, tick <= 0, filter bandwidths not in (0, 0.5/tick), empty ranges, safe
 *         value outside the DAC range, a supervisor threshold negative or not finite, a block of
 *         0 ticks, residual_rel outside [0, 1), an action outside sdre_fault_action, a stop
 *         deceleration or forgetting time not > 0, in the tracking mode a lead and filter lags
 *         beyond the demand's history, SDRE_DEMAND_HISTORY); otherwise the status of the nominal gain
 *         (SDRE_NOT_STABILIZABLE, SDRE_NO_CONVERGENCE). @p c must not be stepped unless SDRE_OK.
 */
sdre_status sdre_controller_init(sdre_controller *c, const sdre_controller_config *cfg);

/**
 * @brief One control tick at @p time_s: reads @p hal, computes and writes the valve command.
 *
 * Command: u = -K (x - x_d), plus, when cfg.deadband_compensation = c > 0, the dead-band inverse
 * c (v_ep - v_e0)/k_e for u > 0 and c (v_en - v_e0)/k_e for u < 0, faded in linearly over
 * |u| < cfg.deadband_blend_V; then limited to the DAC range. The paper's law has no such term:
 * without it slow, small motions keep a static error of about
 * ((v_ep - v_e0)/k_e + K_ve v_ep) / K_y (0.9 mm at q = 1e6), see docs/sil.md.
 * Counters: ticks always; gain_holds (and gain_failures) when the law ran with a held gain;
 * fault_ticks on SDRE_TICK_SAFE; saturated_ticks when the command sent was at a DAC limit.
 * @param sp reference of this tick (NULL: hold the measured position, zero velocity).
 * @param[out] report what the tick did (may be NULL).
 * @return SDRE_TICK_CONTROL, SDRE_TICK_HELD_GAIN (also while only INDICATE, HOLD or STOP
 *         faults are latched), or SDRE_TICK_SAFE when a latched fault's action is SAFE or
 *         VALVE_OFF (then the valve got cfg.valve_safe_V). With a NULL @p c, @p hal or HAL operation nothing is
 *         written (not even the report) and SDRE_TICK_SAFE is returned.
 */
sdre_tick_outcome sdre_controller_step(sdre_controller *c, const sdre_hal *hal, double time_s,
                                       const sdre_setpoint *sp, sdre_tick_report *report);

/**
 * @brief Clear every latched fault, whatever its cause (forced reset). Filters re-prime on the
 *        next valid reading, the detectors need fresh evidence again (the frozen-reading runs
 *        carry over) and the start-up sequence runs again. sdre_controller_reset() clears only
 *        the faults whose cause has gone.
 * @return true when the faults were cleared; false for a NULL @p c.
 */
bool sdre_controller_clear_faults(sdre_controller *c);

/**
 * @brief Add @p offset_V to the law's command of the following ticks, before the DAC limits and
 *        the slew limit (commissioning, sdre_excitation.h); a safe tick still sends the safe
 *        command. 0 (the value after init) is the plain law.
 * @return true when set; false for a NULL @p c or a non-finite @p offset_V (nothing changes).
 */
bool sdre_controller_set_command_offset(sdre_controller *c, double offset_V);

/**
 * @brief Operator reset: clear the latched faults whose cause has gone. A fault's cause is
 *        what its detector saw on the last tick (sdre_supervisor_state::active): an invalid or
 *        frozen reading, the E-stop, a HAL error, a limit still exceeded. Detectors that need
 *        the estimated state (stroke, plausibility, residual, following error, load pressure)
 *        count as gone while the state was not updated (a SAFE fault latched): the filters
 *        re-prime and they judge again from fresh readings. When faults are cleared the
 *        start-up sequence runs again (hold the measured position, then approach the setpoint
 *        at cfg.startup_speed_m_s); the detectors' runs restart.
 * @param[out] remaining the bits still latched (may be NULL).
 * @return true when every latched fault was cleared (also when none was latched); false when
 *         some cause persists (those bits stay latched, the others are cleared) or @p c is NULL
 *         (then *remaining is 0xFFFFFFFF).
 */
bool sdre_controller_reset(sdre_controller *c, uint32_t *remaining);

/**
 * @brief The action fault bit @p fault takes under @p cfg (sdre_fault_action).
 * @return the action; SDRE_ACTION_SAFE for a value that is not a single SDRE_FAULT_* bit or a
 *         NULL @p cfg.
 */
sdre_fault_action sdre_fault_action_of(const sdre_controller_config *cfg, uint32_t fault);

/**
 * @brief Stable lower-case name of fault bit @p fault ("position_sensor", ...,
 *        "command_limit"), as the tools print it.
 * @return the name; "unknown" for a value that is not a single SDRE_FAULT_* bit.
 */
const char *sdre_fault_name(uint32_t fault);

/** @brief Setpoint of a sine generator at @p time_s (non-finite inputs give a non-finite
 *         setpoint, which the controller rejects as SDRE_FAULT_SETPOINT). */
void sdre_sine_setpoint(const sdre_sine *gen, double time_s, sdre_setpoint *sp);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_CONTROLLER_H */
