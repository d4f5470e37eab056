/* Control-law stage: the gain with hold of the last valid one, u = u_ff - K (x - x_d) against
 * hand-computed values, the dead-band inverse, the DAC limits and the saturation flag, and the
 * non-finite command. With the spool inside the dead band (v_en = -0.21 V < ve < v_ep = 0.43 V)
 * the gain is SDRE_NOT_STABILIZABLE, so the law applies the held gain the test chooses. */
#include "test_util.h"
#include "sdre_law.h"

#include <string.h>

/* x in the dead band, x_d and a held gain of binary fractions: every product and sum is exact.
 * u = -(2 (0.25 - 0.5) + 100 (0.015625 - 0.0625) + 0 + 0.5 (0.5) + 4 (0.25)) = 3.9375 V. */
static const double k_x_band[SDRE_MODEL_N] = {0.25, 0.015625, 1000.0, 0.5, 0.25};
static const double k_held[SDRE_MODEL_N] = {2.0, 100.0, 0.0, 0.5, 4.0};
#define U_BAND 3.9375

typedef struct {
    sdre_controller_config cfg;
    sdre_gain_ws ws;
    sdre_demand demand;
} fixture;

static int setup(void **state)
{
    static fixture f;
    memset(&f, 0, sizeof f);
    sdre_controller_config_default(&f.cfg);
    sdre_gain_ws_init(&f.ws);
    f.demand.x_d[SDRE_X_YDOT] = 0.5;
    f.demand.x_d[SDRE_X_Y] = 0.0625;
    f.demand.u_ff_V = 0.0;
    *state = &f;
    return 0;
}

/* The structured gain of @p x by a complete solve from a cold workspace (a solve the law
 * spreads over ticks takes another path to the same roots: equal to rounding). */
static void complete_solve(const fixture *f, const double x[SDRE_MODEL_N], double K[SDRE_MODEL_N])
{
    static sdre_gain_ws ws;
    sdre_gain_ws_init(&ws);
    assert_int_equal(sdre_gain_hydraulic(&f->cfg.model, x, f->cfg.q, f->cfg.r,
                                         SDRE_METHOD_STRUCTURED, &ws, K),
                     SDRE_OK);
}

static void test_held_gain_in_dead_band(void **state)
{
    fixture *f = (fixture *)*state;
    sdre_law_output out;
    double held[SDRE_MODEL_N];
    memcpy(held, k_held, sizeof held);
    assert_int_equal(sdre_law_compute(&f->cfg, k_x_band, &f->demand, held, &f->ws, &out), 0u);
    assert_int_equal(out.gain_status, SDRE_NOT_STABILIZABLE);
    assert_memory_equal(out.gain, k_held, sizeof out.gain);
    assert_memory_equal(held, k_held, sizeof held); /* the law keeps no state of its own */
    assert_true(out.u_unlimited_V == U_BAND);
    assert_true(out.u_V == U_BAND);
    assert_false(out.saturated);
}

static void test_fresh_gain(void **state)
{
    fixture *f = (fixture *)*state;
    const double x[SDRE_MODEL_N] = {0.01, 0.01, 1e6, 0.0, 2.0}; /* spool open */
    sdre_law_output out;
    double K[SDRE_MODEL_N], u = 0.0;
    unsigned ticks;
    size_t i;
    /* From a cold workspace the solve may take more than one tick's sweeps: until it is done
     * the law holds the gain it was given. */
    for (ticks = 0; ticks <= SDRE_STRUCTURED_MAX_CARRIES; ++ticks) {
        assert_int_equal(sdre_law_compute(&f->cfg, x, &f->demand, k_held, &f->ws, &out), 0u);
        if (out.gain_status == SDRE_OK) {
            break;
        }
        assert_int_equal(out.gain_status, SDRE_NO_CONVERGENCE);
        assert_memory_equal(out.gain, k_held, sizeof out.gain);
    }
    assert_int_equal(out.gain_status, SDRE_OK);
    /* the SDRE gain of that state, as the gain module's own entry point gives it */
    complete_solve(f, x, K);
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        ASSERT_CLOSE(out.gain[i], K[i], 1e-12, 0.0);
    }
    ASSERT_CLOSE(out.gain[SDRE_X_Y], sqrt(f->cfg.q / f->cfg.r), 1e-9, 0.0); /* K_y = sqrt(q/r) */
    for (i = 0; i < SDRE_MODEL_N; ++i) u -= K[i] * (x[i] - f->demand.x_d[i]);
    ASSERT_CLOSE(out.u_unlimited_V, u, 1e-12, 1e-12);
}

