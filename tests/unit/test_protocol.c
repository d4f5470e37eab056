/* Test protocols: the shapes against closed forms (a sine's cycles, the triangle's straight
 * stretches and peaks, moves, holds) and against the smooth step computed here by quadrature of
 * x^5 (1 - x)^5 / B(6, 6); every derivative against a fourth-order central difference of the
 * order below; continuity and rest at every block boundary; the qualification sequence's
 * amplitudes, frequency and cycle counts; the block/cycle bookkeeping; every error status. */
#include "test_util.h"
#include "sdre_protocol.h"

#include <string.h>

#define PI 3.14159265358979323846

/* I_x(6, 6) = 2772 * integral_0^x s^5 (1 - s)^5 ds, composite Simpson (independent of the
 * module's polynomial). */
static double beta66(double x)
{
    const int n = 400;
    const double h = x / n;
    double sum = 0.0;
    int i;
    for (i = 0; i <= n; ++i) {
        const double s = i * h;
        const double f = pow(s, 5.0) * pow(1.0 - s, 5.0);
        sum += ((i == 0 || i == n) ? 1.0 : ((i % 2) ? 4.0 : 2.0)) * f;
    }
    return 2772.0 * sum * h / 3.0;
}

/* integral_0^x I_s(6, 6) ds by Simpson over beta66. */
static double beta66_integral(double x)
{
    const int n = 200;
    const double h = x / n;
    double sum = 0.0;
    int i;
    for (i = 0; i <= n; ++i) {
        sum += ((i == 0 || i == n) ? 1.0 : ((i % 2) ? 4.0 : 2.0)) * beta66(i * h);
    }
    return sum * h / 3.0;
}

static sdre_protocol_block sine_block(double a, double f, uint32_t cycles, uint32_t ramps)
{
    sdre_protocol_block b;
    memset(&b, 0, sizeof b);
    b.kind = SDRE_PROTOCOL_SINE;
    b.amplitude_m = a;
    b.frequency_hz = f;
    b.cycles = cycles;
    b.ramp_cycles = ramps;
    return b;
}

static sdre_protocol_block triangle_block(double a, double f, double v, double turn_s,
                                          uint32_t cycles)
{
    sdre_protocol_block b = sine_block(a, f, cycles, 1u);
    b.kind = SDRE_PROTOCOL_TRIANGLE;
    b.peak_velocity_m_s = v;
    b.transition_s = turn_s;
    return b;
}

static sdre_protocol_block hold_block(double d)
{
    sdre_protocol_block b;
    memset(&b, 0, sizeof b);
    b.kind = SDRE_PROTOCOL_HOLD;
    b.duration_s = d;
    return b;
}

static sdre_protocol_block move_block(double target, double v, double ramp_s)
{
    sdre_protocol_block b;
    memset(&b, 0, sizeof b);
    b.kind = SDRE_PROTOCOL_MOVE;
    b.target_m = target;
    b.peak_velocity_m_s = v;
    b.transition_s = ramp_s;
    return b;
}

static sdre_flat_reference eval_at(const sdre_protocol *p, double t, sdre_protocol_where *w)
{
    sdre_flat_reference r;
    sdre_protocol_where local;
    assert_int_equal(sdre_protocol_eval(p, t, &r, w != NULL ? w : &local), SDRE_OK);
    return r;
}

/* One protocol with every kind and both directions, from 0.01 m. */
static void mixed_protocol(sdre_protocol *p)
{
    const sdre_protocol_block blocks[] = {
        sine_block(0.05, 0.5, 2u, 1u),
        hold_block(0.3),
        triangle_block(0.04, 0.25, 0.0, 0.4, 2u),
        move_block(-0.08, 0.1, 0.2),
        triangle_block(0.03, 0.0, 0.12, 0.3, 1u),
        move_block(0.05, 0.05, 0.5),
        sine_block(0.02, 0.0, 1u, 2u),
        move_block(0.052, 0.2, 0.1), /* too short: 2 mm lowers the speed to 0.02 m/s */
        move_block(0.052, 0.2, 0.1), /* no distance: skipped */
    };
    sdre_protocol_block b[9];
    memcpy(b, blocks, sizeof b);
    b[6].peak_velocity_m_s = 0.1; /* sine from its peak speed */
    assert_int_equal(sdre_protocol_init(p, b, 9u, 0.01, NULL), SDRE_OK);
}

