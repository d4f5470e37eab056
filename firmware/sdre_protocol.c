/* Test protocols: blocks laid out in time and evaluated with five derivatives
 * (sdre_protocol.h for the shapes). */
#include "sdre_protocol.h"

#include <math.h>
#include <string.h>

#define PROTOCOL_TWO_PI 6.28318530717958647692

/* S_int(1/2): the distance a turn loses against a sharp one, per unit speed and turn time. */
#define STEP_INT_HALF 0.0563964843750

/* out[k] = S_int^(k)(x) for k = 0..6 (so out[k + 1] = S^(k)). */
static void step_jet(double x, double out[7])
{
    /* S_int(x) = 66 x^7 - 247.5 x^8 + 385 x^9 - 308 x^10 + 126 x^11 - 21 x^12, the smooth step
     * S (x^5 (1 - x)^5 / B(6, 6) integrated from 0) integrated once more */
    static const double k_step_int[13] = {0.0,  0.0,    0.0,   0.0,    0.0,   0.0,  0.0,
                                          66.0, -247.5, 385.0, -308.0, 126.0, -21.0};
    double c[13];
    int k, i;
    (void)memcpy(c, k_step_int, sizeof(c));
    for (k = 0; k <= 6; ++k) {
        double r = 0.0;
        for (i = 12 - k; i >= 0; --i) {
            r = r * x + c[i];
        }
        out[k] = r;
        for (i = 0; i < 12 - k; ++i) {
            c[i] = ((double)i + 1.0) * c[i + 1];
        }
    }
}

static bool positive(double v)
{
    return isfinite(v) && v > 0.0;
}

/* The cycle period of a cycle block (NaN when the fields give none). */
static double cycle_period(const sdre_protocol_block *b)
{
    const double a = b->amplitude_m, v = b->peak_velocity_m_s;
    if (b->frequency_hz > 0.0) {
        return v == 0.0 ? 1.0 / b->frequency_hz : (double)NAN;
    }
    if (!(v > 0.0)) {
        return (double)NAN;
    }
    return b->kind == SDRE_PROTOCOL_SINE ? PROTOCOL_TWO_PI * a / v
                                         : 4.0 * (a / v + 2.0 * STEP_INT_HALF * b->transition_s);
}

sdre_status sdre_protocol_block_check(const sdre_protocol_block *block)
{
    bool ok = false;
    if (block == NULL) {
        return SDRE_INVALID_INPUT;
    }
    switch (block->kind) {
    case SDRE_PROTOCOL_HOLD:
        ok = isfinite(block->duration_s) && block->duration_s >= 0.0;
        break;
    case SDRE_PROTOCOL_MOVE:
        ok = isfinite(block->target_m) && positive(block->peak_velocity_m_s) &&
             positive(block->transition_s);
        break;
    case SDRE_PROTOCOL_SINE:
    case SDRE_PROTOCOL_TRIANGLE: {
        const double period = cycle_period(block);
        ok = positive(block->amplitude_m) && block->frequency_hz >= 0.0 && positive(period) &&
             block->ramp_cycles >= 1u &&
             block->ramp_cycles <= SDRE_PROTOCOL_MAX_CYCLES / 2u &&
             block->cycles <= SDRE_PROTOCOL_MAX_CYCLES - 2u * block->ramp_cycles &&
             (block->kind == SDRE_PROTOCOL_SINE ||
              (positive(block->transition_s) && block->transition_s <= 0.5 * period));
        break;
    }
    default:
        break;
    }
    return ok ? SDRE_OK : SDRE_INVALID_INPUT;
}

/* Where a checked block starting at c ends, what it reaches, and its derived constants. */
typedef struct block_layout {
    double duration_s, end_m, lo_m, hi_m, period_s, speed;
} block_layout;

static void lay_out(const sdre_protocol_block *b, double c, block_layout *out)
{
    out->duration_s = 0.0;
    out->end_m = c;
    out->lo_m = c;
    out->hi_m = c;
    out->period_s = 0.0;
    out->speed = 0.0;
    if (b->kind == SDRE_PROTOCOL_HOLD) {
        out->duration_s = b->duration_s;
    } else if (b->kind == SDRE_PROTOCOL_MOVE) {
        const double distance = fabs(b->target_m - c);
        /* a move too short to reach the speed gets the speed it can reach */
        const double v = fmin(b->peak_velocity_m_s, distance / b->transition_s);
        if (v > 0.0) {
            out->duration_s = distance / v + b->transition_s;
        }
        out->speed = b->target_m >= c ? v : -v;
        out->end_m = b->target_m;
        out->lo_m = fmin(c, b->target_m);
        out->hi_m = fmax(c, b->target_m);
    } else {
        const double total = (double)b->cycles + 2.0 * (double)b->ramp_cycles;
        out->period_s = cycle_period(b);
        /* unit amplitude: the speed that reaches 1 at the turn's midpoint */
        out->speed = 1.0 / (0.25 * out->period_s - 2.0 * STEP_INT_HALF * b->transition_s);
        out->duration_s = out->period_s * total;
        out->lo_m = c - b->amplitude_m;
        out->hi_m = c + b->amplitude_m;
    }
}

