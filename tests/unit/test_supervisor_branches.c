/* The supervisor's rare paths, one condition at a time: the model's flow speed on both sides of
 * the dead band and without headroom, the plausibility check without headroom, limit runs that
 * a disabled threshold or an invalid pressure ends, the controlled stop from a negative speed,
 * from rest and at the soft stroke, the start-up's last approach step, an approach that the
 * stroke clips, a NULL or non-finite setpoint in each phase, the approach after a hold, the
 * position residual without headroom, a rising slew-limited command and the outputs without a
 * memory.
 * Each expectation is the contract in sdre_supervisor.h or a closed form worked out here. */
#include "test_util.h"
#include "sdre_supervisor.h"
#include "test_measurement.h"

#include <string.h>

/* ---- flow speed and plausibility ------------------------------------------------------- */

static void test_flow_speed_closed_form(void **state)
{
    sdre_model_params m;
    (void)state;
    sdre_model_params_default(&m);
    /* Q_L / A_p = k_q (ve - v_edge) sqrt(P_s - |P_L|) / A_p on each side; |P_L|'s sign does
     * not matter */
    ASSERT_CLOSE(sdre_supervisor_flow_speed(&m, 2.0, 1e6),
                 m.flow_gain_pos * (2.0 - m.deadband_pos_V) * sqrt(m.supply_pressure_Pa - 1e6) /
                     m.piston_area_m2,
                 1e-14, 0.0);
    ASSERT_CLOSE(sdre_supervisor_flow_speed(&m, 2.0, -1e6), sdre_supervisor_flow_speed(&m, 2.0, 1e6),
                 1e-15, 0.0);
    ASSERT_CLOSE(sdre_supervisor_flow_speed(&m, -1.5, 2e6),
                 m.flow_gain_neg * (-1.5 - m.deadband_neg_V) *
                     sqrt(m.supply_pressure_Pa - 2e6) / m.piston_area_m2,
                 1e-14, 0.0);
    assert_true(sdre_supervisor_flow_speed(&m, -1.5, 2e6) < 0.0);
    /* inside the dead band, and at ve = 0: no flow */
    assert_true(sdre_supervisor_flow_speed(&m, 0.5 * m.deadband_pos_V, 0.0) == 0.0);
    assert_true(sdre_supervisor_flow_speed(&m, 0.0, 0.0) == 0.0);
    /* no headroom (|P_L| >= P_s): 0, never the root of a negative number */
    assert_true(sdre_supervisor_flow_speed(&m, 2.0, m.supply_pressure_Pa) == 0.0);
    assert_true(sdre_supervisor_flow_speed(&m, 2.0, -1.5 * m.supply_pressure_Pa) == 0.0);
}

static void test_plausibility_without_headroom(void **state)
{
    /* At |P_L| >= P_s the model passes no flow: a resting position is plausible, whatever the
     * spool, and the evidence run ends. */
    sdre_controller_config cfg;
    double x[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 3.0};
    uint32_t run = 0u;
    uint32_t k;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.plausibility_ticks = 3u;
    for (k = 0; k < 2u; ++k) {
        assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    }
    assert_int_equal(run, 2u);
    x[SDRE_X_PL] = -1.2 * cfg.model.supply_pressure_Pa;
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    assert_int_equal(run, 0u);
    /* a tick count of 0 disables the check and leaves the run as it is */
    x[SDRE_X_PL] = 0.0;
    (void)sdre_supervisor_check_state(&cfg, x, &run);
    cfg.plausibility_ticks = 0u;
    assert_int_equal(sdre_supervisor_check_state(&cfg, x, &run), 0u);
    assert_int_equal(run, 1u);
}

/* ---- limit runs ---------------------------------------------------------------------- */


