/* The results of an isolator test: loop figures per full cycle, summaries per block. */
#include "sdre_sim_cycles.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SDRE_SIM_CYCLES_PI 3.14159265358979323846

static void loop_nan(sdre_sim_loop *loop)
{
    loop->d_plus_m = (double)NAN;
    loop->d_minus_m = (double)NAN;
    loop->f_plus_N = (double)NAN;
    loop->f_minus_N = (double)NAN;
    loop->k_eff_N_m = (double)NAN;
    loop->energy_J = (double)NAN;
    loop->xi_eq = (double)NAN;
    loop->strength_N = (double)NAN;
}

/* Mean of (d, F) over the @p w samples ending at @p at, wrapping round the closed loop. */
static void extreme_point(const double *d_m, const double *force_N, size_t n, size_t at, size_t w,
                          double *d_out, double *f_out)
{
    double d_sum = 0.0, f_sum = 0.0;
    size_t k;
    for (k = 0; k < w; ++k) {
        const size_t i = (at + n - k) % n;
        d_sum += d_m[i];
        f_sum += force_N[i];
    }
    *d_out = d_sum / (double)w;
    *f_out = f_sum / (double)w;
}

/* The sample where the centred mean of @p d_m over 2 h + 1 samples (round the closed loop) is
 * largest (@p sign +1) or smallest (-1): noise of the displacement then moves the extreme's time
 * less than it would move the raw sample's. */
static size_t extreme_index(const double *d_m, size_t n, size_t h, double sign)
{
    size_t i, k, best = 0;
    double best_value = 0.0;
    for (i = 0; i < n; ++i) {
        double sum = d_m[i];
        for (k = 1; k <= h; ++k) {
            sum += d_m[(i + k) % n] + d_m[(i + n - k) % n];
        }
        if (i == 0u || sign * sum > best_value) {
            best_value = sign * sum;
            best = i;
        }
    }
    return best;
}

sdre_status sdre_sim_loop_analyze(const double *d_m, const double *force_N, size_t n,
                                  size_t extreme_samples, sdre_sim_loop *loop)
{
    size_t i, i_max = 0, i_min = 0, ups = 0, downs = 0;
    double energy = 0.0, up_sum = 0.0, down_sum = 0.0, half_range;
    if (loop == NULL) {
        return SDRE_INVALID_INPUT;
    }
    loop_nan(loop);
    if (d_m == NULL || force_N == NULL || n < 4u || extreme_samples == 0u ||
        extreme_samples > n / 4u) {
        return SDRE_INVALID_INPUT;
    }
    for (i = 0; i < n; ++i) {
        if (!isfinite(d_m[i]) || !isfinite(force_N[i])) {
            return SDRE_INVALID_INPUT;
        }
        if (d_m[i] > d_m[i_max]) {
            i_max = i;
        }
        if (d_m[i] < d_m[i_min]) {
            i_min = i;
        }
    }
    if (!(d_m[i_max] > d_m[i_min])) {
        return SDRE_INVALID_INPUT;
    }
    for (i = 0; i < n; ++i) {
        const size_t j = (i + 1u) % n; /* the last sample joins the first: a closed contour */
        const double dd = d_m[j] - d_m[i];
        energy += 0.5 * (force_N[i] + force_N[j]) * dd;
        /* zero counts as positive, so that crossings of the two directions alternate */
        if ((d_m[i] < 0.0) != (d_m[j] < 0.0)) {
            const double s = -d_m[i] / dd;
            const double f0 = force_N[i] + s * (force_N[j] - force_N[i]);
            if (dd > 0.0) {
                up_sum += f0;
                ++ups;
            } else {
                down_sum += f0;
                ++downs;
            }
        }
    }
    /* the smoothing's half-width is twice the averaged samples less one: none for 1 */
    i_max = extreme_index(d_m, n, 2u * (extreme_samples - 1u), 1.0);
    i_min = extreme_index(d_m, n, 2u * (extreme_samples - 1u), -1.0);
    extreme_point(d_m, force_N, n, i_max, extreme_samples, &loop->d_plus_m, &loop->f_plus_N);
    extreme_point(d_m, force_N, n, i_min, extreme_samples, &loop->d_minus_m, &loop->f_minus_N);
    half_range = 0.5 * (loop->d_plus_m - loop->d_minus_m);
    loop->k_eff_N_m = (loop->f_plus_N - loop->f_minus_N) / (2.0 * half_range);
    loop->energy_J = energy;
    loop->xi_eq = energy / (2.0 * SDRE_SIM_CYCLES_PI * loop->k_eff_N_m * half_range * half_range);
    if (!isfinite(loop->xi_eq)) {
        loop->xi_eq = (double)NAN; /* k_eff = 0: no equivalent damping */
    }
    if (ups > 0u && downs > 0u) {
        loop->strength_N = 0.5 * (up_sum / (double)ups - down_sum / (double)downs);
    }
    return SDRE_OK;
}

