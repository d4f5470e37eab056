/* Commissioning profile: chirps, dead-band ramps and command chirps with per-segment limits
 * (see sdre_excitation.h). */
#include "sdre_excitation.h"
#include "sdre_checks_internal.h"

#include <math.h>
#include <string.h>

#define EXC_TWO_PI 6.283185307179586

static void set_segment(sdre_excitation_segment *s, sdre_excitation_kind kind, double duration_s,
                        double amplitude, double speed_m_s, double f_start_hz, double f_end_hz)
{
    s->kind = kind;
    s->duration_s = duration_s;
    s->amplitude = amplitude;
    s->speed_m_s = speed_m_s;
    s->f_start_hz = f_start_hz;
    s->f_end_hz = f_end_hz;
    /* 2.5 amplitudes of a position segment (the law lags and overshoots), 3 cm in the command
     * chirp; speeds and pressure well inside the stroke's and the supply's */
    s->max_excursion_m = kind == SDRE_EXCITATION_COMMAND_CHIRP ? 0.03 : 2.5 * amplitude;
    s->max_speed_m_s = 0.3;
    s->max_load_pressure_Pa = 5.0e6;
}

void sdre_excitation_config_default(sdre_excitation_config *cfg)
{
    if (cfg == NULL) {
        return;
    }
    (void)memset(cfg, 0, sizeof *cfg);
    cfg->start_s = 1.0;
    cfg->taper_s = 0.5;
    /* force balance and compressibility: motion from 0.2 Hz to well above the mechanical
     * corner sigma/m (8.5 Hz), speed capped at 0.08 m/s */
    set_segment(&cfg->segment[0], SDRE_EXCITATION_POSITION_CHIRP, 25.0, 0.02, 0.08, 0.2, 12.0);
    set_segment(&cfg->segment[1], SDRE_EXCITATION_POSITION_CHIRP, 10.0, 0.004, 0.12, 4.0, 25.0);
    /* dead band: ramps at four speeds, each a whole number of triangle periods 4 A / v */
    set_segment(&cfg->segment[2], SDRE_EXCITATION_POSITION_RAMP, 15.0, 0.015, 0.004, 0.0, 0.0);
    set_segment(&cfg->segment[3], SDRE_EXCITATION_POSITION_RAMP, 15.0, 0.015, 0.008, 0.0, 0.0);
    set_segment(&cfg->segment[4], SDRE_EXCITATION_POSITION_RAMP, 7.5, 0.015, 0.016, 0.0, 0.0);
    set_segment(&cfg->segment[5], SDRE_EXCITATION_POSITION_RAMP, 3.75, 0.015, 0.032, 0.0, 0.0);
    /* valve: command sweep up to 2.5 times its natural frequency (24 Hz) */
    set_segment(&cfg->segment[6], SDRE_EXCITATION_COMMAND_CHIRP, 12.0, 0.8, 0.0, 1.0, 60.0);
    /* mass: a ramp at 0.06 m/s with a 0.4 V command sweep of 3-40 Hz on it */
    set_segment(&cfg->segment[7], SDRE_EXCITATION_POSITION_RAMP, 20.0, 0.015, 0.06, 3.0, 40.0);
    cfg->segment[7].sweep_amplitude_V = 0.4;
    /* compressibility: a command sweep across the hydraulic resonance (about 50 Hz) */
    set_segment(&cfg->segment[8], SDRE_EXCITATION_COMMAND_CHIRP, 10.0, 1.0, 0.0, 20.0, 80.0);
    cfg->segment_count = 9u;
}

double sdre_excitation_end_s(const sdre_excitation_config *cfg)
{
    double end_s;
    uint32_t i;
    if (cfg == NULL) {
        return (double)NAN;
    }
    end_s = cfg->start_s;
    for (i = 0u; i < cfg->segment_count && i < SDRE_EXCITATION_MAX_SEGMENTS; ++i) {
        end_s += cfg->segment[i].duration_s;
    }
    return end_s;
}

