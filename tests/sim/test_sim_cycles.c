/* Cycle analysis of isolator loops (sdre_sim_cycles.h) against closed forms: an elliptical
 * (linear viscoelastic) loop, a bilinear loop, a rigid-plastic loop, each sampled coarsely and
 * finely; a noisy loop; the collector's grouping into cycles and blocks and its JSON and CSV. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "sdre_sim_cycles.h"
#include "sdre_sim_prng.h"
#include "sim_test_util.h"

#define PI 3.14159265358979323846
#define MAX_N 6000u

/* d = D sin(theta_i), theta_i = 2 pi (i + phase) / n: a sine cycle sampled n times. */
static void sine_displacement(double D, size_t n, double phase, double *d)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        d[i] = D * sin(2.0 * PI * ((double)i + phase) / (double)n);
    }
}

/* Linear viscoelastic: F = k d + c ddot, d = D sin(w t): F = k D sin + c w D cos. */
static void ellipse(double D, double k, double cw, size_t n, double phase, double *d, double *f)
{
    size_t i;
    sine_displacement(D, n, phase, d);
    for (i = 0; i < n; ++i) {
        const double th = 2.0 * PI * ((double)i + phase) / (double)n;
        f[i] = k * D * sin(th) + cw * D * cos(th);
    }
}

/* Bilinear: F = k2 d + f_h, f_h elastic-perfectly-plastic of stiffness k1 - k2 and yield force
 * Q (the characteristic strength), stepped from sample to sample; the second cycle of two, so
 * that the loop is the steady one. */
static void bilinear(double D, double k1, double k2, double Q, size_t n, double *d, double *f)
{
    double prev = 0.0, fh = 0.0;
    size_t pass, i;
    sine_displacement(D, n, 0.0, d);
    for (pass = 0; pass < 2u; ++pass) {
        for (i = 0; i < n; ++i) {
            fh += (k1 - k2) * (d[i] - prev);
            fh = fmax(-Q, fmin(Q, fh));
            prev = d[i];
            f[i] = k2 * d[i] + fh;
        }
    }
}

/* Rigid-plastic with a restoring stiffness (a friction pendulum): F = k2 d + Q sgn(direction of
 * the last motion). */
static void rigid_plastic(double D, double k2, double Q, size_t n, double *d, double *f)
{
    size_t i;
    sine_displacement(D, n, 0.0, d);
    for (i = 0; i < n; ++i) {
        const double last = d[(i + n - 1u) % n];
        f[i] = k2 * d[i] + (d[i] > last ? Q : -Q);
    }
}

static double d_buf[MAX_N], f_buf[MAX_N];

/* Coarse (n = 16) and fine (n = 2000), peaks sampled: k_eff = k exactly; the trapezoids' energy
 * of a sampled ellipse is pi c w D^2 sin(h)/h (h = 2 pi / n; the elastic part telescopes to 0);
 * the intercepts are +/- c w D. */
static void test_ellipse_sampled_peaks(void **state)
{
    static const size_t sizes[2] = {16u, 2000u};
    const double D = 0.1, k = 1.2e6, cw = 3.0e5;
    size_t s;
    (void)state;
    for (s = 0; s < 2u; ++s) {
        const size_t n = sizes[s];
        const double h = 2.0 * PI / (double)n;
        const double e_exact = PI * cw * D * D;
        sdre_sim_loop loop;
        ellipse(D, k, cw, n, 0.0, d_buf, f_buf);
        assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, n, 1u, &loop), SDRE_OK);
        assert_near(loop.k_eff_N_m, k, 1e-9 * k);
        assert_near(loop.d_plus_m, D, 1e-15);
        assert_near(loop.d_minus_m, -D, 1e-15);
        assert_near(loop.f_plus_N, k * D, 1e-9 * k * D);
        assert_near(loop.f_minus_N, -k * D, 1e-9 * k * D);
        assert_near(loop.energy_J, e_exact * sin(h) / h, 1e-9 * e_exact);
        assert_near(loop.xi_eq, loop.energy_J / (2.0 * PI * k * D * D), 1e-12);
        assert_near(loop.strength_N, cw * D, 1e-9 * cw * D);
        if (n == 2000u) {
            /* fine: the closed forms of the continuous loop */
            assert_near(loop.energy_J, e_exact, 1e-5 * e_exact);
            assert_near(loop.xi_eq, cw / (2.0 * k), 1e-5 * cw / (2.0 * k));
        }
    }
}

/* Peaks between samples (phase 0.3 of a step): the extreme sample sits delta = 0.3 h past the
 * peak and its antipode, so k_eff = k - c w tan(delta) exactly, and the zero crossings are
 * interpolated between samples. */
