/* Estimation stage: state-variable filters for y, ydot and ve, vedot, the P_L low-pass
 * (see sdre_estimator.h). */
#include "sdre_estimator.h"

#include <math.h>
#include <stddef.h>

#define SDRE_PI 3.14159265358979323846

/* Exact discretisation of x'' + 2 w x' + w^2 x = w^2 u (critically damped) for an input that is
 * linear between samples (first-order hold): the measured signal is a sampled continuous one,
 * so a ramp is reproduced exactly: rate = slope with no sampling bias (a zero-order hold reads
 * a ramp's rate 0.8 % low at 50 Hz and 8 % low at 160 Hz), value lagging by exactly 2 / w.
 *   x[k+1] = Phi x[k] + Gamma0 u[k] + Gamma1 (u[k+1] - u[k]) / T
 *   Phi = e^{AT} = e^{-wT} [1 + wT, T; -w^2 T, 1 - wT]
 *   Gamma0 = A^-1 (Phi - I) B,  Gamma1 = T Gamma0 - A^-1 (T Phi B - Gamma0)
 * with B = [0; w^2] and A^-1 = [-2/w, -1/w^2; 1, 0]. */
void sdre_svf_design(sdre_svf *f, double bandwidth_hz, double tick_s)
{
    const double w = 2.0 * SDRE_PI * bandwidth_hz;
    const double T = tick_s;
    const double decay = exp(-w * T);
    const double b2 = w * w;
    double pb0, pb1, t0, t1;
    f->phi[0] = decay * (1.0 + w * T);
    f->phi[1] = decay * T;
    f->phi[2] = -decay * w * w * T;
    f->phi[3] = decay * (1.0 - w * T);
    /* Gamma0 = A^-1 (Phi - I) B: (Phi - I) B = [phi01 b2; (phi11 - 1) b2] */
    pb0 = f->phi[1] * b2;
    pb1 = (f->phi[3] - 1.0) * b2;
    f->gamma[0] = -2.0 / w * pb0 - pb1 / b2;
    f->gamma[1] = pb0;
    /* Gamma1 = T Gamma0 - A^-1 (T Phi B - Gamma0) */
    t0 = T * f->phi[1] * b2 - f->gamma[0];
    t1 = T * f->phi[3] * b2 - f->gamma[1];
    f->gamma1[0] = T * f->gamma[0] - (-2.0 / w * t0 - t1 / b2);
    f->gamma1[1] = T * f->gamma[1] - t0;
    f->inv_tick = 1.0 / T;
    f->value = 0.0;
    f->rate = 0.0;
    f->last_input = 0.0;
}

void sdre_svf_prime(sdre_svf *f, double input)
{
    f->value = input;
    f->rate = 0.0;
    f->last_input = input;
}

void sdre_svf_update(sdre_svf *f, double input)
{
    const double slope = (input - f->last_input) * f->inv_tick;
    const double value = f->phi[0] * f->value + f->phi[1] * f->rate +
                         f->gamma[0] * f->last_input + f->gamma1[0] * slope;
    const double rate = f->phi[2] * f->value + f->phi[3] * f->rate +
                        f->gamma[1] * f->last_input + f->gamma1[1] * slope;
    f->value = value;
    f->rate = rate;
    f->last_input = input;
}

double sdre_estimator_pressure_alpha(double pressure_filter_hz, double tick_s)
{
    return 1.0 - exp(-2.0 * SDRE_PI * pressure_filter_hz * tick_s);
}

void sdre_estimator_init(sdre_estimator *est, double position_filter_hz, double spool_filter_hz,
                         double pressure_filter_hz, double tick_s)
{
    if (est == NULL) {
        return;
    }
    sdre_svf_design(&est->position_filter, position_filter_hz, tick_s);
    sdre_svf_design(&est->spool_filter, spool_filter_hz, tick_s);
    est->pressure_alpha = sdre_estimator_pressure_alpha(pressure_filter_hz, tick_s);
    est->pressure_filtered_Pa = 0.0;
    est->primed = false;
}