static bool segment_valid(const sdre_excitation_segment *s, double taper_s)
{
    const bool sweeping = s->kind != SDRE_EXCITATION_POSITION_RAMP;
    const bool common = sdre_finite_positive(s->duration_s) && sdre_finite_positive(s->amplitude) &&
                        sdre_finite_positive(s->max_excursion_m) &&
                        sdre_finite_positive(s->max_speed_m_s) &&
                        sdre_finite_positive(s->max_load_pressure_Pa) && isfinite(s->speed_m_s);
    if (!common || s->kind > SDRE_EXCITATION_COMMAND_CHIRP) {
        return false;
    }
    /* a ramp without a superimposed sweep has f_start_hz = 0 */
    if (!sweeping && s->f_start_hz == 0.0) {
        return s->speed_m_s > 0.0;
    }
    if (!sweeping && !(s->speed_m_s > 0.0 && sdre_finite_positive(s->sweep_amplitude_V))) {
        return false;
    }
    return s->speed_m_s >= 0.0 && sdre_finite_positive(s->f_start_hz) &&
           isfinite(s->f_end_hz) && s->f_end_hz >= s->f_start_hz &&
           2.0 * taper_s <= s->duration_s;
}

sdre_status sdre_excitation_init(sdre_excitation *e, const sdre_excitation_config *cfg)
{
    uint32_t i;
    if (e == NULL || cfg == NULL || cfg->segment_count == 0u ||
        cfg->segment_count > SDRE_EXCITATION_MAX_SEGMENTS || !isfinite(cfg->working_point_m) ||
        !isfinite(cfg->start_s) || cfg->start_s < 0.0 || !isfinite(cfg->taper_s) ||
        cfg->taper_s < 0.0) {
        return SDRE_INVALID_INPUT;
    }
    for (i = 0u; i < cfg->segment_count; ++i) {
        if (!segment_valid(&cfg->segment[i], cfg->taper_s)) {
            return SDRE_INVALID_INPUT;
        }
    }
    (void)memset(e, 0, sizeof *e);
    e->cfg = *cfg;
    e->phase = SDRE_EXCITATION_WAITING;
    e->segment_start_s = cfg->start_s;
    e->sp.position_m = cfg->working_point_m;
    return SDRE_OK;
}

/* Triangle of amplitude a at speed v, starting upwards from 0; returns the offset, *rate its
 * slope. */
static double triangle(double a, double v, double tau_s, double *rate)
{
    const double period_s = 4.0 * a / v;
    const double s = fmod(tau_s, period_s);
    if (s < 0.25 * period_s) {
        *rate = v;
        return v * s;
    }
    if (s < 0.75 * period_s) {
        *rate = -v;
        return a - v * (s - 0.25 * period_s);
    }
    *rate = v;
    return v * (s - 0.75 * period_s) - a;
}

/* Tapered logarithmic sweep a(t) sin(phi(t)); *rate its time derivative. */
static double chirp(const sdre_excitation_segment *s, double taper_s, double tau_s, double *rate)
{
    const double sweep = log(s->f_end_hz / s->f_start_hz) / s->duration_s; /* 1/s */
    const double f_hz = s->f_start_hz * exp(sweep * tau_s);
    /* phase: the integral of 2 pi f; a sweep of 0 is a plain sine */
    const double phase = sweep > 0.0 ? EXC_TWO_PI * (f_hz - s->f_start_hz) / sweep
                                     : EXC_TWO_PI * f_hz * tau_s;
    const double left_s = s->duration_s - tau_s;
    double amp = s->amplitude;
    double amp_rate = 0.0;
    double env;
    double env_rate;
    if (s->speed_m_s > 0.0 && amp * EXC_TWO_PI * f_hz > s->speed_m_s) {
        amp = s->speed_m_s / (EXC_TWO_PI * f_hz); /* the speed cap: a falls as 1/f */
        amp_rate = -amp * sweep;
    }
    if (tau_s < taper_s) {
        env = tau_s / taper_s;
        env_rate = 1.0 / taper_s;
    } else if (left_s < taper_s) {
        env = left_s / taper_s;
        env_rate = -1.0 / taper_s;
    } else {
        env = 1.0; /* between the tapers */
        env_rate = 0.0;
    }
    *rate = (env_rate * amp + env * amp_rate) * sin(phase) +
            env * amp * EXC_TWO_PI * f_hz * cos(phase);
    return env * amp * sin(phase);
}