static void test_sine_closed_form(void **state)
{
    sdre_protocol p;
    const sdre_protocol_block b = sine_block(0.05, 0.5, 3u, 1u);
    const double w = 2.0 * PI * 0.5, c = 0.02;
    int i, k;
    (void)state;
    assert_int_equal(sdre_protocol_init(&p, &b, 1u, c, NULL), SDRE_OK);
    ASSERT_CLOSE(p.start_s[1], 10.0, 1e-15, 1.0); /* (3 + 2) cycles of 2 s */
    /* full cycles: the sine and its derivatives exactly */
    for (i = 0; i <= 60; ++i) {
        const double t = 2.0 + 6.0 * i / 60.0;
        const sdre_flat_reference r = eval_at(&p, t, NULL);
        for (k = 0; k <= 5; ++k) {
            const double want = (k == 0 ? c : 0.0) + 0.05 * pow(w, k) * sin(w * t + k * PI / 2.0);
            ASSERT_CLOSE(r.y[k], want, 1e-12, 0.05 * pow(w, k));
        }
    }
    /* ramp-in and ramp-out: the envelope is I_x(6, 6) over one cycle */
    for (i = 1; i < 20; ++i) {
        const double x = i / 20.0;
        const double in = eval_at(&p, 2.0 * x, NULL).y[0];
        const double out = eval_at(&p, 10.0 - 2.0 * x, NULL).y[0];
        ASSERT_CLOSE(in, c + 0.05 * beta66(x) * sin(w * 2.0 * x), 1e-10, 0.05);
        ASSERT_CLOSE(out, c + 0.05 * beta66(x) * sin(w * (10.0 - 2.0 * x)), 1e-10, 0.05);
    }
}

static void test_triangle_closed_form(void **state)
{
    sdre_protocol p;
    const double a = 0.04, period = 4.0, turn = 0.4;
    /* the turn loses 2 turn V integral_0^1/2 S against a sharp triangle */
    const double loss = beta66_integral(0.5);
    const double v = a / (period / 4.0 - 2.0 * loss * turn);
    const sdre_protocol_block b = triangle_block(a, 1.0 / period, 0.0, turn, 2u);
    sdre_protocol q;
    sdre_protocol_block bv = triangle_block(a, 0.0, 0.1, turn, 2u);
    int i, k;
    (void)state;
    assert_int_equal(sdre_protocol_init(&p, &b, 1u, 0.0, NULL), SDRE_OK);
    for (i = 0; i < 2; ++i) {
        const double t0 = period * (1 + i); /* full cycles 1 and 2 */
        sdre_flat_reference r;
        /* straight stretches: y = +-v (t - t_cross), velocity +-v, no higher derivative */
        r = eval_at(&p, t0 + 0.3, NULL);
        ASSERT_CLOSE(r.y[0], v * 0.3, 1e-9, a); /* v from the quadrature of the loss */
        ASSERT_CLOSE(r.y[1], v, 1e-9, v);
        for (k = 2; k <= 5; ++k) {
            assert_true(r.y[k] == 0.0);
        }
        r = eval_at(&p, t0 + 0.5 * period + 0.5, NULL);
        ASSERT_CLOSE(r.y[0], -v * 0.5, 1e-9, a);
        ASSERT_CLOSE(r.y[1], -v, 1e-9, v);
        r = eval_at(&p, t0 + period - 0.6, NULL);
        ASSERT_CLOSE(r.y[0], -v * 0.6, 1e-9, a);
        /* the turns reach the amplitude, at rest */
        r = eval_at(&p, t0 + 0.25 * period, NULL);
        ASSERT_CLOSE(r.y[0], a, 1e-12, a);
        assert_true(fabs(r.y[1]) < 1e-12);
        r = eval_at(&p, t0 + 0.75 * period, NULL);
        ASSERT_CLOSE(r.y[0], -a, 1e-12, a);
        /* inside a turn: v (1 - 2 S) */
        r = eval_at(&p, t0 + 0.25 * period - 0.5 * turn + 0.25 * turn, NULL);
        ASSERT_CLOSE(r.y[1], v * (1.0 - 2.0 * beta66(0.25)), 1e-10, v);
    }
    /* from a peak speed: T = 4 (A/V + 2 loss turn), the straight stretches at that speed */
    assert_int_equal(sdre_protocol_init(&q, &bv, 1u, 0.0, NULL), SDRE_OK);
    ASSERT_CLOSE(q.period_s[0], 4.0 * (a / 0.1 + 2.0 * loss * turn), 1e-10, 1.0);
    ASSERT_CLOSE(eval_at(&q, q.period_s[0] + 0.05, NULL).y[1], 0.1, 1e-12, 0.1);
    /* a sine from its peak speed: T = 2 pi A / V */
    bv = sine_block(a, 0.0, 1u, 1u);
    bv.peak_velocity_m_s = 0.1;
    assert_int_equal(sdre_protocol_init(&q, &bv, 1u, 0.0, NULL), SDRE_OK);
    ASSERT_CLOSE(q.period_s[0], 2.0 * PI * a / 0.1, 1e-14, 1.0);
    ASSERT_CLOSE(eval_at(&q, q.period_s[0], NULL).y[1], 0.1, 1e-12, 0.1);
}