sdre_status sdre_protocol_init(sdre_protocol *protocol, const sdre_protocol_block *blocks,
                               size_t count, double start_position_m, size_t *bad_block)
{
    block_layout lay;
    size_t i, bad = count;
    double t = 0.0, c = start_position_m;
    bool ok = protocol != NULL && blocks != NULL && count > 0u &&
              count <= SDRE_PROTOCOL_MAX_BLOCKS && isfinite(start_position_m);
    /* first pass: check everything, so that a refused protocol leaves *protocol untouched */
    for (i = 0; ok && i < count; ++i) {
        if (sdre_protocol_block_check(&blocks[i]) != SDRE_OK) {
            bad = i;
            ok = false;
        } else {
            lay_out(&blocks[i], c, &lay);
            t += lay.duration_s;
            c = lay.end_m;
            ok = isfinite(t) && isfinite(lay.lo_m) && isfinite(lay.hi_m);
        }
    }
    if (!ok) {
        if (bad_block != NULL) {
            *bad_block = bad;
        }
        return SDRE_INVALID_INPUT;
    }
    (void)memset(protocol, 0, sizeof(*protocol));
    protocol->count = count;
    protocol->start_m[0] = start_position_m;
    protocol->min_position_m = start_position_m;
    protocol->max_position_m = start_position_m;
    for (i = 0; i < count; ++i) {
        lay_out(&blocks[i], protocol->start_m[i], &lay);
        protocol->block[i] = blocks[i];
        protocol->period_s[i] = lay.period_s;
        protocol->speed_m_s[i] = lay.speed;
        protocol->start_s[i + 1u] = protocol->start_s[i] + lay.duration_s;
        protocol->start_m[i + 1u] = lay.end_m;
        protocol->min_position_m = fmin(protocol->min_position_m, lay.lo_m);
        protocol->max_position_m = fmax(protocol->max_position_m, lay.hi_m);
    }
    protocol->ready = true;
    return SDRE_OK;
}

/* The rounded triangle of unit amplitude and its derivatives at tau: odd about 0, even about
 * T/4, a straight line of slope speed up to the turn, the turn's velocity speed (1 - 2 S). */
static void triangle_unit(double tau, double period, double speed, double turn_s, double w[6])
{
    double q = fmod(tau, period), jet[7], sign = 1.0, odd = 1.0, scale = 1.0;
    const double turn_start = 0.25 * period - 0.5 * turn_s;
    int k;
    if (q >= 0.5 * period) {
        q -= 0.5 * period; /* second half: the first one negated */
        sign = -1.0;
    }
    if (q > 0.25 * period) {
        q = 0.5 * period - q; /* mirror about the peak: odd derivatives change sign */
        odd = -1.0;
    }
    (void)memset(w, 0, 6u * sizeof(double));
    if (q <= turn_start) {
        w[0] = speed * q;
        w[1] = speed;
    } else {
        step_jet((q - turn_start) / turn_s, jet);
        /* x - 2 S_int(x) integrated at speed over turn_s */
        w[0] = speed * (turn_start + turn_s * ((q - turn_start) / turn_s - 2.0 * jet[0]));
        w[1] = speed * (1.0 - 2.0 * jet[1]);
        for (k = 2; k <= 5; ++k) {
            scale /= turn_s;
            w[k] = -2.0 * speed * jet[k] * scale;
        }
    }
    for (k = 0; k <= 5; ++k) {
        w[k] *= sign;
        if ((k % 2) == 1) {
            w[k] *= odd;
        }
    }
}

/* y of a cycle block: c + A e w (Leibniz for the derivatives of the product). */
static void cycle_block(const sdre_protocol *p, size_t i, double tau, double y[6],
                        sdre_protocol_where *where)
{
    const sdre_protocol_block *b = &p->block[i];
    const double period = p->period_s[i];
    const double ramps = (double)b->ramp_cycles;
    const double fulls = (double)b->cycles;
    const double ramp_s = period * ramps;
    const double block_s = period * (fulls + 2.0 * ramps);
    double e[6] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0}, w[6];
    double cycle = floor(tau / period);
    int j, k;

    cycle = fmin(fmax(cycle, 0.0), fulls + 2.0 * ramps - 1.0);
    where->cycle = (int32_t)cycle;
    where->full_cycle = cycle >= ramps && cycle < ramps + fulls;
    if (tau < ramp_s || tau > block_s - ramp_s) {
        const bool rising = tau < ramp_s;
        double scale = 1.0, jet[7];
        step_jet((rising ? tau : block_s - tau) / ramp_s, jet);
        for (k = 0; k <= 5; ++k) {
            /* the falling envelope is the rising one in reversed time */
            e[k] = ((rising || (k % 2) == 0) ? jet[k + 1] : -jet[k + 1]) * scale;
            scale /= ramp_s;
        }
    }
    if (b->kind == SDRE_PROTOCOL_SINE) {
        const double omega = PROTOCOL_TWO_PI / period;
        const double sn = sin(omega * tau), cs = cos(omega * tau);
        w[0] = sn;
        w[1] = omega * cs;
        for (k = 2; k <= 5; ++k) {
            w[k] = -omega * omega * w[k - 2];
        }
    } else {
        triangle_unit(tau, period, p->speed_m_s[i], b->transition_s, w);
    }
    for (k = 0; k <= 5; ++k) {
        double sum = 0.0, binom = 1.0;
        for (j = 0; j <= k; ++j) {
            sum += binom * e[j] * w[k - j];
            binom = binom * ((double)k - (double)j) / ((double)j + 1.0); /* C(k, j + 1) */
        }
        y[k] = b->amplitude_m * sum;
    }
    y[0] += p->start_m[i];
}