static void test_ellipse_peaks_between_samples(void **state)
{
    static const size_t sizes[2] = {40u, 2000u};
    const double D = 0.05, k = 8e5, cw = 2e5;
    size_t s;
    (void)state;
    for (s = 0; s < 2u; ++s) {
        const size_t n = sizes[s];
        const double h = 2.0 * PI / (double)n;
        sdre_sim_loop loop;
        ellipse(D, k, cw, n, 0.3, d_buf, f_buf);
        assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, n, 1u, &loop), SDRE_OK);
        /* the sample nearest pi/2 is at i = n/4 - 1 + 0.3 ... or n/4 + 0.3: the one nearer */
        {
            const double delta = 0.3 * h;
            assert_near(loop.k_eff_N_m, k - cw * tan(delta), 1e-9 * k);
            assert_near(loop.d_plus_m, D * cos(delta), 1e-15);
        }
        assert_near(loop.energy_J, PI * cw * D * D * sin(h) / h, 1e-9 * PI * cw * D * D);
        /* linear interpolation across a crossing: error at most c w D (1 - cos h) */
        assert_near(loop.strength_N, cw * D, cw * D * (1.0 - cos(h)) + 1e-9);
    }
}

/* Bilinear: k_eff = k2 + Q/D, E = 4 Q (D - d_y) with d_y = Q/(k1 - k2), intercept Q. The
 * trapezoids cut the two yield corners that fall between samples: each by at most
 * (k1 - k2) dd^2 / 8, dd the longest step (D sin h). */
static void test_bilinear(void **state)
{
    static const size_t sizes[2] = {40u, 4000u};
    const double D = 0.1, k1 = 1.0e7, k2 = 1.0e6, Q = 4.0e4;
    const double dy = Q / (k1 - k2);
    size_t s;
    (void)state;
    for (s = 0; s < 2u; ++s) {
        const size_t n = sizes[s];
        const double h = 2.0 * PI / (double)n;
        const double dd = D * sin(h);
        sdre_sim_loop loop;
        bilinear(D, k1, k2, Q, n, d_buf, f_buf);
        assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, n, 1u, &loop), SDRE_OK);
        assert_near(loop.k_eff_N_m, k2 + Q / D, 1e-9 * k2);
        assert_near(loop.f_plus_N, k2 * D + Q, 1e-6);
        assert_near(loop.energy_J, 4.0 * Q * (D - dy), (k1 - k2) * dd * dd / 4.0 + 1e-9);
        assert_near(loop.strength_N, Q, 1e-6);
        assert_near(loop.xi_eq, 4.0 * Q * (D - dy) / (2.0 * PI * (k2 + Q / D) * D * D),
                    ((k1 - k2) * dd * dd / 4.0) / (2.0 * PI * (k2 + Q / D) * D * D) + 1e-12);
    }
}

/* Rigid-plastic: k_eff = k2 + Q/D, intercept Q; the trapezoids join each reversal's two
 * branches by a chord, so the sum is exactly Q (4 D - 2 D (1 - cos h)) (the step after each
 * peak carries no area), which tends to 4 Q D. */
static void test_rigid_plastic(void **state)
{
    static const size_t sizes[2] = {20u, 4000u};
    const double D = 0.2, k2 = 2.5e5, Q = 3.0e4;
    size_t s;
    (void)state;
    for (s = 0; s < 2u; ++s) {
        const size_t n = sizes[s];
        const double h = 2.0 * PI / (double)n;
        sdre_sim_loop loop;
        rigid_plastic(D, k2, Q, n, d_buf, f_buf);
        assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, n, 1u, &loop), SDRE_OK);
        assert_near(loop.k_eff_N_m, k2 + Q / D, 1e-9 * k2);
        assert_near(loop.energy_J, Q * (4.0 * D - 2.0 * D * (1.0 - cos(h))), 1e-9 * Q * D);
        assert_near(loop.strength_N, Q, 1e-6);
        if (n == 4000u) {
            assert_near(loop.energy_J, 4.0 * Q * D, 1e-5 * 4.0 * Q * D);
            assert_near(loop.xi_eq, 2.0 * Q / (PI * (k2 * D + Q)), 1e-5);
        }
    }
}

/* Averaging at the extremes takes the approach (the loading branch): on the bilinear loop the 3
 * samples ending at the peak lie on F = k2 d + Q, so F+ = k2 dbar + Q with dbar their mean
 * displacement; the departing samples (unloading at k1) would give a much lower force. */
static void test_extreme_window_takes_the_approach(void **state)
{
    const size_t n = 400u;
    const double D = 0.1, k1 = 1.0e8, k2 = 1.0e6, Q = 4.0e4;
    double dbar = 0.0;
    size_t j;
    sdre_sim_loop loop;
    (void)state;
    bilinear(D, k1, k2, Q, n, d_buf, f_buf);
    for (j = 0; j < 3u; ++j) {
        dbar += d_buf[n / 4u - j] / 3.0;
    }
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, n, 3u, &loop), SDRE_OK);
    assert_near(loop.d_plus_m, dbar, 1e-15);
    assert_near(loop.f_plus_N, k2 * dbar + Q, 1e-6);
    assert_near(loop.d_minus_m, -dbar, 1e-15);
    assert_near(loop.k_eff_N_m, k2 + Q / dbar, 1e-9 * k2);
}

/* The window wraps round the closed loop: a cycle that starts at its peak (cosine) gives the
 * same figures as the sine cycle it is a rotation of. */