static void test_unfinished_solve_holds_the_gain(void **state)
{
    fixture *f = (fixture *)*state;
    const double x[SDRE_MODEL_N] = {0.01, 0.01, 1e6, 0.0, 2.0}; /* spool open */
    sdre_law_output out;
    double K[SDRE_MODEL_N];
    unsigned ticks;
    size_t i;
    /* Warm roots twenty decades away: a tick's SDRE_STRUCTURED_TICK_SWEEPS sweeps do not
     * finish the solve, so the law holds the gain and the next tick resumes. */
    f->ws.structured.warm = true;
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        f->ws.structured.w_roots[i].re = 1e30 * (double)(i + 1u);
        f->ws.structured.w_roots[i].im = 1e29 * (double)(i + 1u);
    }
    assert_int_equal(sdre_law_compute(&f->cfg, x, &f->demand, k_held, &f->ws, &out), 0u);
    assert_int_equal(out.gain_status, SDRE_NO_CONVERGENCE);
    assert_memory_equal(out.gain, k_held, sizeof out.gain);
    assert_int_equal(f->ws.structured.sweep_budget, SDRE_STRUCTURED_TICK_SWEEPS);
    assert_int_equal(f->ws.structured.sweeps, SDRE_STRUCTURED_TICK_SWEEPS);
    assert_int_equal(f->ws.structured.carries, 1u);
    /* within the carries and one cold start the gain is back: the complete solve's */
    for (ticks = 1; out.gain_status != SDRE_OK && ticks < SDRE_STRUCTURED_MAX_CARRIES + 4u;
         ++ticks) {
        assert_int_equal(sdre_law_compute(&f->cfg, x, &f->demand, k_held, &f->ws, &out), 0u);
        assert_true(f->ws.structured.sweeps <= SDRE_STRUCTURED_TICK_SWEEPS);
    }
    assert_int_equal(out.gain_status, SDRE_OK);
    complete_solve(f, x, K);
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        ASSERT_CLOSE(out.gain[i], K[i], 1e-12, 0.0);
    }
}

static void test_feed_forward(void **state)
{
    fixture *f = (fixture *)*state;
    sdre_law_output out;
    f->demand.u_ff_V = 1.5;
    assert_int_equal(sdre_law_compute(&f->cfg, k_x_band, &f->demand, k_held, &f->ws, &out), 0u);
    assert_true(out.u_V == 1.5 + U_BAND);
}

/* Position-only held gain K_y = 160 V/m at y = 0: u = 160 y_d. */
static void law_at(fixture *f, double y_d, sdre_law_output *out)
{
    const double held[SDRE_MODEL_N] = {0.0, 160.0, 0.0, 0.0, 0.0};
    const double x[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 0.25};
    f->demand.x_d[SDRE_X_YDOT] = 0.0;
    f->demand.x_d[SDRE_X_Y] = y_d;
    assert_int_equal(sdre_law_compute(&f->cfg, x, &f->demand, held, &f->ws, out), 0u);
}

static void test_dac_limits_and_saturation(void **state)
{
    fixture *f = (fixture *)*state;
    sdre_law_output out;
    law_at(f, 0.125, &out); /* 20 V */
    assert_true(out.u_unlimited_V == 20.0 && out.u_V == 10.0 && out.saturated);
    law_at(f, 0.0625, &out); /* exactly at the upper limit */
    assert_true(out.u_unlimited_V == 10.0 && out.u_V == 10.0 && out.saturated);
    law_at(f, 0.05, &out); /* 8 V: inside */
    ASSERT_CLOSE(out.u_V, 8.0, 1e-15, 0.0);
    assert_false(out.saturated);
    law_at(f, -0.0625, &out); /* exactly at the lower limit */
    assert_true(out.u_V == -10.0 && out.saturated);
    law_at(f, -0.5, &out); /* -80 V */
    assert_true(out.u_unlimited_V == -80.0 && out.u_V == -10.0 && out.saturated);
    /* an asymmetric DAC range: each limit on its own */
    f->cfg.dac_min_V = -2.0;
    f->cfg.dac_max_V = 5.0;
    law_at(f, 0.03125, &out); /* 5 V */
    assert_true(out.u_V == 5.0 && out.saturated);
    law_at(f, 0.025, &out); /* 4 V */
    assert_false(out.saturated);
    law_at(f, -0.0125, &out); /* -2 V */
    ASSERT_CLOSE(out.u_V, -2.0, 1e-15, 0.0);
    law_at(f, -0.015, &out); /* -2.4 V */
    assert_true(out.u_V == -2.0 && out.saturated);
    law_at(f, -0.01, &out); /* -1.6 V */
    assert_false(out.saturated);
}