/* The centred quadratic least-squares fit of @p x over ticks i - h .. i + h: its value, slope
 * and half its curvature at i (per tick, per tick squared). */
static void quadratic_fit(const double *x, size_t i, size_t h, double *value, double *slope,
                          double *half_curvature)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, m2 = 0.0, m4 = 0.0, count, det;
    size_t k;
    for (k = 0; k <= 2u * h; ++k) {
        const double u = (double)k - (double)h;
        const double xj = x[i + k - h];
        s0 += xj;
        s1 += u * xj;
        s2 += u * u * xj;
        m2 += u * u;
        m4 += u * u * u * u;
    }
    count = (double)(2u * h + 1u);
    det = count * m4 - m2 * m2;
    *value = (m4 * s0 - m2 * s2) / det;
    *slope = s1 / m2;
    *half_curvature = (count * s2 - m2 * s0) / det;
}

/* The window's half-width at tick i of n: shortened symmetrically near the ends. */
static size_t half_width_at(size_t i, size_t n, size_t half_width)
{
    size_t h = half_width;
    if (h > i) {
        h = i;
    }
    if (h > n - 1u - i) {
        h = n - 1u - i;
    }
    return h;
}

static bool model_valid(const sdre_sim_offline_model *m)
{
    return m->piston_area_m2 >= 0.0 && m->mass_kg >= 0.0 && m->viscous_Ns_m >= 0.0 &&
           m->friction_N >= 0.0 && m->stick_speed_m_s > 0.0 &&
           isfinite(m->piston_area_m2 + m->mass_kg + m->viscous_Ns_m + m->friction_N +
                    m->stick_speed_m_s);
}

/* Mean of @p x over ticks [from, to) (to > from). */
static double mean_of(const double *x, size_t from, size_t to)
{
    double sum = 0.0;
    size_t k;
    for (k = from; k < to; ++k) {
        sum += x[k];
    }
    return sum / (double)(to - from);
}

/* In each interval where |speed| < stick the drive force becomes the straight line between its
 * means over the @p side ticks before and after (the one side there is, else left alone). */
static void bridge_sticks(double *drive, const double *speed, size_t n, double stick,
                          size_t side)
{
    size_t i = 0;
    while (i < n) {
        size_t end = i, k, before, after;
        double f0, f1;
        if (fabs(speed[i]) >= stick) {
            ++i;
            continue;
        }
        while (end < n && fabs(speed[end]) < stick) {
            ++end;
        }
        before = i < side ? i : side;
        after = n - end < side ? n - end : side;
        if (before > 0u || after > 0u) {
            f0 = before > 0u ? mean_of(drive, i - before, i) : mean_of(drive, end, end + after);
            f1 = after > 0u ? mean_of(drive, end, end + after) : f0;
            for (k = i; k < end; ++k) {
                const double s = ((double)(k - i) + 1.0) / ((double)(end - i) + 1.0);
                drive[k] = f0 + s * (f1 - f0);
            }
        }
        i = end;
    }
}