static void test_limit_runs_end(void **state)
{
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_measurement m;
    const double x[SDRE_MODEL_N] = {0.0, 0.05, 0.0, 0.0, 1.0};
    (void)state;
    sdre_controller_config_default(&cfg);
    sdre_supervisor_restart(&cfg, &s);
    cfg.load_pressure_limit_Pa = 1e6;
    cfg.load_pressure_ticks = 3u;
    set_meas(&m, 0.0, 4e6, 1e6, 1.0);
    (void)sdre_supervisor_check_readings(&cfg, &m, 0u, &s);
    (void)sdre_supervisor_check_readings(&cfg, &m, 0u, &s);
    assert_int_equal(s.pressure_run, 2u);
    /* an invalid pressure ends the run (the readings cannot be compared) */
    assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, SDRE_FAULT_PRESSURE_B, &s), 0u);
    assert_int_equal(s.pressure_run, 0u);
    (void)sdre_supervisor_check_readings(&cfg, &m, 0u, &s);
    assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, SDRE_FAULT_OVERRUN, &s), 0u);
    assert_int_equal(s.pressure_run, 0u);
    /* an invalid position is not judged against the stroke */
    set_meas(&m, 0.5, 3e6, 3e6, 1.0);
    assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, SDRE_FAULT_POSITION_SENSOR, &s),
                     0u);
    assert_int_equal(sdre_supervisor_check_readings(&cfg, &m, 0u, &s), SDRE_FAULT_STROKE_LIMIT);
    /* a threshold of 0 disables a limit and ends its run */
    cfg.following_error_m = 0.01;
    cfg.following_error_ticks = 5u;
    (void)sdre_supervisor_check_limits(&cfg, x, 0.0, &s);
    assert_int_equal(s.following_run, 1u);
    cfg.following_error_m = 0.0;
    assert_int_equal(sdre_supervisor_check_limits(&cfg, x, 0.0, &s), 0u);
    assert_int_equal(s.following_run, 0u);
    cfg.command_limit_V = 5.0;
    (void)sdre_supervisor_check_command(&cfg, 8.0, &s);
    assert_int_equal(s.command_run, 1u);
    cfg.command_limit_V = 0.0;
    assert_int_equal(sdre_supervisor_check_command(&cfg, 8.0, &s), 0u);
    assert_int_equal(s.command_run, 0u);
}

/* ---- controlled stop ----------------------------------------------------------------- */

/* The default configuration, a restarted supervisor and an all-zero setpoint. */
static void fresh(sdre_controller_config *cfg, sdre_supervisor_state *s, sdre_setpoint *sp)
{
    sdre_controller_config_default(cfg);
    sdre_supervisor_restart(cfg, s);
    memset(sp, 0, sizeof *sp);
}

static void test_stop_from_negative_speed(void **state)
{
    /* From -0.1 m/s at 2 m/s^2: 50 ticks to rest over v^2 / (2 a) = 2.5 mm, accelerating
     * upwards (+2 m/s^2) until then. */
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_setpoint sp, buf;
    const sdre_setpoint *r = NULL;
    const double x[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 1.0};
    uint32_t k;
    (void)state;
    fresh(&cfg, &s, &sp);
    sdre_supervisor_note_reference(&s, 0.02, -0.1);
    for (k = 1; k <= 50u; ++k) {
        r = sdre_supervisor_reference(&cfg, SDRE_ACTION_STOP, x, &sp, &s, &buf);
        ASSERT_CLOSE(r->velocity_m_s, -0.1 + 2e-3 * k, 1e-9, 1e-6);
        assert_true(k == 50u || r->acceleration_m_s2 == 2.0);
    }
    ASSERT_CLOSE(r->position_m, 0.02 - 0.0025, 1e-9, 0.0);
    /* at rest (within the rounding of 50 steps, which the next tick ends): a hold */
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_STOP, x, &sp, &s, &buf);
    assert_true(r->velocity_m_s == 0.0 && r->acceleration_m_s2 == 0.0);
    ASSERT_CLOSE(r->position_m, 0.02 - 0.0025, 1e-9, 0.0);
}

static void test_stop_from_rest_without_reference(void **state)
{
    /* No reference noted yet: the stop starts at the estimated position, at rest. */
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_setpoint sp, buf;
    const sdre_setpoint *r;
    const double x[SDRE_MODEL_N] = {0.3, 0.07, 0.0, 0.0, 1.0};
    (void)state;
    fresh(&cfg, &s, &sp);
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_STOP, x, &sp, &s, &buf);
    assert_true(r == &buf && s.phase == SDRE_PHASE_STOP);
    assert_true(r->position_m == 0.07 && r->velocity_m_s == 0.0 && r->acceleration_m_s2 == 0.0);
}

