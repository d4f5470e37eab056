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
    /* Counted before RTLib's overrun check, which returns from here on an overrun. */
    sdre_ds1103_port_isr_entry(&sdre_ds1103_app.port);
    RTLIB_SRT_ISR_BEGIN();
    sdre_ds1103_port_tick_begin(&sdre_ds1103_app.port);
    sdre_ds1103_program_tick(&sdre_ds1103_app);
    RTLIB_SRT_ISR_END();
}

void sdre_ds1103_program_tick(sdre_ds1103_program *app)
{
    const sdre_setpoint *sp;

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
    if (app->generator_on) {
        if (!app->generator_running) {
            app->generator_start_s = app->time_s;
            app->generator_running = 1;
        }
        sdre_sine_setpoint(&app->generator, app->time_s - app->generator_start_s, &app->setpoint);
        sp = &app->setpoint;
    } else {
        app->generator_running = 0;
    }

    app->outcome = sdre_controller_step(&app->controller, &app->hal, app->time_s, sp,
                                        &app->report);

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
