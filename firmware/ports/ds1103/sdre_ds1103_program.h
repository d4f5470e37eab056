/**
 * @file sdre_ds1103_program.h
 * @brief The DS1103 real-time program around the SDRE controller (docs/ds1103.md).
 *
 *   main():  init(); sdre_ds1103_program_start();
 *            for (;;) { RTLIB_BACKGROUND_SERVICE(); sdre_ds1103_program_background(...); }
 *   start:   configuration (controller defaults + rig calibration, board layout),
 *            sdre_ds1103_port_init (DAC latched, valve safe and disabled), sdre_controller_init,
 *            RTLIB_SRT_START(1e-3, sdre_ds1103_isr)
 *   ISR:     RTLIB_SRT_ISR_BEGIN(); time stamp; time = tick * 1e-3; setpoint and command
 *            offset (excitation, generator or hold); sdre_controller_step; excitation check;
 *            log record; host service (data capture); RTLIB_SRT_ISR_END();
 *
 * Excitation (sdre_excitation.h, docs/ds1103.md "Commissioning"): the operator sets
 * excitation_on; at the next tick the profile excitation_cfg starts, its start_s counted from
 * that tick. Each tick while it is active: sdre_excitation_reference(), the command offset to
 * the controller, the step (no setpoint once aborted: hold the measured position),
 * sdre_excitation_check(). Done, it holds y0; aborted, the measured position; both with no
 * offset, until the operator clears excitation_on. Clearing it stops the profile at once
 * (offset 0, hold the measured position). Excitation and sine generator exclude each other: the
 * excitation is refused while generator_on is set, and while the excitation is active the
 * program drops generator_on (so the generator does not start by itself when it stops).
 * Outside an active excitation every tick hands the controller an offset of 0.
 *
 * Time comes from a tick counter (an integer-valued double, exact to 2^53 ticks), never from a
 * sum of periods, so it does not drift and every tick's time is exactly tick * 1e-3 s.
 *
 * Overrun: RTLib's RTLIB_SRT_ISR_BEGIN() turns away a timer interrupt that arrives while the
 * previous tick still runs (it disables the timer interrupt, posts an overrun message and
 * returns). The program counts interrupt entries before that check and ticks after it; when
 * they differ, the port latches the overrun: from then on every write puts the valve to its
 * safe value with the enable dropped, read_inputs reports SDRE_HAL_OVERRUN (the controller
 * latches SDRE_FAULT_OVERRUN), and the tick that overran ends by forcing the outputs safe.
 */
#ifndef SDRE_DS1103_PROGRAM_H
#define SDRE_DS1103_PROGRAM_H

#include "sdre_controller.h"
#include "sdre_ds1103_port.h"
#include "sdre_excitation.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Control period (s): the SRT period and the controller's tick, one constant for both. */
#define SDRE_DS1103_TICK_S 1e-3

/** Where the program is. */
typedef enum sdre_ds1103_program_state {
    SDRE_DS1103_NOT_STARTED = 0,           /**< sdre_ds1103_program_start() not called */
    SDRE_DS1103_RUNNING = 1,               /**< SRT started */
    SDRE_DS1103_PORT_CONFIG_ERROR = 2,     /**< board layout rejected; nothing touched */
    SDRE_DS1103_CONTROLLER_INIT_ERROR = 3, /**< controller rejected its configuration or found
                                                no initial gain; valve safe, SRT not started */
    SDRE_DS1103_OVERRUN = 4                /**< an overrun was latched; valve safe, disabled */
} sdre_ds1103_program_state;

/** Where the operator's excitation request is. */
typedef enum sdre_ds1103_excitation_state {
    SDRE_DS1103_EXCITATION_IDLE = 0,        /**< excitation_on clear: nothing runs */
    SDRE_DS1103_EXCITATION_ACTIVE = 1,      /**< started; excitation_phase says where it is
                                                 (once done or aborted it holds) */
    SDRE_DS1103_EXCITATION_BAD_CONFIG = 2,  /**< refused: excitation_cfg rejected
                                                 (excitation_init_status); nothing runs */
    SDRE_DS1103_EXCITATION_GENERATOR_ON = 3 /**< refused: generator_on was set; the generator
                                                 goes on */
} sdre_ds1103_excitation_state;

/** One row of the identification log, filled every tick from the tick report. The field
 *  names are the CSV columns sdre-identify reads (docs/identification.md). */
typedef struct sdre_ds1103_log_record {
    double time_s;     /**< tick time (s) */
    double y_meas_m;   /**< calibrated position (m) */
    double pa_meas_Pa; /**< calibrated chamber A pressure (Pa) */
    double pb_meas_Pa; /**< calibrated chamber B pressure (Pa) */
    double ve_meas_V;  /**< calibrated spool reading (V) */
    double u_V;        /**< command written this tick (V) */
} sdre_ds1103_log_record;