static void test_extreme_window_wraps(void **state)
{
    const size_t n = 400u;
    static double d2[400], f2[400];
    sdre_sim_loop a, b;
    size_t i;
    (void)state;
    bilinear(0.1, 1.0e8, 1.0e6, 4.0e4, n, d_buf, f_buf);
    for (i = 0; i < n; ++i) {
        d2[i] = d_buf[(i + n / 4u) % n]; /* starts at the peak sample */
        f2[i] = f_buf[(i + n / 4u) % n];
    }
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, n, 5u, &a), SDRE_OK);
    assert_int_equal(sdre_sim_loop_analyze(d2, f2, n, 5u, &b), SDRE_OK);
    assert_near(b.f_plus_N, a.f_plus_N, 1e-6);
    assert_near(b.k_eff_N_m, a.k_eff_N_m, 1e-6);
    assert_near(b.energy_J, a.energy_J, 1e-6);
    assert_near(b.strength_N, a.strength_N, 1e-6);
}

/* Noise of the rig's sensors (position 40 um, force 500 N one sigma, the chamber pressures' 1 bar
 * datasheet uncertainty as 3 sigma on both chambers) on a 0.1 m, xi = 0.15 loop at 1 kHz over 2
 * s, with sdre-sil's averaging at the extremes (1 % of the cycle: 20 samples): against the same
 * analysis of the noiseless loop, k_eff within 1 %, E within 0.5 %, xi within 1.5 %, the
 * intercept within 4 % (a single crossing's force noise is 1.7 % of it); eight seeds; the
 * same with 5 samples. */
static void test_noise_robustness(void **state)
{
    const size_t n = 2000u;
    const size_t w_sil = (size_t)(SDRE_SIM_CYCLES_EXTREME_FRACTION * (double)n + 0.5);
    const size_t windows[2] = {w_sil, 5u};
    size_t iw;
    const double D = 0.1, k = 1.0e6, xi = 0.15;
    const double cw = 2.0 * xi * k;
    (void)state;
    assert_int_equal(w_sil, 20);
    for (iw = 0; iw < 2u; ++iw) {
    const size_t w = windows[iw];
    sdre_sim_loop clean;
    uint64_t seed;
    ellipse(D, k, cw, n, 0.25, d_buf, f_buf);
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, n, w, &clean), SDRE_OK);
    for (seed = 1u; seed <= 8u; ++seed) {
        sdre_sim_prng g;
        sdre_sim_loop loop;
        size_t i;
        sdre_sim_prng_seed(&g, seed);
        ellipse(D, k, cw, n, 0.25, d_buf, f_buf);
        for (i = 0; i < n; ++i) {
            d_buf[i] += 4e-5 * sdre_sim_prng_normal(&g);
            f_buf[i] += 500.0 * sdre_sim_prng_normal(&g);
        }
        assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, n, w, &loop), SDRE_OK);
        assert_near(loop.k_eff_N_m, clean.k_eff_N_m, 0.01 * clean.k_eff_N_m);
        assert_near(loop.energy_J, PI * cw * D * D, 0.005 * PI * cw * D * D);
        assert_near(loop.xi_eq, clean.xi_eq, 0.015 * clean.xi_eq);
        assert_near(loop.strength_N, cw * D, 0.04 * cw * D);
    }
    }
}

/* Where the force moves fast with time at the extreme (here the viscous part, c w D = 30 % of
 * k D), a noisy position must not move the averaged samples: with the position's noise alone
 * (40 um) k_eff stays within 0.3 % of the noiseless loop's over 40 seeds (0.15 % worst), which
 * the search for the extreme on the smoothed displacement achieves (the raw noisy maximum:
 * 0.74 %). */
static void test_noisy_position_extreme(void **state)
{
    const size_t n = 2000u, w = 20u;
    sdre_sim_loop clean;
    uint64_t seed;
    (void)state;
    ellipse(0.1, 1e6, 3e5, n, 0.25, d_buf, f_buf);
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, n, w, &clean), SDRE_OK);
    for (seed = 1u; seed <= 40u; ++seed) {
        sdre_sim_prng g;
        sdre_sim_loop loop;
        size_t i;
        sdre_sim_prng_seed(&g, seed);
        ellipse(0.1, 1e6, 3e5, n, 0.25, d_buf, f_buf);
        for (i = 0; i < n; ++i) {
            d_buf[i] += 4e-5 * sdre_sim_prng_normal(&g);
        }
        assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, n, w, &loop), SDRE_OK);
        assert_near(loop.k_eff_N_m, clean.k_eff_N_m, 0.003 * clean.k_eff_N_m);
    }
}

/* The collector averages its fraction of each cycle's samples: 1 % of 2000 is 20, of 400 is 4,
 * of 40 rounds to 0 and is taken as 1; the figures equal sdre_sim_loop_analyze()'s with that
 * count. */
