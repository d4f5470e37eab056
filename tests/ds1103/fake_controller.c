/* Stand-in for the controller: see fake_controller.h. */
#include "fake_controller.h"

#include <math.h>
#include <string.h>

fake_controller_state fake_controller;

void fake_controller_reset(void)
{
    memset(&fake_controller, 0, sizeof fake_controller);
    fake_controller.init_status = SDRE_OK;
    fake_controller.command_enable = 1;
    fake_controller.times_strictly_increasing = 1;
    fake_controller.times_exact = 1;
}

void sdre_controller_config_default(sdre_controller_config *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->tick_s = 1e-3;
    cfg->dac_min_V = -10.0;
    cfg->dac_max_V = 10.0;
    cfg->valve_safe_V = -0.01 / 0.49;
    cfg->q = 1e6;
    cfg->r = 1.0;
}

sdre_status sdre_controller_init(sdre_controller *c, const sdre_controller_config *cfg)
{
    fake_controller.inits++;
    memset(c, 0, sizeof *c);
    c->cfg = *cfg;
    return fake_controller.init_status;
}

sdre_tick_outcome sdre_controller_step(sdre_controller *c, const sdre_hal *hal, double time_s,
                                       const sdre_setpoint *sp, sdre_tick_report *report)
{
    fake_controller_state *f = &fake_controller;
    sdre_hal_inputs in;
    sdre_hal_outputs out;
    unsigned long k = f->steps;

    if (k < FAKE_TIMES_KEPT) {
        f->times[k] = time_s;
    }
    if (k > 0u && !(time_s > f->last_time_s)) {
        f->times_strictly_increasing = 0;
    }
    if (time_s != (double)k * 1e-3) {
        f->times_exact = 0;
    }
    if (fabs(time_s - (double)k / 1000.0) > f->max_dev_from_k_over_1000) {
        f->max_dev_from_k_over_1000 = fabs(time_s - (double)k / 1000.0);
    }
    f->last_time_s = time_s;
    f->steps++;
    f->last_step_had_setpoint = sp != NULL;
    if (sp != NULL) {
        f->setpoints_given++;
        f->last_setpoint = *sp;
    }
    f->offset_at_step_V = c->command_offset_V;

    memset(&in, 0, sizeof in);
    f->last_read_status = hal->ops->read_inputs(hal->ctx, &in);
    f->last_inputs = in;
    if (f->last_read_status == SDRE_HAL_OVERRUN) {
        f->overrun_reads++;
        c->faults_latched |= SDRE_FAULT_OVERRUN;
    } else if (f->last_read_status != SDRE_HAL_OK) {
        c->faults_latched |= SDRE_FAULT_HAL_READ;
    }
    if (in.estop_pressed) {
        c->faults_latched |= SDRE_FAULT_ESTOP;
    }
    c->faults_latched |= f->inject_faults;
    f->inject_faults = 0u;

    if (c->faults_latched != 0u && !f->ignore_faults) {
        out.valve_V = c->cfg.valve_safe_V;
        out.valve_enable = (c->faults_latched & SDRE_FAULT_ESTOP) == 0u;
    } else {
        out.valve_V = f->command_V;
        out.valve_enable = f->command_enable != 0;
    }
    f->last_write_status = hal->ops->write_outputs(hal->ctx, &out);
    if (f->last_write_status != SDRE_HAL_OK) {
        c->faults_latched |= SDRE_FAULT_HAL_WRITE;
    }
    c->ticks++;
    if (report != NULL) {
        memset(report, 0, sizeof *report);
        report->time_s = time_s;
        report->position_m = 0.02 * in.position_V;
        report->pressure_a_Pa = 4e6 * in.pressure_a_V;
        report->pressure_b_Pa = 4e6 * in.pressure_b_V;
        report->spool_V = in.spool_V;
        memcpy(report->state, f->report_state, sizeof report->state);
        report->u_V = out.valve_V;
        report->faults = c->faults_latched;
        report->outcome = c->faults_latched ? SDRE_TICK_SAFE : SDRE_TICK_CONTROL;
    }
    return c->faults_latched ? SDRE_TICK_SAFE : SDRE_TICK_CONTROL;
}

bool sdre_controller_set_command_offset(sdre_controller *c, double offset_V)
{
    fake_controller.offset_calls++;
    fake_controller.last_offset_V = offset_V;
    c->command_offset_V = offset_V;
    return true;
}

bool sdre_controller_clear_faults(sdre_controller *c)
{
    c->faults_latched = 0u;
    return true;
}

void sdre_sine_setpoint(const sdre_sine *gen, double time_s, sdre_setpoint *sp)
{
    const double w = 2.0 * 3.14159265358979323846 * gen->frequency_hz;
    sp->position_m = gen->offset_m + gen->amplitude_m * sin(w * time_s);
    sp->velocity_m_s = gen->amplitude_m * w * cos(w * time_s);
}
