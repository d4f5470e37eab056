/* record_capacity FILE BANDWIDTH_HZ [RISE_M_S FALL_M_S]: how far a trajectory file asks more speed
 * of the default rig than its valve can give, as a JSON object on stdout (exit 0; 1 on a bad file,
 * bandwidth or limit).
 *
 * The reference is the firmware's smoother of the file at BANDWIDTH_HZ (what the tracking mode
 * follows), evaluated every 0.1 ms. At each instant the load the motion needs is
 * P_L = (m y'' + sigma y' + F_s sgn y') / A_p (eq. 7, the plant's parameters), and the fastest
 * the piston can then move is the plant's own load flow (sdre_sim_plant_load_flow()) at the spool
 * the full DAC command holds, v_e0 + k_e u_max, over A_p. Where |y'| exceeds that the piston must
 * fall behind: over each such stretch the shortfall integral(|y'| - v_cap) dt is what a follower
 * that is on the reference when the stretch begins loses, whatever its law, up to the
 * compressibility flow V_0/(2 beta) dP_L/dt left out here and the difference between the table
 * and its smoothed version.
 *
 *   peak_speed_m_s         max |y'| of the smoothed reference
 *   capacity_deficit_m     the largest shortfall of one stretch (0: inside the capacity)
 *   time_above_capacity_s  total time with |y'| above the capacity
 *   least_error_m          with RISE_M_S and FALL_M_S: the least max |y - file| of any motion
 *                          whose speed stays within them, against the file's linear
 *                          interpolation: half the largest (y_i - y_j) - RISE (t_i - t_j) or
 *                          (y_j - y_i) - FALL (t_i - t_j) over every pair of samples j < i, by
 *                          brute force (least_error_brute.h; the firmware's speed shaping
 *                          reports the same figure from a running minimum)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "least_error_brute.h"
#include "sdre.h"
#include "sdre_sim_rig.h"
#include "sdre_trajectory.h"

#define MAX_SAMPLES 2000000u
#define STEP_S 1e-4

int main(int argc, char **argv)
{
    static double t[MAX_SAMPLES], y[MAX_SAMPLES];
    size_t n = 0;
    char line[512];
    FILE *f;
    double bandwidth_hz, end_s, peak = 0.0, worst = 0.0, stretch = 0.0, above_s = 0.0;
    sdre_trajectory_table table;
    sdre_trajectory_smoother smoother;
    sdre_sim_rig_config rig;
    sdre_controller_config controller;
    const sdre_model_params *p;
    double spool_pos_V, spool_neg_V;
    long k, steps;

    double rise_m_s = 0.0, fall_m_s = 0.0;

    if (argc != 3 && argc != 5) {
        fprintf(stderr, "usage: record_capacity FILE BANDWIDTH_HZ [RISE_M_S FALL_M_S]\n");
        return 1;
    }
    bandwidth_hz = atof(argv[2]);
    if (argc == 5) {
        rise_m_s = atof(argv[3]);
        fall_m_s = atof(argv[4]);
        if (!(rise_m_s > 0.0) || !(fall_m_s > 0.0)) {
            fprintf(stderr, "record_capacity: limits must be > 0\n");
            return 1;
        }
    }
    f = fopen(argv[1], "r");
    if (f == NULL || fgets(line, sizeof line, f) == NULL) {
        fprintf(stderr, "record_capacity: cannot read %s\n", argv[1]);
        return 1;
    }
    while (fgets(line, sizeof line, f) != NULL && n < MAX_SAMPLES) {
        if (line[0] == '#' || line[0] == '\n') {
            continue;
        }
        if (sscanf(line, "%lf,%lf", &t[n], &y[n]) != 2) {
            fprintf(stderr, "record_capacity: bad row %zu in %s\n", n + 1u, argv[1]);
            fclose(f);
            return 1;
        }
        ++n;
    }
    fclose(f);
    if (n < 2u) {
        fprintf(stderr, "record_capacity: fewer than two samples in %s\n", argv[1]);
        return 1;
    }
    table.time_s = t;
    table.position_m = y;
    table.count = n;
    table.sample_period_s = (t[n - 1u] - t[0]) / (double)(n - 1u);
    if (sdre_trajectory_smoother_init(&smoother, &table, bandwidth_hz) != SDRE_OK) {
        fprintf(stderr, "record_capacity: the smoother refuses %s at %g Hz\n", argv[1],
                bandwidth_hz);
        return 1;
    }

    sdre_sim_rig_config_default(&rig);
    sdre_controller_config_default(&controller);
    p = &rig.plant.model;
    spool_pos_V = p->spool_bias_V + p->valve_input_gain * controller.dac_max_V;
    spool_neg_V = p->spool_bias_V + p->valve_input_gain * controller.dac_min_V;

    end_s = t[n - 1u] + smoother.half_width_s;
    steps = (long)ceil((end_s - t[0]) / STEP_S);
    for (k = 0; k <= steps; ++k) {
        sdre_flat_reference r;
        double v, a, load_Pa, v_cap, excess;
        sdre_trajectory_smoother_eval(&smoother, t[0] + (double)k * STEP_S, &r);
        v = r.y[1];
        a = r.y[2];
        load_Pa = (p->mass_kg * a + p->viscous_friction_Ns_m * v +
                   sdre_model_sliding_friction(p, v)) /
                  p->piston_area_m2;
        v_cap = fabs(sdre_sim_plant_load_flow(&rig.plant, v >= 0.0 ? spool_pos_V : spool_neg_V,
                                              load_Pa)) /
                p->piston_area_m2;
        excess = fabs(v) - v_cap;
        if (fabs(v) > peak) {
            peak = fabs(v);
        }
        if (excess > 0.0) {
            stretch += excess * STEP_S;
            above_s += STEP_S;
            if (stretch > worst) {
                worst = stretch;
            }
        } else {
            stretch = 0.0;
        }
    }
    printf("{\"peak_speed_m_s\": %.9g, \"capacity_deficit_m\": %.9g, "
           "\"time_above_capacity_s\": %.9g",
           peak, worst, above_s);
    if (argc == 5) {
        printf(", \"least_error_m\": %.9g", least_error_brute(t, y, n, rise_m_s, fall_m_s));
    }
    printf("}\n");
    return 0;
}