static void test_collector_extreme_fraction(void **state)
{
    static const size_t sizes[3] = {2000u, 400u, 40u};
    static const size_t expected_w[3] = {20u, 4u, 1u};
    size_t s;
    (void)state;
    for (s = 0; s < 3u; ++s) {
        sdre_sim_cycles c;
        sdre_sim_loop direct;
        size_t i;
        sdre_sim_cycles_init(&c, SDRE_SIM_CYCLES_EXTREME_FRACTION);
        bilinear(0.1, 1.0e7, 1.0e6, 4.0e4, sizes[s], d_buf, f_buf);
        for (i = 0; i < sizes[s]; ++i) {
            sdre_sim_cycle_sample smp;
            smp.time_s = 0.001 * (double)i;
            smp.block = 0;
            smp.cycle = 1;
            smp.full_cycle = true;
            smp.position_m = d_buf[i];
            smp.force_N = f_buf[i];
            smp.true_position_m = d_buf[i];
            smp.true_force_N = f_buf[i];
            assert_true(sdre_sim_cycles_add(&c, &smp));
        }
        sdre_sim_cycles_finish(&c);
        assert_int_equal(c.result_count, 1);
        assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, sizes[s], expected_w[s], &direct),
                         SDRE_OK);
        assert_near(c.results[0].measured.f_plus_N, direct.f_plus_N, 0.0);
        assert_near(c.results[0].truth.d_minus_m, direct.d_minus_m, 0.0);
        assert_near(c.results[0].measured.k_eff_N_m, direct.k_eff_N_m, 0.0);
        sdre_sim_cycles_free(&c);
    }
}

static void test_invalid_loops(void **state)
{
    sdre_sim_loop loop;
    (void)state;
    ellipse(0.1, 1e6, 1e5, 16u, 0.0, d_buf, f_buf);
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, 16u, 1u, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_loop_analyze(NULL, f_buf, 16u, 1u, &loop), SDRE_INVALID_INPUT);
    assert_true(isnan(loop.k_eff_N_m) && isnan(loop.energy_J) && isnan(loop.strength_N));
    assert_int_equal(sdre_sim_loop_analyze(d_buf, NULL, 16u, 1u, &loop), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, 3u, 1u, &loop), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, 16u, 0u, &loop), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, 16u, 5u, &loop), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, 16u, 4u, &loop), SDRE_OK);
    f_buf[7] = (double)NAN;
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, 16u, 1u, &loop), SDRE_INVALID_INPUT);
    assert_true(isnan(loop.k_eff_N_m) && isnan(loop.xi_eq) && isnan(loop.d_plus_m));
    ellipse(0.1, 1e6, 1e5, 16u, 0.0, d_buf, f_buf);
    d_buf[3] = (double)INFINITY;
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, 16u, 1u, &loop), SDRE_INVALID_INPUT);
    /* no displacement range */
    memset(d_buf, 0, 16u * sizeof(double));
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, 16u, 1u, &loop), SDRE_INVALID_INPUT);
    /* a loop that never crosses zero has no intercept; one with no force has no xi */
    ellipse(0.1, 1e6, 1e5, 16u, 0.0, d_buf, f_buf);
    {
        size_t i;
        for (i = 0; i < 16u; ++i) {
            d_buf[i] += 0.2;
        }
    }
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, 16u, 1u, &loop), SDRE_OK);
    assert_true(isnan(loop.strength_N));
    assert_near(loop.k_eff_N_m, 1e6, 1e-3);
    memset(f_buf, 0, 16u * sizeof(double));
    assert_int_equal(sdre_sim_loop_analyze(d_buf, f_buf, 16u, 1u, &loop), SDRE_OK);
    assert_true(isnan(loop.xi_eq));
    assert_near(loop.k_eff_N_m, 0.0, 0.0);
}

/* Feed the collector one cycle of n samples: measured force = scale x the true one. */
static void feed_cycle(sdre_sim_cycles *c, int32_t block, int32_t cycle, bool full, double k,
                       double scale, size_t n, double *t)
{
    size_t i;
    ellipse(0.05, k, 1e5, n, 0.0, d_buf, f_buf);
    for (i = 0; i < n; ++i) {
        sdre_sim_cycle_sample s;
        s.time_s = *t;
        s.block = block;
        s.cycle = cycle;
        s.full_cycle = full;
        s.position_m = d_buf[i];
        s.force_N = scale * f_buf[i];
        s.offline_force_N = (double)NAN; /* none: the offline loop is NaN */
        s.true_position_m = d_buf[i];
        s.true_force_N = f_buf[i];
        assert_true(sdre_sim_cycles_add(c, &s));
        *t += 0.001;
    }
}

/* Outside-protocol ticks, a ramp-in cycle, two full cycles of block 0 (k 1e6 and 1.1e6), three of
 * block 1 (the third one 5000 samples, beyond the first buffer), a ramp-out: five full cycles
 * analysed in order; block means and variations; measured force 2 % high. */