sdre_status sdre_sim_offline_force(const double *position_m, const double *load_pressure_Pa,
                                   size_t n, double tick_s, size_t half_width,
                                   size_t stick_side, const sdre_sim_offline_model *m,
                                   double *work, double *force_N)
{
    double *drive, *speed;
    size_t i;
    if (position_m == NULL || load_pressure_Pa == NULL || m == NULL || work == NULL ||
        force_N == NULL || n < 3u || !(tick_s > 0.0) || !isfinite(tick_s) ||
        stick_side == 0u || !model_valid(m)) {
        return SDRE_INVALID_INPUT;
    }
    drive = work;
    speed = work + n;
    /* A_p p - F_f sgn(v) per tick, v from the fit: the friction's jump at a reversal is in the
     * pressure too, so both are smoothed by the same fit below and the jumps cancel */
    for (i = 0; i < n; ++i) {
        const size_t h = half_width_at(i, n, half_width);
        double value, slope = 0.0, half_curvature;
        if (h > 0u) {
            quadratic_fit(position_m, i, h, &value, &slope, &half_curvature);
        }
        speed[i] = slope / tick_s;
        drive[i] = m->piston_area_m2 * load_pressure_Pa[i] -
                   (speed[i] >= 0.0 ? m->friction_N : -m->friction_N);
    }
    bridge_sticks(drive, speed, n, m->stick_speed_m_s, stick_side);
    for (i = 0; i < n; ++i) {
        const size_t h = half_width_at(i, n, half_width);
        double y_fit, slope, half_curvature, g_fit, g_slope, g_curvature;
        if (h == 0u) {
            force_N[i] = drive[i]; /* an end tick, or no smoothing: no centred window */
            continue;
        }
        quadratic_fit(position_m, i, h, &y_fit, &slope, &half_curvature);
        quadratic_fit(drive, i, h, &g_fit, &g_slope, &g_curvature);
        force_N[i] = g_fit - m->mass_kg * 2.0 * half_curvature / (tick_s * tick_s) -
                     m->viscous_Ns_m * slope / tick_s;
    }
    return SDRE_OK;
}

void sdre_sim_cycles_init(sdre_sim_cycles *c, double extreme_fraction)
{
    memset(c, 0, sizeof(*c));
    c->extreme_fraction = extreme_fraction;
}

static bool grow(double **p, size_t capacity)
{
    double *q = (double *)realloc(*p, capacity * sizeof(double));
    if (q == NULL) {
        return false;
    }
    *p = q;
    return true;
}

/* Analyse the cycle in progress and append its result. */
static bool close_cycle(sdre_sim_cycles *c)
{
    sdre_sim_cycle_result r;
    const size_t n = c->count;
    size_t w = (size_t)(c->extreme_fraction * (double)n + 0.5);
    if (n == 0u) {
        return true;
    }
    if (w > n / 4u) {
        w = n / 4u; /* sdre_sim_loop_analyze()'s limit */
    }
    if (w < 1u) {
        w = 1u; /* a cycle under 4 samples is then refused there */
    }
    c->count = 0u;
    if (c->result_count == c->result_capacity) {
        const size_t cap = c->result_capacity == 0u ? 64u : 2u * c->result_capacity;
        sdre_sim_cycle_result *q =
            (sdre_sim_cycle_result *)realloc(c->results, cap * sizeof(*q));
        if (q == NULL) {
            c->out_of_memory = true;
            return false;
        }
        c->results = q;
        c->result_capacity = cap;
    }
    r.block = c->first.block;
    r.cycle = c->first.cycle;
    r.samples = n;
    r.start_s = c->first.time_s;
    r.end_s = c->last_time_s;
    r.status = sdre_sim_loop_analyze(c->position_m, c->force_N, n, w, &r.measured);
    (void)sdre_sim_loop_analyze(c->position_m, c->offline_force_N, n, w, &r.offline);
    {
        const sdre_status truth =
            sdre_sim_loop_analyze(c->true_position_m, c->true_force_N, n, w, &r.truth);
        if (r.status == SDRE_OK) {
            r.status = truth;
        }
    }
    c->results[c->result_count++] = r;
    return true;
}

bool sdre_sim_cycles_add(sdre_sim_cycles *c, const sdre_sim_cycle_sample *s)
{
    const bool full = s->block >= 0 && s->cycle >= 0 && s->full_cycle;
    bool ok = true;
    if (c->count > 0u && (!full || s->block != c->first.block || s->cycle != c->first.cycle)) {
        ok = close_cycle(c);
    }
    if (!full) {
        return ok;
    }
    if (c->count == c->capacity) {
        const size_t cap = c->capacity == 0u ? 4096u : 2u * c->capacity;
        if (!grow(&c->position_m, cap) || !grow(&c->force_N, cap) ||
            !grow(&c->true_position_m, cap) || !grow(&c->true_force_N, cap) ||
            !grow(&c->offline_force_N, cap)) {
            c->out_of_memory = true;
            return false;
        }
        c->capacity = cap;
    }
    if (c->count == 0u) {
        c->first = *s;
    }
    c->position_m[c->count] = s->position_m;
    c->force_N[c->count] = s->force_N;
    c->true_position_m[c->count] = s->true_position_m;
    c->true_force_N[c->count] = s->true_force_N;
    c->offline_force_N[c->count] = s->offline_force_N;
    c->last_time_s = s->time_s;
    ++c->count;
    return ok;
}