static void test_stop_at_the_stroke(void **state)
{
    /* A stop that would run past the soft stroke holds at the limit, at rest, while its ramp
     * goes on (-0.18 m at -0.4 m/s needs 40 mm to stop: past -0.19 m). */
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_setpoint sp, buf;
    const sdre_setpoint *r = NULL;
    const double x[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 1.0};
    uint32_t k;
    (void)state;
    fresh(&cfg, &s, &sp);
    sdre_supervisor_note_reference(&s, -0.18, -0.4);
    for (k = 0; k < 200u; ++k) {
        r = sdre_supervisor_reference(&cfg, SDRE_ACTION_STOP, x, &sp, &s, &buf);
        assert_true(r->position_m >= -cfg.stroke_limit_m);
        if (r->position_m == -cfg.stroke_limit_m) {
            assert_true(r->velocity_m_s == 0.0);
        }
    }
    assert_true(r->position_m == -cfg.stroke_limit_m && r->velocity_m_s == 0.0);
    ASSERT_CLOSE(s.stop_position_m, -0.18 - 0.04, 1e-9, 0.0);
}

/* ---- start-up sequence --------------------------------------------------------------- */

static void test_last_approach_step(void **state)
{
    /* An offset smaller than one step (30 um < 50 um) closes in one tick: the reference is the
     * held position, its velocity carries the offset's rate, and the setpoint follows. */
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_setpoint sp, buf;
    const sdre_setpoint *r;
    const double x[SDRE_MODEL_N] = {0.0, 0.01, 0.0, 0.0, 1.0};
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.startup_hold_s = 0.0;
    sdre_supervisor_restart(&cfg, &s);
    memset(&sp, 0, sizeof sp);
    sp.position_m = 0.01 + 3e-5;
    sp.velocity_m_s = 0.001;
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    assert_true(r == &buf);
    ASSERT_CLOSE(r->position_m, 0.01, 1e-12, 0.0);
    ASSERT_CLOSE(r->velocity_m_s, 0.001 + 3e-5 / 1e-3, 1e-9, 0.0);
    assert_int_equal(s.phase, SDRE_PHASE_FOLLOW);
    assert_true(s.approach_offset_m == 0.0);
    assert_true(sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf) == &sp);
}

static void test_approach_from_above(void **state)
{
    /* Held 10 mm above the setpoint: the reference comes down at the start-up speed. */
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_setpoint sp, buf;
    const sdre_setpoint *r;
    const double x[SDRE_MODEL_N] = {0.0, 0.02, 0.0, 0.0, 1.0};
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.startup_hold_s = 0.0;
    sdre_supervisor_restart(&cfg, &s);
    memset(&sp, 0, sizeof sp);
    sp.position_m = 0.01;
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    ASSERT_CLOSE(r->position_m, 0.02, 1e-12, 0.0);
    ASSERT_CLOSE(r->velocity_m_s, -0.05, 1e-12, 0.0);
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    ASSERT_CLOSE(r->position_m, 0.02 - 5e-5, 1e-9, 0.0);
}

static void test_approach_clipped_by_the_stroke(void **state)
{
    /* Held at the limit (0.19 m) while the setpoint moves up towards it: setpoint + offset
     * would pass the limit, so the reference stays at it, at rest. */
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_setpoint sp, buf;
    const sdre_setpoint *r;
    const double x[SDRE_MODEL_N] = {0.0, 0.19, 0.0, 0.0, 1.0};
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.startup_hold_s = 0.0;
    sdre_supervisor_restart(&cfg, &s);
    memset(&sp, 0, sizeof sp);
    sp.position_m = 0.185;
    sp.velocity_m_s = 4.0;
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    ASSERT_CLOSE(r->position_m, 0.19, 1e-12, 0.0); /* the offset 5 mm, then 4.95 mm */
    sp.position_m = 0.189;
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    assert_true(r->position_m == cfg.stroke_limit_m && r->velocity_m_s == 0.0);
    assert_int_equal(s.phase, SDRE_PHASE_APPROACH);
}