static void test_collector_groups_cycles(void **state)
{
    sdre_sim_cycles c;
    double t = 0.0;
    (void)state;
    sdre_sim_cycles_init(&c, 0.0);
    feed_cycle(&c, -1, -1, false, 1e6, 1.0, 100u, &t);
    feed_cycle(&c, 0, 0, false, 1e6, 1.0, 200u, &t);
    feed_cycle(&c, 0, 1, true, 1.0e6, 1.02, 400u, &t);
    feed_cycle(&c, 0, 2, true, 1.1e6, 1.02, 400u, &t);
    feed_cycle(&c, 1, 0, true, 2.0e6, 1.02, 800u, &t);
    feed_cycle(&c, 1, 1, true, 2.0e6, 1.02, 800u, &t);
    feed_cycle(&c, 1, 2, true, 2.0e6, 1.02, 5000u, &t);
    feed_cycle(&c, 1, 3, false, 2.0e6, 1.02, 200u, &t);
    feed_cycle(&c, -1, -1, false, 2.0e6, 1.0, 100u, &t);
    sdre_sim_cycles_finish(&c);
    assert_false(c.out_of_memory);
    assert_int_equal(c.result_count, 5);
    assert_int_equal(c.results[0].block, 0);
    assert_int_equal(c.results[0].cycle, 1);
    assert_int_equal(c.results[0].samples, 400);
    assert_near(c.results[0].start_s, 0.300, 1e-9);
    assert_near(c.results[0].end_s, 0.699, 1e-9);
    assert_int_equal(c.results[1].cycle, 2);
    assert_int_equal(c.results[2].block, 1);
    assert_int_equal(c.results[2].cycle, 0);
    assert_int_equal(c.results[4].samples, 5000);
    assert_int_equal(c.results[4].status, SDRE_OK);
    assert_near(c.results[1].truth.k_eff_N_m, 1.1e6, 1e-3);
    assert_near(c.results[1].measured.k_eff_N_m, 1.122e6, 1e-3);
    assert_int_equal(c.block_count, 2);
    assert_int_equal(c.blocks[0].block, 0);
    assert_int_equal(c.blocks[0].cycles, 2);
    assert_near(c.blocks[0].amplitude_m, 0.05, 1e-12);
    assert_near(c.blocks[0].k_eff_true_N_m.mean, 1.05e6, 1e-3);
    assert_near(c.blocks[0].k_eff_true_N_m.variation, 0.1 / 1.05, 1e-9);
    assert_near(c.blocks[0].k_eff_N_m.mean, 1.02 * 1.05e6, 1e-3);
    assert_near(c.blocks[0].max_k_eff_difference, 0.02, 1e-9);
    assert_near(c.blocks[0].energy_true_J.mean, PI * 1e5 * 0.05 * 0.05 * sin(2.0 * PI / 400.0) /
                                                    (2.0 * PI / 400.0),
                1e-6);
    assert_int_equal(c.blocks[1].block, 1);
    assert_int_equal(c.blocks[1].cycles, 3);
    assert_near(c.blocks[1].k_eff_true_N_m.variation, 0.0, 1e-9);
    assert_near(c.blocks[1].xi_eq_true.mean, 1e5 / (2.0 * 2.0e6), 1e-4);
    /* xi = E/(2 pi k d^2) is unchanged by a force scale */
    assert_near(c.blocks[1].max_xi_eq_difference, 0.0, 1e-9);
    assert_near(c.blocks[1].strength_N.mean, 1.02 * 1e5 * 0.05, 1e-6);
    sdre_sim_cycles_free(&c);
    assert_int_equal(c.result_count, 0);
    assert_null(c.results);
}

/* A cycle too short to analyse is listed with its status and left out of its block's summary. */
static void test_collector_short_cycle(void **state)
{
    sdre_sim_cycles c;
    double t = 0.0;
    (void)state;
    sdre_sim_cycles_init(&c, 0.0);
    feed_cycle(&c, 2, 0, true, 1e6, 1.0, 3u, &t);
    feed_cycle(&c, 2, 1, true, 1e6, 1.0, 100u, &t);
    sdre_sim_cycles_finish(&c);
    assert_int_equal(c.result_count, 2);
    assert_int_equal(c.results[0].status, SDRE_INVALID_INPUT);
    assert_int_equal(c.results[1].status, SDRE_OK);
    assert_int_equal(c.block_count, 1);
    assert_int_equal(c.blocks[0].cycles, 1);
    sdre_sim_cycles_free(&c);
}

static char *read_all(FILE *f)
{
    long len;
    char *text;
    fflush(f);
    len = ftell(f);
    text = (char *)malloc((size_t)len + 1u);
    rewind(f);
    assert_int_equal(fread(text, 1, (size_t)len, f), (size_t)len);
    text[len] = '\0';
    return text;
}

