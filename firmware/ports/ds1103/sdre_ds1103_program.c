/*
 * The DS1103 real-time program: configuration, start-up, the SRT interrupt and the background
 * pass. See sdre_ds1103_program.h. C89 syntax for dSPACE's Microtec compiler.
 */
#include <string.h>

#include <brtenv.h>

#include "sdre_ds1103_program.h"

/* Program state. A board port may own globals (the core may not): the interrupt has no
 * argument, and ControlDesk-style tools find variables by symbol. */
sdre_ds1103_program sdre_ds1103_app;

void sdre_ds1103_rig_calibration(sdre_controller_config *cfg)
{
    if (cfg == 0) {
        return;
    }
    /* The sensor calibration of sdre_controller_config_default() is this rig's (position
     * 0.02 m/V, pressures 4e6 Pa/V, spool 1 V/V, rails at +/-9.995 V); another rig sets
     * cfg->position, cfg->pressure_a, cfg->pressure_b and cfg->spool here. What is the
     * board's own: the tick, and what the DAC can put out (ds1103_dac_write's range x 10 V). */
    cfg->tick_s = SDRE_DS1103_TICK_S;
    cfg->dac_min_V = SDRE_DS1103_DAC_MIN_UNIT * SDRE_DS1103_FULL_SCALE_V;
    cfg->dac_max_V = SDRE_DS1103_DAC_MAX_UNIT * SDRE_DS1103_FULL_SCALE_V;
}

void sdre_ds1103_program_configure(sdre_ds1103_program *app)
{
    if (app == 0) {
        return;
    }
    sdre_controller_config_default(&app->controller_cfg);
    sdre_ds1103_rig_calibration(&app->controller_cfg);
    sdre_ds1103_config_default(&app->port_cfg);
    app->port_cfg.valve_safe_V = app->controller_cfg.valve_safe_V;
    /* The paper's test signal; the operator switches it on. */
    app->generator.amplitude_m = 0.04;
    app->generator.frequency_hz = 1.0;
    app->generator.offset_m = 0.0;
    app->generator_on = 0;
    sdre_excitation_config_default(&app->excitation_cfg);
    app->excitation_on = 0;
}

void sdre_ds1103_program_start(void)
{
    sdre_ds1103_program *app;

    app = &sdre_ds1103_app;
    memset(app, 0, sizeof *app);
    app->state = SDRE_DS1103_NOT_STARTED;
    sdre_ds1103_program_configure(app);
    /* The layout just configured is sdre_ds1103_config_default()'s with the controller's
     * finite safe value, which passes the check: the branch guards an edited layout and is not
     * taken as built. GCOVR_EXCL_START */
    if (sdre_ds1103_port_init(&app->port, &app->port_cfg, &app->hal) != SDRE_OK) {
        app->state = SDRE_DS1103_PORT_CONFIG_ERROR;
        return;
    }
    /* GCOVR_EXCL_STOP */
    app->controller_init_status = sdre_controller_init(&app->controller, &app->controller_cfg);
    if (app->controller_init_status != SDRE_OK) {
        /* The port left the valve safe and disabled; without a controller it stays so. */
        app->state = SDRE_DS1103_CONTROLLER_INIT_ERROR;
        return;
    }
    app->state = SDRE_DS1103_RUNNING;
    RTLIB_SRT_START(SDRE_DS1103_TICK_S, sdre_ds1103_isr);
}

void sdre_ds1103_isr(void)
{
    ts_timestamp_type stamp;

    /* Counted before RTLib's overrun check, which returns from here on an overrun. */
    sdre_ds1103_port_isr_entry(&sdre_ds1103_app.port);
    RTLIB_SRT_ISR_BEGIN();
    SDRE_DS1103_TIMESTAMP_READ(&stamp);
    sdre_ds1103_port_tick_begin(&sdre_ds1103_app.port);
    sdre_ds1103_program_tick(&sdre_ds1103_app);
    /* Data capture samples the program's variables here, with this tick's values final. */
    SDRE_DS1103_HOST_SERVICE(&stamp);
    RTLIB_SRT_ISR_END();
}

/* The operator asked for the excitation: start the profile in tick time, or refuse. */
static void excitation_start(sdre_ds1103_program *app)
{
    sdre_excitation_config cfg;

    if (app->generator_on) {
        app->excitation_state = SDRE_DS1103_EXCITATION_GENERATOR_ON;
        return;
    }
    /* start_s is relative to this tick; a negative one would pass once shifted. */
    if (!(app->excitation_cfg.start_s >= 0.0)) {
        app->excitation_init_status = SDRE_INVALID_INPUT;
        app->excitation_state = SDRE_DS1103_EXCITATION_BAD_CONFIG;
        return;
    }
    cfg = app->excitation_cfg;
    cfg.start_s = cfg.start_s + app->time_s;
    app->excitation_init_status = sdre_excitation_init(&app->excitation, &cfg);
    if (app->excitation_init_status != SDRE_OK) {
        app->excitation_state = SDRE_DS1103_EXCITATION_BAD_CONFIG;
        return;
    }
    /* phase, segment and abort reason follow from this tick's check */
    app->excitation_state = SDRE_DS1103_EXCITATION_ACTIVE;
}