/* Running mean, min and max of one figure. */
typedef struct accumulator {
    double sum, min, max;
    size_t n;
} accumulator;

static void accumulate(accumulator *a, double v)
{
    if (a->n == 0u || v < a->min) {
        a->min = v;
    }
    if (a->n == 0u || v > a->max) {
        a->max = v;
    }
    a->sum += v;
    ++a->n;
}

static sdre_sim_cycle_stat stat_of(const accumulator *a)
{
    sdre_sim_cycle_stat s;
    s.mean = a->n > 0u ? a->sum / (double)a->n : (double)NAN;
    s.variation = (a->max - a->min) / fabs(s.mean);
    if (!isfinite(s.variation)) {
        s.variation = (double)NAN;
    }
    return s;
}

static double relative_difference(double measured, double truth)
{
    return fabs(measured - truth) / fabs(truth);
}

static void summarise_block(const sdre_sim_cycles *c, int32_t block, sdre_sim_block_summary *b)
{
    accumulator acc[9];
    size_t i;
    memset(acc, 0, sizeof(acc));
    memset(b, 0, sizeof(*b));
    b->block = block;
    b->max_k_eff_difference = (double)NAN;
    b->max_xi_eq_difference = (double)NAN;
    for (i = 0; i < c->result_count; ++i) {
        const sdre_sim_cycle_result *r = &c->results[i];
        double dk, dx;
        if (r->block != block || r->status != SDRE_OK) {
            continue;
        }
        accumulate(&acc[0], 0.5 * (r->measured.d_plus_m - r->measured.d_minus_m));
        accumulate(&acc[1], r->measured.k_eff_N_m);
        accumulate(&acc[2], r->measured.xi_eq);
        accumulate(&acc[3], r->measured.energy_J);
        accumulate(&acc[4], r->measured.strength_N);
        accumulate(&acc[5], r->truth.k_eff_N_m);
        accumulate(&acc[6], r->truth.xi_eq);
        accumulate(&acc[7], r->truth.energy_J);
        accumulate(&acc[8], r->truth.strength_N);
        dk = relative_difference(r->measured.k_eff_N_m, r->truth.k_eff_N_m);
        dx = relative_difference(r->measured.xi_eq, r->truth.xi_eq);
        /* fmax keeps the number when the other is NaN */
        b->max_k_eff_difference = fmax(b->max_k_eff_difference, dk);
        b->max_xi_eq_difference = fmax(b->max_xi_eq_difference, dx);
        ++b->cycles;
    }
    b->amplitude_m = stat_of(&acc[0]).mean;
    b->k_eff_N_m = stat_of(&acc[1]);
    b->xi_eq = stat_of(&acc[2]);
    b->energy_J = stat_of(&acc[3]);
    b->strength_N = stat_of(&acc[4]);
    b->k_eff_true_N_m = stat_of(&acc[5]);
    b->xi_eq_true = stat_of(&acc[6]);
    b->energy_true_J = stat_of(&acc[7]);
    b->strength_true_N = stat_of(&acc[8]);
}

void sdre_sim_cycles_finish(sdre_sim_cycles *c)
{
    size_t i, k;
    (void)close_cycle(c);
    free(c->blocks);
    c->blocks = NULL;
    c->block_count = 0u;
    if (c->result_count == 0u) {
        return;
    }
    c->blocks = (sdre_sim_block_summary *)malloc(c->result_count * sizeof(*c->blocks));
    if (c->blocks == NULL) {
        c->out_of_memory = true;
        return;
    }
    for (i = 0; i < c->result_count; ++i) {
        const int32_t block = c->results[i].block;
        bool seen = false;
        for (k = 0; k < c->block_count && !seen; ++k) {
            seen = c->blocks[k].block == block;
        }
        if (!seen) {
            summarise_block(c, block, &c->blocks[c->block_count++]);
        }
    }
}