static void test_json_and_csv(void **state)
{
    sdre_sim_cycles c;
    double t = 0.0;
    FILE *f;
    char *text;
    (void)state;
    sdre_sim_cycles_init(&c, 0.0);
    sdre_sim_cycles_finish(&c);
    f = tmpfile();
    assert_non_null(f);
    sdre_sim_cycles_write_json(f, &c);
    text = read_all(f);
    assert_string_equal(text, "  \"cycles\": [],\n  \"blocks\": []");
    free(text);
    fclose(f);

    feed_cycle(&c, 0, 1, true, 1.0e6, 1.0, 400u, &t);
    feed_cycle(&c, 0, 2, true, 1.0e6, 1.0, 400u, &t);
    sdre_sim_cycles_finish(&c);
    f = tmpfile();
    sdre_sim_cycles_write_json(f, &c);
    text = read_all(f);
    assert_non_null(strstr(text, "\"cycles\": [\n    {\"block\": 0, \"cycle\": 1, \"samples\": 400,"));
    assert_non_null(strstr(text, "\"k_eff_N_m\": 1000000, \"k_eff_true_N_m\": 1000000,"));
    assert_non_null(strstr(text, "\"status\": \"ok\"},\n    {\"block\": 0, \"cycle\": 2,"));
    assert_non_null(strstr(text, "\"blocks\": [\n    {\"block\": 0, \"cycles\": 2,"));
    assert_non_null(strstr(text, "\"k_eff_mean_N_m\": 1000000, \"k_eff_variation\": 0,"));
    assert_non_null(strstr(text, "\"max_k_eff_difference\": 0, \"max_xi_eq_difference\": 0}\n  ]"));
    free(text);
    fclose(f);

    f = tmpfile();
    sdre_sim_cycles_write_csv(f, &c);
    text = read_all(f);
    assert_non_null(strstr(text, "block,cycle,samples,start_s,end_s,k_eff_N_m,k_eff_true_N_m,"
                                 "xi_eq,xi_eq_true,energy_J,energy_true_J,d_plus_m,d_minus_m,"
                                 "f_plus_N,f_minus_N,strength_N,"));
    assert_non_null(strstr(text, ",status\n0,1,400,0,0.399,1000000,1000000,"));
    assert_non_null(strstr(text, ",ok\n0,2,400,0.4,"));
    free(text);
    fclose(f);
    sdre_sim_cycles_free(&c);
}

/* The offline force estimate against a synthetic run whose force is known. The actuator moves
 * as y = D sin(theta), theta = w t, at 1 kHz, except for a stick of `stick` ticks at the first
 * positive extreme (theta held at pi/2: v = a = 0) during which the rod's friction turns from
 * +F_f to -F_f in a straight line; the specimen is linear viscoelastic, F = k y + c v (constant
 * in the stick), and the load pressure is exactly p = (F + m a + sigma v + rod friction) / A_p. */
#define OFF_N 3000u
#define OFF_TICK 0.001
#define OFF_D 0.1
#define OFF_W PI               /* a 2 s period */
#define OFF_K 1.0e5            /* N/m: k D = 10 kN */
#define OFF_C 2.0e4            /* N s/m */
#define OFF_STICK_AT 500u      /* theta = pi/2 there */
static double off_y[OFF_N], off_p[OFF_N], off_f[OFF_N], off_est[OFF_N], off_work[2u * OFF_N];

static sdre_sim_offline_model off_model(void)
{
    sdre_sim_offline_model m;
    m.piston_area_m2 = 0.01;
    m.mass_kg = 441.0;
    m.viscous_Ns_m = 23555.0;
    m.friction_N = 993.26;
    m.stick_speed_m_s = 0.002;
    return m;
}

static void offline_run(size_t stick)
{
    const sdre_sim_offline_model m = off_model();
    size_t i;
    for (i = 0; i < OFF_N; ++i) {
        const bool stuck = stick > 0u && i >= OFF_STICK_AT && i <= OFF_STICK_AT + stick;
        const size_t k = i < OFF_STICK_AT ? i : (stuck ? OFF_STICK_AT : i - stick);
        const double th = OFF_W * OFF_TICK * (double)k;
        const double v = stuck ? 0.0 : OFF_W * OFF_D * cos(th);
        const double a = stuck ? 0.0 : -OFF_W * OFF_W * OFF_D * sin(th);
        double rod = v >= 0.0 ? m.friction_N : -m.friction_N;
        if (stuck) {
            rod = m.friction_N * (1.0 - 2.0 * (double)(i - OFF_STICK_AT) / (double)stick);
        }
        off_y[i] = OFF_D * sin(th);
        off_f[i] = OFF_K * off_y[i] + OFF_C * v;
        off_p[i] = (off_f[i] + m.mass_kg * a + m.viscous_Ns_m * v + rod) / m.piston_area_m2;
    }
}

/* max |estimate - F| over ticks [from, to) */
static double off_max_error(size_t from, size_t to)
{
    double e = 0.0;
    size_t i;
    for (i = from; i < to; ++i) {
        e = fmax(e, fabs(off_est[i] - off_f[i]));
    }
    return e;
}

/* No stick: the fit of a sine over 41 ms and the straight line across the stick band at the
 * reversals (|v| < 2 mm/s over +-2 ms) leave the force within 0.2 % of k D everywhere but the
 * first and last 20 ticks (shortened windows). */
static void test_offline_force_sine(void **state)
{
    const sdre_sim_offline_model m = off_model();
    (void)state;
    offline_run(0u);
    assert_int_equal(sdre_sim_offline_force(off_y, off_p, OFF_N, OFF_TICK, 20u, 5u, &m,
                                            off_work, off_est),
                     SDRE_OK);
    assert_in_range_d(off_max_error(20u, OFF_N - 20u), 0.0, 0.002 * OFF_K * OFF_D);
    /* the ends: the window shortened symmetrically, still the sine's force within 1 % */
    assert_in_range_d(off_max_error(1u, 20u), 0.0, 0.01 * OFF_K * OFF_D);
}