static void test_move_and_hold(void **state)
{
    sdre_protocol p;
    const sdre_protocol_block b[4] = {hold_block(1.0), move_block(-0.1, 0.05, 0.2),
                                      move_block(-0.099, 0.05, 0.2), hold_block(0.0)};
    sdre_flat_reference r;
    int k;
    (void)state;
    assert_int_equal(sdre_protocol_init(&p, b, 4u, 0.02, NULL), SDRE_OK);
    /* 0.12 m at 0.05 m/s: 2.4 s of cruise-equivalent plus one transition */
    ASSERT_CLOSE(p.start_s[2] - p.start_s[1], 0.12 / 0.05 + 0.2, 1e-14, 1.0);
    /* 1 mm with a 0.2 s transition: the speed drops to 5 mm/s, 0.4 s */
    ASSERT_CLOSE(p.start_s[3] - p.start_s[2], 0.4, 1e-14, 1.0);
    ASSERT_CLOSE(p.speed_m_s[2], 0.005, 1e-14, 0.005);
    ASSERT_CLOSE(p.min_position_m, -0.1, 1e-15, 0.1);
    ASSERT_CLOSE(p.max_position_m, 0.02, 1e-15, 0.1);
    r = eval_at(&p, 0.5, NULL);
    assert_true(r.y[0] == 0.02);
    for (k = 1; k <= 5; ++k) {
        assert_true(r.y[k] == 0.0);
    }
    /* cruise: at -0.05 m/s, on the line through the midpoint of the move */
    r = eval_at(&p, 1.0 + 1.3, NULL);
    ASSERT_CLOSE(r.y[1], -0.05, 1e-14, 0.05);
    ASSERT_CLOSE(r.y[0], -0.04, 1e-12, 0.1);
    /* speeding up: V t_s S_int(tau / t_s), velocity V S */
    r = eval_at(&p, 1.0 + 0.05, NULL);
    ASSERT_CLOSE(r.y[0], 0.02 - 0.05 * 0.2 * beta66_integral(0.25), 1e-10, 0.1);
    ASSERT_CLOSE(r.y[1], -0.05 * beta66(0.25), 1e-10, 0.05);
    /* the end of each move is its target, and the final position the last */
    ASSERT_CLOSE(eval_at(&p, p.start_s[2], NULL).y[0], -0.1, 1e-12, 0.1);
    ASSERT_CLOSE(eval_at(&p, p.start_s[3] - 1e-12, NULL).y[0], -0.099, 1e-9, 0.1);
    ASSERT_CLOSE(eval_at(&p, 100.0, NULL).y[0], -0.099, 1e-15, 0.1);
}