/* The identification log's row of this tick (docs/identification.md's columns). */
static void log_record(sdre_ds1103_program *app)
{
    app->log.time_s = app->report.time_s;
    app->log.y_meas_m = app->report.position_m;
    app->log.pa_meas_Pa = app->report.pressure_a_Pa;
    app->log.pb_meas_Pa = app->report.pressure_b_Pa;
    app->log.ve_meas_V = app->report.spool_V;
    app->log.u_V = app->report.u_V;
}

void sdre_ds1103_program_tick(sdre_ds1103_program *app)
{
    const sdre_setpoint *sp;
    double offset_V;
    int excitation_requested;

    if (app == 0) {
        return;
    }
    /* Tick k runs at exactly k * 1e-3 s: one rounding, no accumulated error. */
    app->time_s = app->tick_index * SDRE_DS1103_TICK_S;
    app->tick_index = app->tick_index + 1.0;

    if (app->clear_faults_request) {
        app->clear_faults_request = 0;
        (void)sdre_controller_clear_faults(&app->controller);
    }

    sp = 0;
    offset_V = 0.0;
    /* Read once: the host may write it at any moment. */
    excitation_requested = app->excitation_on != 0;
    if (!excitation_requested) {
        app->excitation_state = SDRE_DS1103_EXCITATION_IDLE;
    } else if (app->excitation_state == SDRE_DS1103_EXCITATION_IDLE) {
        excitation_start(app);
    } else {
        /* active or refused: stays so until the operator clears excitation_on */
    }
    if (app->excitation_state == SDRE_DS1103_EXCITATION_ACTIVE) {
        /* The generator's request is dropped, not kept: it must not start by itself when the
         * operator stops the profile. */
        app->generator_on = 0;
        app->generator_running = 0;
        sp = sdre_excitation_reference(&app->excitation, app->time_s, &offset_V);
        /* for the operator: the profile's setpoint, its last one once aborted */
        app->setpoint = app->excitation.sp;
    } else if (app->generator_on) {
        if (!app->generator_running) {
            app->generator_start_s = app->time_s;
            app->generator_running = 1;
        }
        sdre_sine_setpoint(&app->generator, app->time_s - app->generator_start_s, &app->setpoint);
        sp = &app->setpoint;
    } else {
        app->generator_running = 0;
    }

    /* Every tick, so that no offset outlives the excitation, whatever stopped it. */
    app->command_offset_V = offset_V;
    (void)sdre_controller_set_command_offset(&app->controller, offset_V);
    app->holding_measured = sp == 0;

    app->outcome = sdre_controller_step(&app->controller, &app->hal, app->time_s, sp,
                                        &app->report);

    if (app->excitation_state == SDRE_DS1103_EXCITATION_ACTIVE) {
        app->excitation_phase = sdre_excitation_check(&app->excitation, &app->report);
        app->excitation_segment = app->excitation.segment;
        app->excitation_abort_reason = app->excitation.abort_reason;
        if (app->excitation_phase == SDRE_EXCITATION_ABORTED) {
            /* A fault or a limit ended it: the offset goes now, not at the next tick. */
            app->command_offset_V = 0.0;
            (void)sdre_controller_set_command_offset(&app->controller, 0.0);
        }
    }
    log_record(app);

    /* An overrun after this tick's write left the command at the output: replace it. */
    if (sdre_ds1103_port_overrun_check(&app->port)) {
        if (!app->port.outputs_safe) {
            sdre_ds1103_port_force_safe(&app->port);
        }
        app->state = SDRE_DS1103_OVERRUN;
    }
    app->ticks_completed = app->ticks_completed + 1ul;
}

void sdre_ds1103_program_background(sdre_ds1103_program *app)
{
    if (app == 0) {
        return;
    }
    app->background_passes = app->background_passes + 1ul;
    /* Only the latched flag here: comparing the two counters from the background could see
     * them mid-update by an interrupt and report an overrun that did not happen. */
    if (app->port.overrun_latched && !app->port.outputs_safe) {
        sdre_ds1103_port_force_safe(&app->port);
        app->state = SDRE_DS1103_OVERRUN;
    }
}