/* A 10 ms stick whose friction flips by 2 F_f (2 kN) while the table is still: bridged, the
 * estimate stays within 1 % of k D around it (86 N here: the fit's window across the
 * acceleration's jumps) and within 0.2 % of k D beyond 60 ticks of it; unbridged (a stick speed
 * below every speed) the flip shows (123 N). */
static void test_offline_force_stick(void **state)
{
    sdre_sim_offline_model m = off_model();
    const double tol = 0.01 * OFF_K * OFF_D;
    (void)state;
    offline_run(10u);
    assert_int_equal(sdre_sim_offline_force(off_y, off_p, OFF_N, OFF_TICK, 20u, 5u, &m,
                                            off_work, off_est),
                     SDRE_OK);
    assert_in_range_d(off_max_error(OFF_STICK_AT - 60u, OFF_STICK_AT + 71u), 0.0, tol);
    assert_in_range_d(fmax(off_max_error(20u, OFF_STICK_AT - 60u),
                           off_max_error(OFF_STICK_AT + 71u, OFF_N - 20u)),
                      0.0, 0.002 * OFF_K * OFF_D);
    m.stick_speed_m_s = 1e-12;
    assert_int_equal(sdre_sim_offline_force(off_y, off_p, OFF_N, OFF_TICK, 20u, 5u, &m,
                                            off_work, off_est),
                     SDRE_OK);
    assert_true(off_max_error(OFF_STICK_AT - 60u, OFF_STICK_AT + 71u) > tol);
}

/* half_width 0: no fit, v = a = 0, so the whole record is one stick interval without ticks
 * either side, left alone: F = A_p p - F_f (v = 0 counts as positive). */
static void test_offline_force_no_window(void **state)
{
    const sdre_sim_offline_model m = off_model();
    const double y[4] = {0.0, 0.001, 0.002, 0.003};
    const double p[4] = {1.0e6, 2.0e6, 3.0e6, 4.0e6};
    double work[8], f[4];
    (void)state;
    assert_int_equal(sdre_sim_offline_force(y, p, 4u, OFF_TICK, 0u, 1u, &m, work, f), SDRE_OK);
    assert_near(f[0], 0.01 * 1.0e6 - m.friction_N, 1e-9);
    assert_near(f[3], 0.01 * 4.0e6 - m.friction_N, 1e-9);
}

/* NULL pointers, n < 3, a bad tick or stick side, a bad model figure: refused, output untouched. */
static void test_offline_force_invalid(void **state)
{
    const sdre_sim_offline_model good = off_model();
    sdre_sim_offline_model m;
    double y[3] = {0.0, 0.001, 0.002}, p[3] = {0.0, 0.0, 0.0}, work[6], f[3] = {7.0, 7.0, 7.0};
    size_t k;
    (void)state;
    assert_int_equal(sdre_sim_offline_force(NULL, p, 3u, OFF_TICK, 1u, 1u, &good, work, f),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_offline_force(y, NULL, 3u, OFF_TICK, 1u, 1u, &good, work, f),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_offline_force(y, p, 3u, OFF_TICK, 1u, 1u, NULL, work, f),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_offline_force(y, p, 3u, OFF_TICK, 1u, 1u, &good, NULL, f),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_offline_force(y, p, 3u, OFF_TICK, 1u, 1u, &good, work, NULL),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_offline_force(y, p, 2u, OFF_TICK, 1u, 1u, &good, work, f),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_offline_force(y, p, 3u, 0.0, 1u, 1u, &good, work, f),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_offline_force(y, p, 3u, (double)INFINITY, 1u, 1u, &good, work, f),
                     SDRE_INVALID_INPUT);
    assert_int_equal(sdre_sim_offline_force(y, p, 3u, OFF_TICK, 1u, 0u, &good, work, f),
                     SDRE_INVALID_INPUT);
    for (k = 0; k < 7u; ++k) {
        m = good;
        switch (k) {
        case 0: m.piston_area_m2 = -0.01; break;
        case 1: m.mass_kg = -1.0; break;
        case 2: m.viscous_Ns_m = -1.0; break;
        case 3: m.friction_N = -1.0; break;
        case 4: m.stick_speed_m_s = 0.0; break;
        case 5: m.friction_N = (double)NAN; break;
        default: m.mass_kg = (double)INFINITY; break;
        }
        assert_int_equal(sdre_sim_offline_force(y, p, 3u, OFF_TICK, 1u, 1u, &m, work, f),
                         SDRE_INVALID_INPUT);
    }
    assert_near(f[0], 7.0, 0.0);
    assert_near(f[2], 7.0, 0.0);
}

/* The collector after the run: a full cycle of the synthetic run inside 1.5 s of protocol
 * recorded (measured position and pressure; a tick outside the protocol is not kept), with a
 * real-time estimate 10 % high as the measured force: the cycle results keep it (k_eff 10 %
 * high), the offline loop beside is within 1 % of the true loop's, and the JSON names both. */