static void test_deadband_compensation(void **state)
{
    /* c (v_edge - v_e0)/k_e in the direction of u, faded in over |u| < blend. */
    fixture *f = (fixture *)*state;
    const sdre_model_params *m = &f->cfg.model;
    const double up = 0.8 * (0.43 - 0.01) / 0.49, down = 0.8 * (-0.21 - 0.01) / 0.49;
    double held[SDRE_MODEL_N];
    sdre_law_output out;
    size_t i;
    assert_true(m->deadband_pos_V == 0.43 && m->deadband_neg_V == -0.21 &&
                m->spool_bias_V == 0.01 && m->valve_input_gain == 0.49);
    f->cfg.deadband_compensation = 0.8;
    assert_true(f->cfg.deadband_blend_V == 0.05);
    assert_int_equal(sdre_law_compute(&f->cfg, k_x_band, &f->demand, k_held, &f->ws, &out), 0u);
    ASSERT_CLOSE(out.u_unlimited_V, U_BAND + up, 1e-15, 0.0);
    ASSERT_CLOSE(out.u_V, U_BAND + up, 1e-15, 0.0);
    for (i = 0; i < SDRE_MODEL_N; ++i) held[i] = -k_held[i]; /* u = -3.9375 V */
    assert_int_equal(sdre_law_compute(&f->cfg, k_x_band, &f->demand, held, &f->ws, &out), 0u);
    ASSERT_CLOSE(out.u_unlimited_V, -U_BAND + down, 1e-15, 0.0);
    /* |u| = 0.025 V, half the blend: half the compensation */
    law_at(f, 0.025 / 160.0, &out);
    ASSERT_CLOSE(out.u_unlimited_V, 0.025 + 0.5 * up, 1e-12, 0.0);
    /* u = 0: nothing added */
    law_at(f, 0.0, &out);
    assert_true(out.u_unlimited_V == 0.0);
}

static void test_non_finite_command(void **state)
{
    fixture *f = (fixture *)*state;
    double held[SDRE_MODEL_N];
    sdre_law_output out;
    memcpy(held, k_held, sizeof held);
    held[SDRE_X_PL] = 1e308; /* times P_L = 1000 Pa: overflows to -inf */
    assert_int_equal(sdre_law_compute(&f->cfg, k_x_band, &f->demand, held, &f->ws, &out),
                     SDRE_FAULT_COMMAND);
    assert_true(isinf(out.u_unlimited_V) != 0 && out.u_unlimited_V < 0.0);
    assert_true(out.u_V == f->cfg.valve_safe_V);
    assert_false(out.saturated);
    assert_int_equal(out.gain_status, SDRE_NOT_STABILIZABLE);
    assert_memory_equal(out.gain, held, sizeof held);
    held[SDRE_X_PL] = (double)NAN;
    assert_int_equal(sdre_law_compute(&f->cfg, k_x_band, &f->demand, held, &f->ws, &out),
                     SDRE_FAULT_COMMAND);
    assert_true(isnan(out.u_unlimited_V) != 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_held_gain_in_dead_band, setup),
        cmocka_unit_test_setup(test_fresh_gain, setup),
        cmocka_unit_test_setup(test_unfinished_solve_holds_the_gain, setup),
        cmocka_unit_test_setup(test_feed_forward, setup),
        cmocka_unit_test_setup(test_dac_limits_and_saturation, setup),
        cmocka_unit_test_setup(test_deadband_compensation, setup),
        cmocka_unit_test_setup(test_non_finite_command, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