/* Every order against the integral of the next: y^(k-1)(t) - y^(k-1)(t_0) and Simpson's rule
 * over y^(k) from t_0, at every step of h. Integration, not differencing: y^(6) jumps where the
 * pieces join (S^(6)(0) = 462 * 720), which a difference of y^(4) would turn into an O(h) error
 * of y^(5); Simpson's rule sees it as O(h^3) on one panel. */
static void check_derivatives(const sdre_protocol *p, double t0, double t1, double h,
                              const double scale[6])
{
    double acc[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    const sdre_flat_reference first = eval_at(p, t0, NULL);
    sdre_flat_reference r0 = first;
    double t = t0;
    int k;
    while (t < t1) {
        const sdre_flat_reference r1 = eval_at(p, t + h, NULL);
        const sdre_flat_reference r2 = eval_at(p, t + 2.0 * h, NULL);
        for (k = 1; k <= 5; ++k) {
            acc[k] += h / 3.0 * (r0.y[k] + 4.0 * r1.y[k] + r2.y[k]);
            if (!(fabs(acc[k] - (r2.y[k - 1] - first.y[k - 1])) <= 1e-7 * scale[k - 1])) {
                fail_msg("t = %.9g, order %d: change %.12g, integral of the next %.12g "
                         "(scale %.3g)",
                         t + 2.0 * h, k - 1, r2.y[k - 1] - first.y[k - 1], acc[k],
                         scale[k - 1]);
            }
        }
        r0 = r2;
        t += 2.0 * h;
    }
}

static void test_derivatives_differences(void **state)
{
    sdre_protocol p;
    double peak[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    int i, k;
    (void)state;
    mixed_protocol(&p);
    /* the scale of each order: its largest value over the protocol */
    for (i = 0; i <= 20000; ++i) {
        const sdre_flat_reference r = eval_at(&p, p.start_s[p.count] * i / 20000.0, NULL);
        for (k = 0; k <= 5; ++k) {
            peak[k] = fmax(peak[k], fabs(r.y[k]));
        }
    }
    for (k = 0; k <= 5; ++k) {
        assert_true(peak[k] > 0.0);
    }
    check_derivatives(&p, -0.1, p.start_s[p.count] + 0.1, 1e-4, peak);
}

static void test_boundaries_continuous(void **state)
{
    sdre_protocol p;
    size_t i;
    int k;
    (void)state;
    mixed_protocol(&p);
    for (i = 0; i <= p.count; ++i) {
        const double tb = p.start_s[i];
        const sdre_flat_reference before = eval_at(&p, tb - 1e-9, NULL);
        const sdre_flat_reference at = eval_at(&p, tb, NULL);
        const sdre_flat_reference after = eval_at(&p, tb + 1e-9, NULL);
        /* at rest at every boundary: the position of the block start, derivatives 0 */
        ASSERT_CLOSE(at.y[0], p.start_m[i], 1e-12, 0.1);
        for (k = 0; k <= 5; ++k) {
            /* a C^5 function at rest: order k moves by O(dt^(6 - k)) within dt */
            const double tol = k == 0 ? 1e-12 : 1e-6;
            if (!(fabs(before.y[k] - (k == 0 ? p.start_m[i] : 0.0)) <= tol &&
                  fabs(after.y[k] - (k == 0 ? p.start_m[i] : 0.0)) <= tol)) {
                fail_msg("boundary %zu, order %d: %.6g before, %.6g after", i, k,
                         before.y[k], after.y[k]);
            }
            if (k > 0) {
                assert_true(fabs(at.y[k]) <= 1e-6);
            }
        }
    }
    /* the protocol stays within its extent */
    for (i = 0; i <= 10000; ++i) {
        const double y = eval_at(&p, p.start_s[p.count] * (double)i / 10000.0, NULL).y[0];
        assert_true(y >= p.min_position_m - 1e-12 && y <= p.max_position_m + 1e-12);
    }
    ASSERT_CLOSE(p.min_position_m, -0.11, 1e-12, 0.1);
    ASSERT_CLOSE(p.max_position_m, 0.07, 1e-12, 0.1);
}

static void test_where(void **state)
{
    sdre_protocol p;
    const sdre_protocol_block b[3] = {sine_block(0.01, 1.0, 2u, 1u), hold_block(0.5),
                                      triangle_block(0.01, 1.0, 0.0, 0.1, 1u)};
    sdre_protocol_where w;
    static const struct {
        double t;
        int32_t block, cycle;
        bool full;
    } want[] = {
        {-0.5, -1, -1, false}, {0.0, 0, 0, false}, {0.99, 0, 0, false}, {1.0, 0, 1, true},
        {2.5, 0, 2, true},     {3.2, 0, 3, false}, {3.999, 0, 3, false}, {4.0, 1, -1, false},
        {4.49, 1, -1, false},  {4.5, 2, 0, false}, {5.7, 2, 1, true},   {7.4, 2, 2, false},
        {7.5, -1, -1, false},  {50.0, -1, -1, false},
    };
    size_t i;
    (void)state;
    assert_int_equal(sdre_protocol_init(&p, b, 3u, 0.0, NULL), SDRE_OK);
    for (i = 0; i < sizeof want / sizeof want[0]; ++i) {
        (void)eval_at(&p, want[i].t, &w);
        if (w.block != want[i].block || w.cycle != want[i].cycle ||
            w.full_cycle != want[i].full) {
            fail_msg("t = %g: block %d cycle %d full %d, expected %d %d %d", want[i].t,
                     (int)w.block, (int)w.cycle, (int)w.full_cycle, (int)want[i].block,
                     (int)want[i].cycle, (int)want[i].full);
        }
    }
}

static void test_qualification(void **state)
{
    sdre_protocol_block b[SDRE_PROTOCOL_QUALIFICATION_BLOCKS];
    sdre_protocol p;
    const double d = 0.1, tm = 2.0;
    static const double fraction[5] = {0.25, 0.5, 0.67, 1.0, 0.75};
    static const uint32_t cycles[5] = {3u, 3u, 3u, 3u, 12u};
    int full[5] = {0, 0, 0, 0, 0};
    double peak[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
    int32_t last_block = -2, last_cycle = -2;
    size_t i;
    (void)state;
    assert_int_equal(sdre_protocol_qualification(d, tm, 12u, b), SDRE_OK);
    for (i = 0; i < SDRE_PROTOCOL_QUALIFICATION_BLOCKS; ++i) {
        if (i % 2u == 1u) {
            assert_int_equal(b[i].kind, SDRE_PROTOCOL_HOLD);
            ASSERT_CLOSE(b[i].duration_s, 1.0, 1e-15, 1.0);
        } else {
            assert_int_equal(b[i].kind, SDRE_PROTOCOL_SINE);
            ASSERT_CLOSE(b[i].amplitude_m, fraction[i / 2u] * d, 1e-15, d);
            ASSERT_CLOSE(b[i].frequency_hz, 0.5, 1e-15, 1.0);
            assert_int_equal(b[i].cycles, cycles[i / 2u]);
            assert_int_equal(b[i].ramp_cycles, 1u);
        }
    }
    assert_int_equal(sdre_protocol_init(&p, b, SDRE_PROTOCOL_QUALIFICATION_BLOCKS, 0.0, NULL),
                     SDRE_OK);
    /* (5 x 4 + 14) cycles of 2 s and four pauses of 1 s */
    ASSERT_CLOSE(p.start_s[p.count], 34.0 * 2.0 + 4.0, 1e-12, 1.0);
    ASSERT_CLOSE(p.max_position_m, d, 1e-15, d);
    ASSERT_CLOSE(p.min_position_m, -d, 1e-15, d);
    /* count the full cycles of each sine and their peak from the evaluation itself */
    for (i = 0; i <= 72000u; ++i) {
        sdre_protocol_where w;
        const sdre_flat_reference r = eval_at(&p, (double)i * 1e-3, &w);
        if (w.full_cycle) {
            assert_true(w.block % 2 == 0);
            if (w.block != last_block || w.cycle != last_cycle) {
                full[w.block / 2]++;
            }
            peak[w.block / 2] = fmax(peak[w.block / 2], fabs(r.y[0]));
        }
        last_block = w.block;
        last_cycle = w.cycle;
    }
    for (i = 0; i < 5u; ++i) {
        assert_int_equal(full[i], (int)cycles[i]);
        ASSERT_CLOSE(peak[i], fraction[i] * d, 1e-6, d);
    }
    /* the ASCE minimum of 10 cycles at 0.75 D */
    assert_int_equal(sdre_protocol_qualification(d, tm, SDRE_PROTOCOL_QUALIFICATION_MIN_FINAL_CYCLES,
                                                 b),
                     SDRE_OK);
    assert_int_equal(b[8].cycles, 10u);
}

static void test_errors(void **state)
{
    sdre_protocol p, copy;
    sdre_protocol_block b, q[SDRE_PROTOCOL_QUALIFICATION_BLOCKS];
    sdre_protocol_block many[SDRE_PROTOCOL_MAX_BLOCKS + 1u];
    sdre_flat_reference r, r0;
    sdre_protocol_where w, w0 = {7, 7, true};
    size_t bad = 99u, i;
    (void)state;

    /* block checks, one field at a time */
    assert_int_equal(sdre_protocol_block_check(NULL), SDRE_INVALID_INPUT);
    b = hold_block(-1.0);
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = hold_block((double)INFINITY);
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = hold_block(0.0);
    b.kind = (sdre_protocol_kind)9;
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = move_block((double)NAN, 0.1, 0.1);
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = move_block(0.1, 0.0, 0.1);
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = move_block(0.1, 0.1, 0.0);
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = sine_block(0.0, 1.0, 1u, 1u);
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = sine_block(0.01, -1.0, 1u, 1u);
    b.peak_velocity_m_s = 0.1; /* a period from the speed, but a negative frequency */
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = sine_block(0.01, 1.0, 1u, 1u);
    b.peak_velocity_m_s = 0.1; /* both frequency and speed */
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = sine_block(0.01, 0.0, 1u, 1u); /* neither */
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = sine_block(0.01, (double)INFINITY, 1u, 1u); /* period 0 */
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = sine_block(0.01, 1.0, 1u, 0u);
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = sine_block(0.01, 1.0, 0u, SDRE_PROTOCOL_MAX_CYCLES / 2u + 1u);
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = sine_block(0.01, 1.0, SDRE_PROTOCOL_MAX_CYCLES - 1u, 1u);
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = sine_block(0.01, 1.0, SDRE_PROTOCOL_MAX_CYCLES - 2u, 1u); /* the largest */
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_OK);
    b = triangle_block(0.01, 1.0, 0.0, 0.0, 1u);
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = triangle_block(0.01, 1.0, 0.0, 0.5000001, 1u); /* turns overlap */
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_INVALID_INPUT);
    b = triangle_block(0.01, 1.0, 0.0, 0.5, 1u); /* turns touch */
    assert_int_equal(sdre_protocol_block_check(&b), SDRE_OK);

    /* init */
    b = sine_block(0.01, 1.0, 1u, 1u);
    memset(&p, 0x5a, sizeof p);
    memcpy(&copy, &p, sizeof p);
    assert_int_equal(sdre_protocol_init(NULL, &b, 1u, 0.0, &bad), SDRE_INVALID_INPUT);
    assert_int_equal(bad, 1u);
    assert_int_equal(sdre_protocol_init(&p, NULL, 1u, 0.0, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_protocol_init(&p, &b, 0u, 0.0, &bad), SDRE_INVALID_INPUT);
    assert_int_equal(bad, 0u);
    for (i = 0; i <= SDRE_PROTOCOL_MAX_BLOCKS; ++i) {
        many[i] = hold_block(0.1);
    }
    assert_int_equal(sdre_protocol_init(&p, many, SDRE_PROTOCOL_MAX_BLOCKS + 1u, 0.0, &bad),
                     SDRE_INVALID_INPUT);
    assert_int_equal(bad, SDRE_PROTOCOL_MAX_BLOCKS + 1u);
    assert_int_equal(sdre_protocol_init(&p, many, SDRE_PROTOCOL_MAX_BLOCKS, (double)NAN, NULL),
                     SDRE_INVALID_INPUT);
    many[5] = move_block(0.1, -1.0, 0.1);
    assert_int_equal(sdre_protocol_init(&p, many, 10u, 0.0, &bad), SDRE_INVALID_INPUT);
    assert_int_equal(bad, 5u);
    many[5] = hold_block(1e308);
    many[6] = hold_block(1e308); /* the end time overflows */
    assert_int_equal(sdre_protocol_init(&p, many, 10u, 0.0, &bad), SDRE_INVALID_INPUT);
    assert_int_equal(bad, 10u);
    many[5] = sine_block(1e308, 1.0, 1u, 1u);
    many[6] = hold_block(0.0);
    assert_int_equal(sdre_protocol_init(&p, many, 10u, 1e308, &bad), SDRE_INVALID_INPUT);
    many[5] = sine_block(1e308, 1.0, 1u, 1u);
    assert_int_equal(sdre_protocol_init(&p, many, 10u, -1e308, &bad), SDRE_INVALID_INPUT);
    assert_memory_equal(&p, &copy, sizeof p);

    /* eval */
    memset(&r0, 0x33, sizeof r0);
    r = r0;
    w = w0;
    b = sine_block(0.01, 1.0, 1u, 1u);
    assert_int_equal(sdre_protocol_init(&p, &b, 1u, 0.0, NULL), SDRE_OK);
    assert_int_equal(sdre_protocol_eval(NULL, 0.5, &r, &w), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_protocol_eval(&p, 0.5, NULL, &w), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_protocol_eval(&p, 0.5, &r, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_protocol_eval(&p, (double)NAN, &r, &w), SDRE_INVALID_INPUT);
    p.ready = false;
    assert_int_equal(sdre_protocol_eval(&p, 0.5, &r, &w), SDRE_INVALID_INPUT);
    /* a result that overflows: 1e300 m at 1e10 Hz */
    b = sine_block(1e300, 1e10, 1u, 1u);
    assert_int_equal(sdre_protocol_init(&p, &b, 1u, 0.0, NULL), SDRE_OK);
    assert_int_equal(sdre_protocol_eval(&p, 1.5e-10, &r, &w), SDRE_INVALID_INPUT);
    assert_memory_equal(&r, &r0, sizeof r);
    assert_true(w.block == 7 && w.cycle == 7 && w.full_cycle);

    /* the qualification's parameters */
    assert_int_equal(sdre_protocol_qualification(0.1, 2.0, 10u, NULL), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_protocol_qualification(0.0, 2.0, 10u, q), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_protocol_qualification(0.1, (double)NAN, 10u, q), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_protocol_qualification(0.1, -2.0, 10u, q), SDRE_INVALID_INPUT);
    assert_int_equal(sdre_protocol_qualification(0.1, 2.0, 9u, q), SDRE_INVALID_INPUT);
    assert_int_equal(
        sdre_protocol_qualification(0.1, 2.0, SDRE_PROTOCOL_MAX_CYCLES - 1u, q),
        SDRE_INVALID_INPUT);
    assert_int_equal(sdre_protocol_qualification(0.1, 2.0, SDRE_PROTOCOL_MAX_CYCLES - 2u, q),
                     SDRE_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sine_closed_form),
        cmocka_unit_test(test_triangle_closed_form),
        cmocka_unit_test(test_move_and_hold),
        cmocka_unit_test(test_derivatives_differences),
        cmocka_unit_test(test_boundaries_continuous),
        cmocka_unit_test(test_where),
        cmocka_unit_test(test_qualification),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