/* y of a move: speed up, cruise, slow down (the last the first in reversed time from the
 * target). */
static void move_block(const sdre_protocol *p, size_t i, double tau, double y[6])
{
    const sdre_protocol_block *b = &p->block[i];
    const double v = p->speed_m_s[i], ts = b->transition_s;
    const double duration = p->start_s[i + 1u] - p->start_s[i];
    if (tau < ts || tau > duration - ts) {
        const bool rising = tau < ts;
        double jet[7], scale = v * ts;
        int k;
        step_jet((rising ? tau : duration - tau) / ts, jet);
        for (k = 0; k <= 5; ++k) {
            y[k] = ((rising || (k % 2) == 1) ? jet[k] : -jet[k]) * scale;
            scale /= ts;
        }
        y[0] += rising ? p->start_m[i] : b->target_m;
    } else {
        y[0] = p->start_m[i] + v * (tau - 0.5 * ts);
        y[1] = v;
    }
}

sdre_status sdre_protocol_eval(const sdre_protocol *protocol, double time_s,
                               sdre_flat_reference *ref, sdre_protocol_where *where)
{
    double y[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    sdre_protocol_where at = {-1, -1, false};
    size_t i;
    int k;
    if (protocol == NULL || ref == NULL || where == NULL || !protocol->ready ||
        !isfinite(time_s)) {
        return SDRE_INVALID_INPUT;
    }
    y[0] = time_s < 0.0 ? protocol->start_m[0] : protocol->start_m[protocol->count];
    for (i = 0; time_s >= 0.0 && i < protocol->count; ++i) {
        if (time_s < protocol->start_s[i + 1u]) {
            const double tau = time_s - protocol->start_s[i];
            const sdre_protocol_kind kind = protocol->block[i].kind;
            at.block = (int32_t)i;
            y[0] = protocol->start_m[i];
            if (kind == SDRE_PROTOCOL_MOVE) {
                move_block(protocol, i, tau, y);
            } else if (kind != SDRE_PROTOCOL_HOLD) {
                cycle_block(protocol, i, tau, y, &at);
            } else {
                /* a hold: the position, at rest */
            }
            break;
        }
    }
    for (k = 0; k <= 5; ++k) {
        if (!isfinite(y[k])) {
            return SDRE_INVALID_INPUT;
        }
    }
    (void)memcpy(ref->y, y, sizeof(y));
    *where = at;
    return SDRE_OK;
}

sdre_status sdre_protocol_qualification(double displacement_m, double period_s,
                                        uint32_t final_cycles, sdre_protocol_block *blocks)
{
    static const double fraction[5] = {0.25, 0.5, 0.67, 1.0, 0.75};
    size_t i;
    if (blocks == NULL || !positive(displacement_m) || !positive(period_s) ||
        final_cycles < SDRE_PROTOCOL_QUALIFICATION_MIN_FINAL_CYCLES ||
        final_cycles > SDRE_PROTOCOL_MAX_CYCLES - 2u) {
        return SDRE_INVALID_INPUT;
    }
    (void)memset(blocks, 0, SDRE_PROTOCOL_QUALIFICATION_BLOCKS * sizeof(*blocks));
    for (i = 0; i < SDRE_PROTOCOL_QUALIFICATION_BLOCKS; ++i) {
        sdre_protocol_block *b = &blocks[i];
        if ((i % 2u) == 1u) {
            b->kind = SDRE_PROTOCOL_HOLD;
            b->duration_s = SDRE_PROTOCOL_QUALIFICATION_PAUSE_PERIODS * period_s;
        } else {
            b->kind = SDRE_PROTOCOL_SINE;
            b->amplitude_m = fraction[i / 2u] * displacement_m;
            b->frequency_hz = 1.0 / period_s;
            b->cycles = i + 1u < SDRE_PROTOCOL_QUALIFICATION_BLOCKS ? 3u : final_cycles;
            b->ramp_cycles = 1u;
        }
    }
    return SDRE_OK;
}