bool sdre_sim_cycles_record(sdre_sim_cycles *c, const sdre_sim_cycle_sample *s,
                            double load_pressure_Pa)
{
    if (s->block < 0) {
        return true; /* outside a protocol: no cycle, and a long run without one holds nothing */
    }
    if (c->run_count == c->run_capacity) {
        const size_t cap = c->run_capacity == 0u ? 65536u : 2u * c->run_capacity;
        sdre_sim_cycle_sample *q = (sdre_sim_cycle_sample *)realloc(c->run, cap * sizeof(*q));
        if (q == NULL) {
            c->out_of_memory = true;
            return false;
        }
        c->run = q;
        if (!grow(&c->run_pressure_Pa, cap)) {
            c->out_of_memory = true;
            return false;
        }
        c->run_capacity = cap;
    }
    c->run[c->run_count] = *s;
    c->run_pressure_Pa[c->run_count] = load_pressure_Pa;
    ++c->run_count;
    return true;
}

bool sdre_sim_cycles_finish_offline(sdre_sim_cycles *c, const sdre_sim_offline_model *m,
                                    double tick_s)
{
    const size_t n = c->run_count;
    double *buffer = NULL;
    bool estimated = false;
    bool ok = true;
    size_t i;
    if (n >= 3u) {
        /* positions, forces and the estimator's scratch space */
        buffer = (double *)malloc(4u * n * sizeof(double));
        if (buffer == NULL) {
            c->out_of_memory = true;
        } else {
            for (i = 0; i < n; ++i) {
                buffer[i] = c->run[i].position_m;
            }
            estimated = sdre_sim_offline_force(buffer, c->run_pressure_Pa, n, tick_s,
                                               SDRE_SIM_OFFLINE_HALF_WIDTH,
                                               SDRE_SIM_OFFLINE_STICK_SIDE, m, buffer + 2u * n,
                                               buffer + n) == SDRE_OK;
        }
    }
    /* Without the offline estimate (a refused model, no memory) the cycles are still those of
     * the controller's force, the offline figures NaN (null in the JSON). */
    for (i = 0; i < n && ok; ++i) {
        sdre_sim_cycle_sample s = c->run[i];
        s.offline_force_N = estimated ? buffer[n + i] : (double)NAN;
        ok = sdre_sim_cycles_add(c, &s);
    }
    free(buffer);
    sdre_sim_cycles_finish(c);
    return ok && (estimated || n < 3u) && !c->out_of_memory;
}

void sdre_sim_cycles_free(sdre_sim_cycles *c)
{
    free(c->position_m);
    free(c->force_N);
    free(c->true_position_m);
    free(c->true_force_N);
    free(c->offline_force_N);
    free(c->run);
    free(c->run_pressure_Pa);
    free(c->results);
    free(c->blocks);
    sdre_sim_cycles_init(c, c->extreme_fraction);
}

/* The figures of a cycle, in the order of the JSON object and the CSV columns. */
#define CYCLE_FIGURES 27u
static const char *const cycle_keys[CYCLE_FIGURES] = {
    "block",           "cycle",          "samples",        "start_s",
    "end_s",           "k_eff_N_m",      "k_eff_true_N_m", "xi_eq",
    "xi_eq_true",      "energy_J",       "energy_true_J",  "d_plus_m",
    "d_minus_m",       "f_plus_N",       "f_minus_N",      "strength_N",
    "d_plus_true_m",   "d_minus_true_m", "f_plus_true_N",  "f_minus_true_N",
    "strength_true_N", "k_eff_difference", "xi_eq_difference",
    "k_eff_offline_N_m", "xi_eq_offline", "k_eff_offline_difference",
    "xi_eq_offline_difference"};