/** Everything the program owns. One static instance, sdre_ds1103_app: the SRT interrupt takes
 *  no argument. (The no-mutable-globals rule is the core's; board ports are exempt.) Fields
 *  marked "operator" may be written from ControlDesk; the rest are read-only. */
typedef struct sdre_ds1103_program {
    sdre_ds1103_config port_cfg;           /**< board layout */
    sdre_ds1103_port port;                 /**< HAL backend state */
    sdre_hal hal;                          /**< the backend as the controller sees it */
    sdre_controller_config controller_cfg; /**< controller configuration (SI calibration) */
    sdre_controller controller;
    sdre_status controller_init_status;    /**< what sdre_controller_init returned */
    sdre_ds1103_program_state state;
    sdre_sine generator;                   /**< operator: sine function generator */
    volatile int generator_on;             /**< operator: nonzero runs the generator (starting
                                                at phase 0); zero holds the measured position */
    int generator_running;                 /**< the generator ran in the last tick */
    double generator_start_s;              /**< tick time at which the generator started (s) */
    volatile int clear_faults_request;     /**< operator: nonzero clears latched faults at the
                                                start of the next tick */
    sdre_excitation_config excitation_cfg; /**< operator: the identification profile
                                                (sdre_excitation_config_default()); its start_s
                                                counts from the tick that starts it (s, >= 0);
                                                read when it starts */
    volatile int excitation_on;            /**< operator: nonzero starts the profile (refused
                                                while generator_on is set); zero stops it */
    sdre_ds1103_excitation_state excitation_state;
    sdre_status excitation_init_status;    /**< sdre_excitation_init's result at the last start
                                                (SDRE_INVALID_INPUT also for start_s < 0) */
    sdre_excitation excitation;            /**< the profile's state, in tick time */
    sdre_excitation_phase excitation_phase; /**< after the last active tick */
    uint32_t excitation_segment;           /**< segment of the last active tick */
    uint32_t excitation_abort_reason;      /**< SDRE_EXCITATION_* bits; 0 unless aborted */
    double command_offset_V;               /**< offset the controller holds after the last tick
                                                (V); 0 but in an active excitation */
    int holding_measured;                  /**< the last tick gave no setpoint: the controller
                                                held the measured position */
    sdre_ds1103_log_record log;            /**< the last tick's row of the identification log */
    double tick_index;                     /**< ticks begun: an integer-valued double */
    double time_s;                         /**< time of the last tick (s) = tick * 1e-3 */
    sdre_setpoint setpoint;                /**< setpoint of the last tick */
    sdre_tick_report report;               /**< report of the last tick */
    sdre_tick_outcome outcome;             /**< outcome of the last tick */
    unsigned long ticks_completed;         /**< ticks that ran to the end */
    unsigned long background_passes;       /**< background loop passes */
} sdre_ds1103_program;

/** The program's state (global so that the interrupt and the host tools reach it). */
extern sdre_ds1103_program sdre_ds1103_app;

/**
 * @brief Board part of the controller configuration: tick 1e-3 s and the DAC range
 *        [-10, 9.99969] V. The sensor calibration stays sdre_controller_config_default()'s,
 *        which describes the paper's rig; another rig edits it in this function.
 */
void sdre_ds1103_rig_calibration(sdre_controller_config *cfg);

/** @brief Fill @p app's configurations: controller defaults + rig calibration, board layout
 *         defaults with the controller's safe valve value, generator 0.04 m at 1 Hz, off,
 *         excitation sdre_excitation_config_default(), off. */
void sdre_ds1103_program_configure(sdre_ds1103_program *app);

/**
 * @brief Configure sdre_ds1103_app, initialise the port and the controller, start the SRT.
 *        Call after RTLib's init(). On an error the SRT is not started and
 *        sdre_ds1103_app.state says why.
 */
void sdre_ds1103_program_start(void);

/** @brief The SRT interrupt service routine (RTLIB_SRT_START(1e-3, sdre_ds1103_isr)); ends
 *         each tick with the data-capture service (SDRE_DS1103_HOST_SERVICE). */
void sdre_ds1103_isr(void);

/** @brief Body of one tick, between the overrun check and RTLIB_SRT_ISR_END(). */
void sdre_ds1103_program_tick(sdre_ds1103_program *app);

/** @brief One pass of the background loop: keeps the outputs safe once an overrun is latched. */
void sdre_ds1103_program_background(sdre_ds1103_program *app);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_DS1103_PROGRAM_H */