static void test_null_and_non_finite_setpoints(void **state)
{
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_setpoint sp, buf;
    const sdre_setpoint *r;
    const double x[SDRE_MODEL_N] = {0.0, 0.01, 0.0, 0.0, 1.0};
    uint32_t k;
    (void)state;
    sdre_controller_config_default(&cfg); /* hold 20 ms = 20 ticks */
    memset(&sp, 0, sizeof sp);
    /* NULL during the hold: the hold runs its time (20 x 1e-3 s add up to just above 0.02 s),
     * then the demand holds (FOLLOW, NULL) */
    sdre_supervisor_restart(&cfg, &s);
    for (k = 0; k < 19u; ++k) {
        r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, NULL, &s, &buf);
        assert_true(r == &buf && r->position_m == 0.01);
    }
    assert_true(sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, NULL, &s, &buf) ==
                NULL);
    assert_int_equal(s.phase, SDRE_PHASE_FOLLOW);
    /* NULL during the approach: FOLLOW, NULL */
    cfg.startup_hold_s = 0.0;
    sdre_supervisor_restart(&cfg, &s);
    sp.position_m = 0.05;
    (void)sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    assert_int_equal(s.phase, SDRE_PHASE_APPROACH);
    assert_true(sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, NULL, &s, &buf) ==
                NULL);
    assert_int_equal(s.phase, SDRE_PHASE_FOLLOW);
    /* a non-finite position when the approach starts: no offset, the setpoint passes as it
     * is (the demand rejects it) */
    sdre_supervisor_restart(&cfg, &s);
    sp.position_m = (double)NAN;
    assert_true(sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf) == &sp);
    assert_true(s.approach_offset_m == 0.0);
    assert_int_equal(s.phase, SDRE_PHASE_FOLLOW);
    /* a non-finite velocity during the approach: the same */
    sdre_supervisor_restart(&cfg, &s);
    sp.position_m = 0.05;
    (void)sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    sp.velocity_m_s = (double)INFINITY;
    assert_true(sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf) == &sp);
    assert_int_equal(s.phase, SDRE_PHASE_FOLLOW);
    /* a hold taken beyond the negative stroke holds at the limit */
    {
        const double below[SDRE_MODEL_N] = {0.0, -0.3, 0.0, 0.0, 1.0};
        cfg.startup_hold_s = 0.02;
        sdre_supervisor_restart(&cfg, &s);
        r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, below, &sp, &s, &buf);
        assert_true(r->position_m == -cfg.stroke_limit_m);
        r = sdre_supervisor_reference(&cfg, SDRE_ACTION_HOLD, below, &sp, &s, &buf);
        assert_true(r->position_m == -cfg.stroke_limit_m && s.phase == SDRE_PHASE_HOLD);
    }
}

static void test_approach_after_a_hold(void **state)
{
    /* A HOLD action that ends: no second start-up hold, the approach starts at once from the
     * held position (0.029 m) towards the setpoint (0) at the start-up speed. */
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_setpoint sp, buf;
    const sdre_setpoint *r;
    double x[SDRE_MODEL_N] = {0.0, 0.029, 0.0, 0.0, 1.0};
    (void)state;
    fresh(&cfg, &s, &sp);
    (void)sdre_supervisor_reference(&cfg, SDRE_ACTION_HOLD, x, &sp, &s, &buf);
    x[SDRE_X_Y] = 0.04;
    r = sdre_supervisor_reference(&cfg, SDRE_ACTION_INDICATE, x, &sp, &s, &buf);
    assert_int_equal(s.phase, SDRE_PHASE_APPROACH);
    ASSERT_CLOSE(r->position_m, 0.029, 1e-12, 0.0);
    ASSERT_CLOSE(r->velocity_m_s, -cfg.startup_speed_m_s, 1e-12, 0.0);
}

/* ---- position residual ---------------------------------------------------------------- */