void sdre_estimator_update(sdre_estimator *est, double position_m, double pressure_a_Pa,
                           double pressure_b_Pa, double spool_V)
{
    const double pl = pressure_a_Pa - pressure_b_Pa;
    if (est == NULL) {
        return;
    }
    if (!est->primed) {
        sdre_svf_prime(&est->position_filter, position_m);
        sdre_svf_prime(&est->spool_filter, spool_V);
        est->pressure_filtered_Pa = pl;
        est->primed = true;
    } else {
        sdre_svf_update(&est->position_filter, position_m);
        sdre_svf_update(&est->spool_filter, spool_V);
        est->pressure_filtered_Pa += est->pressure_alpha * (pl - est->pressure_filtered_Pa);
    }
}

void sdre_estimator_state(const sdre_estimator *est, double x[SDRE_MODEL_N])
{
    if (est == NULL || x == NULL) {
        return;
    }
    x[SDRE_X_YDOT] = est->position_filter.rate;
    x[SDRE_X_Y] = est->position_filter.value;
    x[SDRE_X_PL] = est->pressure_filtered_Pa;
    x[SDRE_X_VEDOT] = est->spool_filter.rate;
    x[SDRE_X_VE] = est->spool_filter.value;
}

void sdre_estimator_restart(sdre_estimator *est)
{
    if (est != NULL) {
        est->primed = false;
    }
}

/* Error dynamics of the observer (friction left out): the characteristic polynomial is
 * s^4 + (a + l0) s^3 + (a l0 + l1) s^2 - (l2/m) s - l3/m with a = sigma/m; matched to
 * (s + w)^4. */
void sdre_force_observer_init(sdre_force_observer *obs, const sdre_model_params *p,
                              double bandwidth_hz, double stick_speed_m_s, double tick_s)
{
    double w, a;
    if (obs == NULL || p == NULL) {
        return;
    }
    w = 2.0 * SDRE_PI * bandwidth_hz;
    a = p->viscous_friction_Ns_m / p->mass_kg;
    obs->gain[0] = 4.0 * w - a;
    obs->gain[1] = 6.0 * w * w - a * obs->gain[0];
    obs->gain[2] = -4.0 * p->mass_kg * w * w * w;
    obs->gain[3] = -p->mass_kg * w * w * w * w;
    obs->mass_kg = p->mass_kg;
    obs->viscous_Ns_m = p->viscous_friction_Ns_m;
    obs->area_m2 = p->piston_area_m2;
    obs->friction_N = p->coulomb_friction_N + p->guide_friction_coeff * p->guide_normal_load_N;
    obs->stick_speed_m_s = stick_speed_m_s;
    obs->tick_s = tick_s;
    obs->position_m = 0.0;
    obs->velocity_m_s = 0.0;
    obs->force_N = 0.0;
    obs->force_rate_N_s = 0.0;
    obs->primed = false;
}

void sdre_force_observer_update(sdre_force_observer *obs, double position_m,
                                double load_pressure_Pa)
{
    double e, net, friction, accel, T;
    if (obs == NULL) {
        return;
    }
    if (!obs->primed) {
        obs->position_m = position_m;
        obs->velocity_m_s = 0.0;
        obs->force_N = obs->area_m2 * load_pressure_Pa;
        obs->force_rate_N_s = 0.0;
        obs->primed = true;
        return;
    }
    T = obs->tick_s;
    e = position_m - obs->position_m;
    net = obs->area_m2 * load_pressure_Pa - obs->viscous_Ns_m * obs->velocity_m_s - obs->force_N;
    if (fabs(obs->velocity_m_s) >= obs->stick_speed_m_s) {
        friction = obs->velocity_m_s > 0.0 ? obs->friction_N : -obs->friction_N;
    } else {
        /* stuck: friction holds the net force up to its level (Karnopp) */
        friction = fmin(fmax(net, -obs->friction_N), obs->friction_N);
    }
    accel = (net - friction) / obs->mass_kg;
    /* position to second order in the tick: exact for a constant acceleration */
    obs->position_m += T * (obs->velocity_m_s + 0.5 * T * accel + obs->gain[0] * e);
    obs->velocity_m_s += T * (accel + obs->gain[1] * e);
    obs->force_N += T * (obs->force_rate_N_s + obs->gain[2] * e);
    obs->force_rate_N_s += T * obs->gain[3] * e;
}

void sdre_force_observer_restart(sdre_force_observer *obs)
{
    if (obs != NULL) {
        obs->primed = false;
    }
}
