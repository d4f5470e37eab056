/* The paper's hydraulic model: parameters, flow coefficient, SDC matrices (eqs. 11, 15, 17-18). */
#include "sdre_model.h"
#include "sdre_sqrt.h"
#include "sdre_checks_internal.h"

#include <math.h>
#include <string.h>

/* Parameter table: tool name and position inside sdre_model_params. A const table (read-only
 * data), so the core keeps no mutable globals. */
typedef struct {
    const char *name;
    size_t offset;
} param_entry;

#define PARAM(n, field) { (n), offsetof(sdre_model_params, field) }
static const param_entry k_params[] = {
    PARAM("m", mass_kg),
    PARAM("sigma", viscous_friction_Ns_m),
    PARAM("Fc", coulomb_friction_N),
    PARAM("mu", guide_friction_coeff),
    PARAM("N", guide_normal_load_N),
    PARAM("Ap", piston_area_m2),
    PARAM("V0", chamber_volume_m3),
    PARAM("beta", bulk_modulus_Pa),
    PARAM("kqp", flow_gain_pos),
    PARAM("kqn", flow_gain_neg),
    PARAM("vep", deadband_pos_V),
    PARAM("ven", deadband_neg_V),
    PARAM("ve0", spool_bias_V),
    PARAM("ke", valve_input_gain),
    PARAM("wn", valve_natural_freq_rad_s),
    PARAM("zeta", valve_damping),
    PARAM("Ps", supply_pressure_Pa),
    PARAM("dve", ve_zero_substitute_V),
};
#define PARAM_COUNT (sizeof k_params / sizeof k_params[0])
#define PARAM_NAME_MAX 16u /* longest name is 5 characters; bound for the comparison loop */

void sdre_model_params_default(sdre_model_params *p)
{
    if (p == NULL) {
        return;
    }
    p->mass_kg = 441.0;
    p->viscous_friction_Ns_m = 23555.0;
    p->coulomb_friction_N = 950.0;
    p->guide_friction_coeff = 0.01;
    p->guide_normal_load_N = 4326.0;
    p->piston_area_m2 = 0.01;
    p->chamber_volume_m3 = 0.004;
    p->bulk_modulus_Pa = 1e9;
    p->flow_gain_pos = 6.15e-7;
    p->flow_gain_neg = 5.86e-7;
    p->deadband_pos_V = 0.43;
    p->deadband_neg_V = -0.21;
    p->spool_bias_V = 0.01;
    p->valve_input_gain = 0.49;
    p->valve_natural_freq_rad_s = 152.3;
    p->valve_damping = 0.7;
    p->supply_pressure_Pa = 6e6;
    p->ve_zero_substitute_V = 1e-6;
}

size_t sdre_model_param_count(void) { return PARAM_COUNT; }

const char *sdre_model_param_name(size_t index)
{
    return index < PARAM_COUNT ? k_params[index].name : NULL;
}

double *sdre_model_param_field(sdre_model_params *p, size_t index)
{
    if (p == NULL || index >= PARAM_COUNT) {
        return NULL;
    }
    return (double *)(void *)((unsigned char *)p + k_params[index].offset);
}

static bool names_equal(const char *a, const char *b)
{
    size_t i;
    /* The bound only keeps the loop bounded: b is a table name of at most 5 characters, so a
     * mismatch or its NUL returns first. */
    for (i = 0; i < PARAM_NAME_MAX; ++i) { /* GCOVR_EXCL_BR_LINE */
        if (a[i] != b[i]) {
            return false;
        }
        if (a[i] == '\0') {
            return true;
        }
    }
    return false; /* GCOVR_EXCL_LINE: not reached, see the bound above */
}

size_t sdre_model_param_find(const char *name)
{
    size_t i;
    if (name == NULL) {
        return PARAM_COUNT;
    }
    for (i = 0; i < PARAM_COUNT; ++i) {
        if (names_equal(name, k_params[i].name)) {
            return i;
        }
    }
    return PARAM_COUNT;
}

bool sdre_finite_positive(double v) { return isfinite(v) && v > 0.0; }
static bool non_negative(double v) { return isfinite(v) && v >= 0.0; }