static void test_residual_without_headroom(void **state)
{
    /* |P_L| = 7 MPa > P_s: no plant passes flow, the interval of implied motion is [0, 0] (and
     * the constant P_L squeezes nothing), so a 1 mm move over a block of 2 ticks is all
     * residual: 1 mm with no noise allowance. */
    sdre_controller_config cfg;
    sdre_supervisor_state s;
    sdre_measurement m;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.residual_block_ticks = 2u;
    cfg.residual_drift_block_ticks = 1000u;
    cfg.residual_noise_m = 0.0;
    cfg.residual_abs_m = 1e-4;
    sdre_supervisor_restart(&cfg, &s);
    set_meas(&m, 0.0, 7e6, 0.0, 3.0);
    assert_int_equal(sdre_supervisor_check_residual(&cfg, &m, &s), 0u); /* primes */
    assert_int_equal(sdre_supervisor_check_residual(&cfg, &m, &s), 0u);
    m.position_m = 0.001;
    assert_int_equal(sdre_supervisor_check_residual(&cfg, &m, &s), SDRE_FAULT_POSITION_RESIDUAL);
    ASSERT_CLOSE(s.residual_fast_m, 0.001, 1e-12, 0.0);
    /* the other side of the supply pressure: the same */
    sdre_supervisor_restart(&cfg, &s);
    set_meas(&m, 0.0, 0.0, 6.5e6, -3.0);
    (void)sdre_supervisor_check_residual(&cfg, &m, &s);
    (void)sdre_supervisor_check_residual(&cfg, &m, &s);
    m.position_m = -0.001;
    assert_int_equal(sdre_supervisor_check_residual(&cfg, &m, &s), SDRE_FAULT_POSITION_RESIDUAL);
    ASSERT_CLOSE(s.residual_fast_m, -0.001, 1e-12, 0.0);
}

/* ---- outputs ------------------------------------------------------------------------- */

static void test_outputs_without_memory(void **state)
{
    /* s = NULL: no slew limit (no last command to limit from), nothing remembered. */
    sdre_controller_config cfg;
    sdre_law_output law;
    sdre_hal_outputs out;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.command_slew_V_per_s = 1000.0;
    memset(&law, 0, sizeof law);
    law.gain_status = SDRE_NOT_STABILIZABLE;
    law.u_V = 7.5;
    assert_int_equal(sdre_supervisor_outputs(&cfg, 0u, &law, NULL, &out), SDRE_TICK_HELD_GAIN);
    assert_true(out.valve_V == 7.5 && out.valve_enable);
    assert_int_equal(sdre_supervisor_outputs(&cfg, SDRE_FAULT_ESTOP, &law, NULL, &out),
                     SDRE_TICK_SAFE);
    assert_true(out.valve_V == cfg.valve_safe_V && !out.valve_enable);
    /* a rising command is limited like a falling one: 1 V per tick from -5 V */
    {
        sdre_supervisor_state s;
        sdre_supervisor_restart(&cfg, &s);
        law.u_V = -5.0;
        (void)sdre_supervisor_outputs(&cfg, 0u, &law, &s, &out);
        law.u_V = 5.0;
        (void)sdre_supervisor_outputs(&cfg, 0u, &law, &s, &out);
        ASSERT_CLOSE(out.valve_V, -4.0, 1e-12, 0.0);
        /* a change within the step passes as it is */
        law.u_V = -3.5;
        (void)sdre_supervisor_outputs(&cfg, 0u, &law, &s, &out);
        assert_true(out.valve_V == -3.5);
    }
    /* no law output: safe, valve enabled when no fault turns it off */
    assert_int_equal(sdre_supervisor_outputs(&cfg, 0u, NULL, NULL, &out), SDRE_TICK_SAFE);
    assert_true(out.valve_V == cfg.valve_safe_V && out.valve_enable);
    /* the action of a NULL configuration and names outside the bits */
    assert_int_equal(sdre_fault_action_of(NULL, SDRE_FAULT_COMMAND_LIMIT), SDRE_ACTION_SAFE);
    assert_int_equal(sdre_fault_action_of(&cfg, 3u), SDRE_ACTION_SAFE);
    assert_string_equal(sdre_fault_name(1u << SDRE_FAULT_COUNT), "unknown");
    assert_string_equal(sdre_fault_name(0u), "unknown");
}

/* Moves at @p speed_m_s for @p ticks ticks at spool @p ve_V, P_L = 0; true if the residual
 * latched. */