static void cycle_figures(const sdre_sim_cycle_result *r, double v[CYCLE_FIGURES])
{
    v[0] = (double)r->block;
    v[1] = (double)r->cycle;
    v[2] = (double)r->samples;
    v[3] = r->start_s;
    v[4] = r->end_s;
    v[5] = r->measured.k_eff_N_m;
    v[6] = r->truth.k_eff_N_m;
    v[7] = r->measured.xi_eq;
    v[8] = r->truth.xi_eq;
    v[9] = r->measured.energy_J;
    v[10] = r->truth.energy_J;
    v[11] = r->measured.d_plus_m;
    v[12] = r->measured.d_minus_m;
    v[13] = r->measured.f_plus_N;
    v[14] = r->measured.f_minus_N;
    v[15] = r->measured.strength_N;
    v[16] = r->truth.d_plus_m;
    v[17] = r->truth.d_minus_m;
    v[18] = r->truth.f_plus_N;
    v[19] = r->truth.f_minus_N;
    v[20] = r->truth.strength_N;
    v[21] = relative_difference(r->measured.k_eff_N_m, r->truth.k_eff_N_m);
    v[22] = relative_difference(r->measured.xi_eq, r->truth.xi_eq);
    v[23] = r->offline.k_eff_N_m;
    v[24] = r->offline.xi_eq;
    v[25] = relative_difference(r->offline.k_eff_N_m, r->truth.k_eff_N_m);
    v[26] = relative_difference(r->offline.xi_eq, r->truth.xi_eq);
}

static void put_number(FILE *f, double v, const char *null_text)
{
    if (isfinite(v)) {
        fprintf(f, "%.9g", v);
    } else {
        fputs(null_text, f);
    }
}

static void put_stat(FILE *f, const char *name, const char *unit, sdre_sim_cycle_stat s)
{
    fprintf(f, ", \"%s_mean%s\": ", name, unit);
    put_number(f, s.mean, "null");
    fprintf(f, ", \"%s_variation\": ", name);
    put_number(f, s.variation, "null");
}

void sdre_sim_cycles_write_json(FILE *f, const sdre_sim_cycles *c)
{
    size_t i, k;
    fputs("  \"cycles\": [", f);
    for (i = 0; i < c->result_count; ++i) {
        double v[CYCLE_FIGURES];
        cycle_figures(&c->results[i], v);
        fputs(i > 0u ? ",\n    {" : "\n    {", f);
        for (k = 0; k < CYCLE_FIGURES; ++k) {
            fprintf(f, "%s\"%s\": ", k > 0u ? ", " : "", cycle_keys[k]);
            put_number(f, v[k], "null");
        }
        fprintf(f, ", \"status\": \"%s\"}", sdre_status_name(c->results[i].status));
    }
    fputs(c->result_count > 0u ? "\n  ],\n" : "],\n", f);
    fputs("  \"blocks\": [", f);
    for (i = 0; i < c->block_count; ++i) {
        const sdre_sim_block_summary *b = &c->blocks[i];
        fprintf(f, "%s{\"block\": %ld, \"cycles\": %lu, \"amplitude_m\": ",
                i > 0u ? ",\n    " : "\n    ", (long)b->block, (unsigned long)b->cycles);
        put_number(f, b->amplitude_m, "null");
        put_stat(f, "k_eff", "_N_m", b->k_eff_N_m);
        put_stat(f, "xi_eq", "", b->xi_eq);
        put_stat(f, "energy", "_J", b->energy_J);
        put_stat(f, "strength", "_N", b->strength_N);
        put_stat(f, "k_eff_true", "_N_m", b->k_eff_true_N_m);
        put_stat(f, "xi_eq_true", "", b->xi_eq_true);
        put_stat(f, "energy_true", "_J", b->energy_true_J);
        put_stat(f, "strength_true", "_N", b->strength_true_N);
        fputs(", \"max_k_eff_difference\": ", f);
        put_number(f, b->max_k_eff_difference, "null");
        fputs(", \"max_xi_eq_difference\": ", f);
        put_number(f, b->max_xi_eq_difference, "null");
        fputs("}", f);
    }
    fputs(c->block_count > 0u ? "\n  ]" : "]", f);
}

void sdre_sim_cycles_write_csv(FILE *f, const sdre_sim_cycles *c)
{
    size_t i, k;
    for (k = 0; k < CYCLE_FIGURES; ++k) {
        fprintf(f, "%s,", cycle_keys[k]);
    }
    fputs("status\n", f);
    for (i = 0; i < c->result_count; ++i) {
        double v[CYCLE_FIGURES];
        cycle_figures(&c->results[i], v);
        for (k = 0; k < CYCLE_FIGURES; ++k) {
            put_number(f, v[k], "nan");
            fputc(',', f);
        }
        fprintf(f, "%s\n", sdre_status_name(c->results[i].status));
    }
}
