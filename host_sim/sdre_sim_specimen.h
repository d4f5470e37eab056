/**
 * @file sdre_sim_specimen.h
 * @brief Isolator specimens mounted on the desktop rig: an external force the controller's model
 *        does not know.
 *
 * F_s (N) is the force the specimen exerts on the rod; eq. (7) of the plant becomes
 *   m yddot + sigma ydot + F_f + F_s = A_p P_L             (a spring: F_s = k y)
 *
 * Kinds (sdre-sil --specimen), with their parameter names (--specimen-param NAME=VALUE):
 *
 * linear: a spring-damper, F_s = k y + c ydot.
 *   k (N/m, >= 0), c (N s/m, >= 0). Defaults k = 1e5 N/m, c = 1e4 N s/m.
 *
 * lrb: a lead-rubber bearing, Bouc-Wen (the form of OpenSees' ElastomericBearingBoucWen):
 *   F_s  = alpha k0 y + (1 - alpha) F_y z,      k0 = F_y / u_y
 *   zdot = (ydot / u_y) (A - |z|^eta (gamma + beta sgn(z ydot)))
 *   F_y (N, > 0), alpha (-, 0..1), u_y (m, > 0), k0 (N/m, > 0: sets u_y = F_y / k0 with the F_y
 *   set so far), A (-, > 0), beta, gamma (-, beta + gamma > 0, beta >= gamma: a loop that
 *   dissipates), eta (-, 0.5..100).
 *   Defaults: the published bearing (Kumar et al. 2015 with OpenSees' element: F_y = 207 kN,
 *   alpha = 0.038, u_y = 7 mm, A = 1, beta = gamma = 0.5, eta = 1) with its forces scaled by
 *   12/207 and its displacements kept: F_y = 12 kN. At the qualification amplitude D = 0.1 m it
 *   peaks at alpha k0 D + (1 - alpha) F_y = 6.5 + 11.5 = 18.1 kN, 30 % of A_p P_s = 60 kN at the
 *   default 6 MPa supply; at the peak speed 2 pi D / T_M = 0.31 m/s (T_M = 2 s) the bearing
 *   carries about 11.5 kN and the actuator's own viscous and Coulomb friction about 8.4 kN, so
 *   P_L stays near a third of P_s and the valve's flow sqrt(P_s - P_L) keeps over 80 % of its
 *   unloaded value. The published bearing itself runs on a 21 MPa supply (A_p P_s = 210 kN):
 *     sdre-sil --controller tracking --plant-param Ps=21e6 --model-param Ps=21e6
 *       --specimen lrb --specimen-param F_y=207e3 --specimen-param alpha=0.038
 *       --specimen-param u_y=0.007 --amplitude 0.01 --frequency 0.5
 *   but only to about D = 10 mm (186 kN, 89 % of A_p P_s, 0.3 mm max error): its yield force is
 *   99 % of A_p P_s, so at 20 mm the load pressure reaches the supervisor's limit (0.95 P_s).
 *
 * fps: a friction pendulum,
 *   F_s  = (W / R) y + mu(|v_s|) W z,   mu(v) = mu_fast - (mu_fast - mu_slow) exp(-a v)
 *   zdot = (ydot / u_slide) (1 - z^2 (1 + sgn(z ydot)) / 2)
 *   z is a Bouc-Wen variable with A = 1, beta = gamma = 1/2, eta = 2: from rest its curve is
 *   z = tanh(y / u_slide), a smooth onset of sliding over u_slide; on a reversal it returns
 *   linearly (slope 1/u_slide) to 0 and follows the tanh again, |z| <= 1.
 *   v_s = ydot - u_slide zdot is the sliding speed (u_slide z is the deflection before
 *   sliding): ydot z^2 while loading, 0 on the line after a reversal. mu(|ydot|) would give
 *   that line a negative damping W z a (mu_fast - mu_slow), 300 kN s/m at the defaults (the
 *   actuator's own is 23.6 kN s/m), and the rod would chatter after every reversal. In full
 *   sliding (|z| = 1) v_s = ydot.
 *   W (N, > 0), R (m, > 0), mu_slow, mu_fast (-, 0 <= mu_slow <= mu_fast <= 1), a (s/m, >= 0),
 *   u_slide (m, > 0). Defaults W = 120 kN, R = 2 m (pendulum period 2.8 s), mu_slow = 0.05,
 *   mu_fast = 0.10, a = 50 s/m, u_slide = 1 mm: at most 18 kN (30 % of A_p P_s) at
 *   D = 0.1 m.
 *
 * none: F_s = 0 (the default; the plant is then the paper's).
 *
 * The hysteretic variable z is a state of the plant, integrated with the plant's RK4 sub-steps
 * and its stick-slip events (sdre_sim_plant.h): while the rod is stuck ydot = 0, so zdot = 0
 * and F_s is constant. The plant clamps z to its bound sdre_sim_specimen_z_bound(), which the
 * exact solution never leaves, so a stiff step cannot run away.
 *
 * Stiffness: the z equation has the rate |ydot|/u_y (times eta near |z| = 1). A sine reverses
 * at rest, so z's transitions happen at low speed and the loops are exact to 1e-6 (relative
 * area, tests/sim/test_sim_specimen.c). The hard case is a reversal at speed; against its
 * closed form at 0.6 m/s (the valve wide open) with the rig's 10 sub-steps a tick (0.1 ms):
 * |z error| 1.3e-6 at u_y = 1 mm (600/s; the fps default), 1.4e-4 at 0.2 mm (3000/s), 0.09 at
 * 50 um (12000/s), 1e-5 there with --substeps 100. Keep |ydot|_max x tick / (substeps x u_y)
 * below about 0.3.
 */