static bool residual_latches(const sdre_controller_config *cfg, double ve_V, double speed_m_s,
                             int ticks)
{
    sdre_supervisor_state s;
    sdre_measurement m;
    bool latched = false;
    int k;
    sdre_supervisor_restart(cfg, &s);
    for (k = 0; k <= ticks; ++k) {
        set_meas(&m, speed_m_s * (double)k * cfg->tick_s, 3e6, 3e6, ve_V);
        latched = latched || sdre_supervisor_check_residual(cfg, &m, &s) != 0u;
    }
    return latched;
}

static void test_residual_each_side_its_flow_gain(void **state)
{
    /* No mismatch or noise allowance: the interval is the model's flow speed itself,
     * k_q (ve - v_edge) sqrt(P_s) / A_p with the side's gain and edge (closed form here). A
     * piston moving at it never latches (a fast block and two drift blocks); one moving at
     * the speed of the other side's gain (5 % off: 2.5e-4 m over a 20-tick block) does. */
    sdre_controller_config cfg;
    double v_neg, v_neg_other, v_pos, v_pos_other;
    (void)state;
    sdre_controller_config_default(&cfg);
    cfg.residual_rel = 0.0;
    cfg.residual_noise_m = 0.0;
    cfg.residual_abs_m = 1e-4;
    v_neg = cfg.model.flow_gain_neg * (-2.0 - cfg.model.deadband_neg_V) *
            sqrt(cfg.model.supply_pressure_Pa) / cfg.model.piston_area_m2;
    v_neg_other = v_neg * cfg.model.flow_gain_pos / cfg.model.flow_gain_neg;
    v_pos = cfg.model.flow_gain_pos * (2.0 - cfg.model.deadband_pos_V) *
            sqrt(cfg.model.supply_pressure_Pa) / cfg.model.piston_area_m2;
    v_pos_other = v_pos * cfg.model.flow_gain_neg / cfg.model.flow_gain_pos;
    assert_false(residual_latches(&cfg, -2.0, v_neg, 400));
    assert_true(residual_latches(&cfg, -2.0, v_neg_other, 20));
    assert_false(residual_latches(&cfg, 2.0, v_pos, 400));
    assert_true(residual_latches(&cfg, 2.0, v_pos_other, 20));
    {
        /* With 35 % mismatch the most flow has the gain high and the band narrow,
         * k (1 + rel) (ve - v_edge (1 - rel)) (0.35 m/s here), the least the gain low and the
         * band wide (0.14 m/s): 1 % inside either end never latches, 5 % beyond either end
         * latches within a 20-tick block (at least 0.05 x 0.14 m/s x 20 ms = 1.4e-4 m) */
        const double rel = 0.35, root = sqrt(cfg.model.supply_pressure_Pa);
        const double most = cfg.model.flow_gain_pos * (1.0 + rel) *
                            (2.0 - cfg.model.deadband_pos_V * (1.0 - rel)) * root /
                            cfg.model.piston_area_m2;
        const double least = cfg.model.flow_gain_pos * (1.0 - rel) *
                             (2.0 - cfg.model.deadband_pos_V * (1.0 + rel)) * root /
                             cfg.model.piston_area_m2;
        cfg.residual_rel = rel;
        assert_false(residual_latches(&cfg, 2.0, 0.99 * most, 400));
        assert_false(residual_latches(&cfg, 2.0, 1.01 * least, 400));
        assert_true(residual_latches(&cfg, 2.0, 1.05 * most, 20));
        assert_true(residual_latches(&cfg, 2.0, 0.95 * least, 20));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flow_speed_closed_form),
        cmocka_unit_test(test_plausibility_without_headroom),
        cmocka_unit_test(test_limit_runs_end),
        cmocka_unit_test(test_stop_from_negative_speed),
        cmocka_unit_test(test_stop_from_rest_without_reference),
        cmocka_unit_test(test_stop_at_the_stroke),
        cmocka_unit_test(test_last_approach_step),
        cmocka_unit_test(test_approach_from_above),
        cmocka_unit_test(test_approach_clipped_by_the_stroke),
        cmocka_unit_test(test_null_and_non_finite_setpoints),
        cmocka_unit_test(test_approach_after_a_hold),
        cmocka_unit_test(test_residual_without_headroom),
        cmocka_unit_test(test_residual_each_side_its_flow_gain),
        cmocka_unit_test(test_outputs_without_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