const sdre_setpoint *sdre_excitation_reference(sdre_excitation *e, double time_s,
                                               double *command_offset_V)
{
    const sdre_excitation_segment *s;
    double tau_s;
    double offset;
    double rate = 0.0;
    uint32_t i;
    if (e == NULL || command_offset_V == NULL) {
        return NULL;
    }
    *command_offset_V = 0.0;
    if (e->phase == SDRE_EXCITATION_ABORTED) {
        return NULL;
    }
    (void)memset(&e->sp, 0, sizeof e->sp);
    e->sp.position_m = e->cfg.working_point_m;
    if (e->phase == SDRE_EXCITATION_WAITING && time_s >= e->cfg.start_s) {
        e->phase = SDRE_EXCITATION_RUNNING;
    }
    /* advance past every segment that has ended (a late tick may skip one) */
    for (i = 0u; i < SDRE_EXCITATION_MAX_SEGMENTS && e->phase == SDRE_EXCITATION_RUNNING &&
                 time_s >= e->segment_start_s + e->cfg.segment[e->segment].duration_s;
         ++i) {
        e->segment_start_s += e->cfg.segment[e->segment].duration_s;
        ++e->segment;
        if (e->segment >= e->cfg.segment_count) {
            e->phase = SDRE_EXCITATION_DONE;
        }
    }
    if (e->phase != SDRE_EXCITATION_RUNNING) {
        return &e->sp;
    }
    s = &e->cfg.segment[e->segment];
    tau_s = time_s - e->segment_start_s;
    if (s->kind == SDRE_EXCITATION_POSITION_RAMP) {
        offset = triangle(s->amplitude, s->speed_m_s, tau_s, &rate);
        if (s->f_start_hz > 0.0) {
            /* a command sweep on top: accelerations while sliding in one direction (the force
             * balance sees the mass without a friction reversal), open loop at any frequency */
            sdre_excitation_segment sweep = *s;
            double sweep_rate;
            sweep.amplitude = s->sweep_amplitude_V;
            sweep.speed_m_s = 0.0;
            *command_offset_V = chirp(&sweep, e->cfg.taper_s, tau_s, &sweep_rate);
        }
    } else {
        offset = chirp(s, e->cfg.taper_s, tau_s, &rate);
    }
    if (s->kind == SDRE_EXCITATION_COMMAND_CHIRP) {
        *command_offset_V = offset;
    } else {
        e->sp.position_m += offset;
        e->sp.velocity_m_s = rate;
    }
    return &e->sp;
}

sdre_excitation_phase sdre_excitation_check(sdre_excitation *e, const sdre_tick_report *report)
{
    const sdre_excitation_segment *s;
    uint32_t reason = 0u;
    if (e == NULL || report == NULL) {
        return SDRE_EXCITATION_ABORTED;
    }
    if (e->phase != SDRE_EXCITATION_RUNNING) {
        return e->phase;
    }
    s = &e->cfg.segment[e->segment];
    if (report->faults != 0u) {
        reason |= SDRE_EXCITATION_CONTROLLER_FAULT;
    }
    /* the negated comparisons also catch a NaN estimate */
    if (!(fabs(report->state[SDRE_X_Y] - e->cfg.working_point_m) <= s->max_excursion_m)) {
        reason |= SDRE_EXCITATION_LIMIT_EXCURSION;
    }
    if (!(fabs(report->state[SDRE_X_YDOT]) <= s->max_speed_m_s)) {
        reason |= SDRE_EXCITATION_LIMIT_SPEED;
    }
    if (!(fabs(report->state[SDRE_X_PL]) <= s->max_load_pressure_Pa)) {
        reason |= SDRE_EXCITATION_LIMIT_PRESSURE;
    }
    if (reason != 0u) {
        e->phase = SDRE_EXCITATION_ABORTED;
        e->abort_reason = reason;
    }
    return e->phase;
}