#ifndef SDRE_SIM_SPECIMEN_H
#define SDRE_SIM_SPECIMEN_H

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Which specimen is mounted. */
typedef enum sdre_sim_specimen_kind {
    SDRE_SIM_SPECIMEN_NONE = 0,   /**< nothing: F_s = 0 */
    SDRE_SIM_SPECIMEN_LINEAR = 1, /**< spring-damper */
    SDRE_SIM_SPECIMEN_LRB = 2,    /**< lead-rubber bearing (Bouc-Wen) */
    SDRE_SIM_SPECIMEN_FPS = 3     /**< friction pendulum */
} sdre_sim_specimen_kind;

/** Specimen configuration. Every kind's parameters are kept; only those of kind are used. */
typedef struct sdre_sim_specimen {
    sdre_sim_specimen_kind kind;
    /* linear */
    double stiffness_N_m;          /**< k (N/m) */
    double damping_Ns_m;           /**< c (N s/m) */
    /* lrb */
    double yield_force_N;          /**< F_y (N) */
    double post_yield_ratio;       /**< alpha (-): post-yield over initial stiffness */
    double yield_displacement_m;   /**< u_y (m) */
    double bw_a;                   /**< A (-) */
    double bw_beta;                /**< beta (-) */
    double bw_gamma;               /**< gamma (-) */
    double bw_eta;                 /**< eta (-): sharpness of yield */
    /* fps */
    double weight_N;               /**< W (N): vertical load */
    double radius_m;               /**< R (m): radius of the sliding surface */
    double friction_slow;          /**< mu_slow (-): friction coefficient at rest */
    double friction_fast;          /**< mu_fast (-): at high speed */
    double friction_rate_s_m;      /**< a (s/m): how fast mu rises with speed */
    double slide_displacement_m;   /**< u_slide (m): displacement of the sliding onset */
} sdre_sim_specimen;

/** @brief Kind none, every kind's parameters at the defaults of the file comment. */
void sdre_sim_specimen_default(sdre_sim_specimen *s);

/** @brief The --specimen word of @p kind ("none", "linear", "lrb", "fps"; "?" for others). */
const char *sdre_sim_specimen_kind_name(sdre_sim_specimen_kind kind);

/** @brief The kind of word @p name into @p kind. @return false (kind untouched) for an
 *         unknown word. */
bool sdre_sim_specimen_kind_parse(const char *name, sdre_sim_specimen_kind *kind);

/** @brief true when the parameters of s->kind are usable (each in the range of the file
 *         comment, beta + gamma > 0, beta >= gamma, mu_slow <= mu_fast); kind none is always
 *         usable, an unknown kind never. */
bool sdre_sim_specimen_check(const sdre_sim_specimen *s);

/** @brief The specimen force F_s (N) at position @p y_m, velocity @p ydot_m_s and hysteretic
 *         variable @p z (-; unused by linear and none). */
double sdre_sim_specimen_force(const sdre_sim_specimen *s, double y_m, double ydot_m_s,
                               double z);

/** @brief zdot (1/s) at velocity @p ydot_m_s and @p z; 0 for linear and none. */
double sdre_sim_specimen_z_rate(const sdre_sim_specimen *s, double ydot_m_s, double z);

/** @brief The bound of |z|: (A / (beta + gamma))^(1/eta) for lrb, 1 for fps, 0 otherwise. */
double sdre_sim_specimen_z_bound(const sdre_sim_specimen *s);

/** @brief Number of parameter names (all kinds). */
size_t sdre_sim_specimen_param_count(void);

/** @brief Parameter name @p index (NULL when @p index >= sdre_sim_specimen_param_count()). */
const char *sdre_sim_specimen_param_name(size_t index);

/** @brief The kind parameter @p index belongs to (NONE when out of range). */
sdre_sim_specimen_kind sdre_sim_specimen_param_kind(size_t index);

/** Outcome of sdre_sim_specimen_set_param(). */
typedef enum sdre_sim_specimen_param_status {
    SDRE_SIM_SPECIMEN_PARAM_SET = 0,          /**< applied */
    SDRE_SIM_SPECIMEN_PARAM_UNKNOWN_NAME = 1, /**< no parameter of that name (or no '=') */
    SDRE_SIM_SPECIMEN_PARAM_WRONG_KIND = 2,   /**< a parameter of another kind than s->kind */
    SDRE_SIM_SPECIMEN_PARAM_BAD_VALUE = 3     /**< not a finite number in the parameter's range
                                                   (k0: also when F_y is not positive) */
} sdre_sim_specimen_param_status;

/**
 * @brief Apply "NAME=VALUE" to @p s; NAME must belong to s->kind (select the kind first).
 * @return SET; UNKNOWN_NAME; WRONG_KIND; BAD_VALUE. @p s is untouched unless SET.
 */
sdre_sim_specimen_param_status sdre_sim_specimen_set_param(sdre_sim_specimen *s,
                                                           const char *name_eq_value);

#ifdef __cplusplus
}
#endif

#endif /* SDRE_SIM_SPECIMEN_H */