sdre_status sdre_model_params_check(const sdre_model_params *p)
{
    if (p == NULL) {
        return SDRE_INVALID_INPUT;
    }
    if (!sdre_finite_positive(p->mass_kg) || !non_negative(p->viscous_friction_Ns_m) ||
        !non_negative(p->coulomb_friction_N) || !non_negative(p->guide_friction_coeff) ||
        !non_negative(p->guide_normal_load_N) || !sdre_finite_positive(p->piston_area_m2) ||
        !sdre_finite_positive(p->chamber_volume_m3) || !sdre_finite_positive(p->bulk_modulus_Pa) ||
        !sdre_finite_positive(p->flow_gain_pos) || !sdre_finite_positive(p->flow_gain_neg) ||
        !sdre_finite_positive(p->deadband_pos_V) || !isfinite(p->deadband_neg_V) ||
        !(p->deadband_neg_V < 0.0) || !isfinite(p->spool_bias_V) ||
        !sdre_finite_positive(p->valve_input_gain) || !sdre_finite_positive(p->valve_natural_freq_rad_s) ||
        !sdre_finite_positive(p->valve_damping) || !sdre_finite_positive(p->supply_pressure_Pa) ||
        !sdre_finite_positive(p->ve_zero_substitute_V)) {
        return SDRE_INVALID_INPUT;
    }
    return SDRE_OK;
}

double sdre_model_ve_substitute(const sdre_model_params *p, double ve_V)
{
    return ve_V == 0.0 ? p->ve_zero_substitute_V : ve_V;
}

double sdre_model_flow_coefficient(const sdre_model_params *p, double ve_V)
{
    /* k (ve - v_edge) / ve rather than k (1 - v_edge / ve): the subtraction is exact near the
     * edges (Sterbenz), so Psi keeps full relative accuracy where it is tiny. */
    if (ve_V > p->deadband_pos_V) {
        return p->flow_gain_pos * ((ve_V - p->deadband_pos_V) / ve_V);
    }
    if (ve_V < p->deadband_neg_V) {
        return p->flow_gain_neg * ((ve_V - p->deadband_neg_V) / ve_V);
    }
    return 0.0;
}

double sdre_model_sliding_friction(const sdre_model_params *p, double ydot_m_s)
{
    const double level = p->coulomb_friction_N + p->guide_friction_coeff * p->guide_normal_load_N;
    if (ydot_m_s > 0.0) {
        return level;
    }
    if (ydot_m_s < 0.0) {
        return -level;
    }
    return 0.0;
}

sdre_status sdre_model_sdc(const sdre_model_params *p, const double x[SDRE_MODEL_N], sdre_sdc *sdc)
{
    double vt;
    double headroom_Pa;
    double w2;
    int i;

    if (p == NULL || x == NULL || sdc == NULL) {
        return SDRE_INVALID_INPUT;
    }
    for (i = 0; i < SDRE_MODEL_N; ++i) {
        if (!isfinite(x[i])) {
            return SDRE_INVALID_INPUT;
        }
    }
    vt = sdre_model_ve_substitute(p, x[SDRE_X_VE]);
    /* At or beyond supply pressure no flow can enter: a35 = 0 exactly (never sqrt < 0). */
    headroom_Pa = p->supply_pressure_Pa - fabs(x[SDRE_X_PL]);
    if (!(headroom_Pa > 0.0)) {
        headroom_Pa = 0.0;
    }
    w2 = p->valve_natural_freq_rad_s * p->valve_natural_freq_rad_s;

    sdc->a11 = -p->viscous_friction_Ns_m / p->mass_kg;
    sdc->a13 = p->piston_area_m2 / p->mass_kg;
    sdc->a15 = -sdre_model_sliding_friction(p, x[SDRE_X_YDOT]) / (p->mass_kg * vt);
    sdc->a31 = -2.0 * p->bulk_modulus_Pa * p->piston_area_m2 / p->chamber_volume_m3;
    sdc->a35 = 2.0 * p->bulk_modulus_Pa * sdre_model_flow_coefficient(p, vt) * sdre_sqrt(headroom_Pa) /
               p->chamber_volume_m3;
    sdc->a44 = -2.0 * p->valve_damping * p->valve_natural_freq_rad_s;
    /* (vt - v_e0)/vt: same cancellation-free form as the flow coefficient. */
    sdc->a45 = -((vt - p->spool_bias_V) / vt) * w2;
    sdc->b4 = w2 * p->valve_input_gain;
    return SDRE_OK;
}

void sdre_sdc_to_dense(const sdre_sdc *sdc, double A[SDRE_MODEL_N * SDRE_MODEL_N],
                       double B[SDRE_MODEL_N])
{
    (void)memset(A, 0, sizeof(double) * SDRE_MODEL_N * SDRE_MODEL_N);
    (void)memset(B, 0, sizeof(double) * SDRE_MODEL_N);
    /* Row-major: a_rc (1-based, as in the paper) at index 5 (r - 1) + (c - 1). */
    A[0] = sdc->a11;
    A[2] = sdc->a13;
    A[4] = sdc->a15;
    A[5] = 1.0;
    A[10] = sdc->a31;
    A[14] = sdc->a35;
    A[18] = sdc->a44;
    A[19] = sdc->a45;
    A[23] = 1.0;
    B[3] = sdc->b4;
}