static void test_collector_offline(void **state)
{
    const sdre_sim_offline_model m = off_model();
    sdre_sim_cycles c;
    FILE *f;
    char *text;
    size_t i;
    (void)state;
    offline_run(0u);
    sdre_sim_cycles_init(&c, SDRE_SIM_CYCLES_EXTREME_FRACTION);
    for (i = 0; i < OFF_N; ++i) {
        sdre_sim_cycle_sample s;
        s.time_s = OFF_TICK * (double)i;
        s.block = 0;
        s.cycle = i >= 250u && i < 2250u ? 1 : -1; /* one full cycle from the zero crossing */
        s.full_cycle = s.cycle >= 0;
        s.position_m = off_y[i];
        s.force_N = 1.1 * off_f[i];
        s.offline_force_N = 0.0; /* replaced by the offline estimate */
        s.true_position_m = off_y[i];
        s.true_force_N = off_f[i];
        assert_true(sdre_sim_cycles_record(&c, &s, off_p[i]));
    }
    {
        /* outside a protocol: not kept */
        sdre_sim_cycle_sample s;
        memset(&s, 0, sizeof(s));
        s.block = -1;
        assert_true(sdre_sim_cycles_record(&c, &s, 0.0));
        assert_int_equal(c.run_count, OFF_N);
    }
    assert_true(sdre_sim_cycles_finish_offline(&c, &m, OFF_TICK));
    assert_int_equal(c.result_count, 1u);
    assert_int_equal(c.results[0].status, SDRE_OK);
    assert_near(c.results[0].offline.k_eff_N_m / c.results[0].truth.k_eff_N_m, 1.0, 0.01);
    assert_near(c.results[0].offline.xi_eq / c.results[0].truth.xi_eq, 1.0, 0.01);
    assert_near(c.results[0].measured.k_eff_N_m / c.results[0].truth.k_eff_N_m, 1.1, 1e-9);
    f = tmpfile();
    assert_non_null(f);
    sdre_sim_cycles_write_json(f, &c);
    text = read_all(f);
    assert_non_null(strstr(text, "\"k_eff_offline_N_m\": "));
    assert_non_null(strstr(text, "\"k_eff_difference\": 0.1"));
    assert_non_null(strstr(text, "\"k_eff_offline_difference\": "));
    free(text);
    fclose(f);
    sdre_sim_cycles_free(&c);

    /* a refused model: false, and the cycle is still the controller force's (10 % high), with
     * the offline figures NaN and null in the JSON */
    sdre_sim_cycles_init(&c, SDRE_SIM_CYCLES_EXTREME_FRACTION);
    for (i = 0; i < OFF_N; ++i) {
        sdre_sim_cycle_sample s;
        s.time_s = OFF_TICK * (double)i;
        s.block = 0;
        s.cycle = i >= 250u && i < 2250u ? 1 : -1;
        s.full_cycle = s.cycle >= 0;
        s.position_m = off_y[i];
        s.force_N = 1.1 * off_f[i];
        s.offline_force_N = 0.0;
        s.true_position_m = off_y[i];
        s.true_force_N = off_f[i];
        assert_true(sdre_sim_cycles_record(&c, &s, off_p[i]));
    }
    {
        sdre_sim_offline_model bad = m;
        bad.mass_kg = -1.0;
        assert_false(sdre_sim_cycles_finish_offline(&c, &bad, OFF_TICK));
    }
    assert_int_equal(c.result_count, 1u);
    assert_false(c.out_of_memory);
    assert_near(c.results[0].measured.k_eff_N_m / c.results[0].truth.k_eff_N_m, 1.1, 1e-9);
    assert_true(isnan(c.results[0].offline.k_eff_N_m) && isnan(c.results[0].offline.xi_eq));
    f = tmpfile();
    assert_non_null(f);
    sdre_sim_cycles_write_json(f, &c);
    text = read_all(f);
    assert_non_null(strstr(text, "\"k_eff_offline_N_m\": null"));
    free(text);
    fclose(f);
    sdre_sim_cycles_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ellipse_sampled_peaks),
        cmocka_unit_test(test_ellipse_peaks_between_samples),
        cmocka_unit_test(test_bilinear),
        cmocka_unit_test(test_rigid_plastic),
        cmocka_unit_test(test_extreme_window_takes_the_approach),
        cmocka_unit_test(test_extreme_window_wraps),
        cmocka_unit_test(test_noise_robustness),
        cmocka_unit_test(test_noisy_position_extreme),
        cmocka_unit_test(test_collector_extreme_fraction),
        cmocka_unit_test(test_invalid_loops),
        cmocka_unit_test(test_collector_groups_cycles),
        cmocka_unit_test(test_collector_short_cycle),
        cmocka_unit_test(test_json_and_csv),
        cmocka_unit_test(test_offline_force_sine),
        cmocka_unit_test(test_offline_force_stick),
        cmocka_unit_test(test_offline_force_no_window),
        cmocka_unit_test(test_offline_force_invalid),
        cmocka_unit_test(test_collector_offline),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
