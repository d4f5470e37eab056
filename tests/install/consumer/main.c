/* main.c: the README's gain, computed with an installed sdre */
#include <stdio.h>
#include <sdre/sdre.h>

int main(void)
{
    sdre_model_params model;
    sdre_gain_ws ws; /* scratch and warm-start memory, caller-owned (no heap) */
    const double x[SDRE_MODEL_N] = {0.1, 0.01, 1e6, 0.0, 2.0}; /* ydot, y, P_L, vedot, ve */
    double K[SDRE_MODEL_N];
    sdre_status st;

    printf("sdre %s\n", SDRE_VERSION_STRING);
    sdre_model_params_default(&model); /* the paper's identified rig */
    sdre_gain_ws_init(&ws);
    st = sdre_gain_hydraulic(&model, x, 1e6, 1.0, SDRE_METHOD_STRUCTURED, &ws, K);
    if (st != SDRE_OK) {
        printf("%s\n", sdre_status_name(st));
        return 1;
    }
    printf("K = [%.5g %.5g %.5g %.5g %.5g]\n", K[0], K[1], K[2], K[3], K[4]);
    return 0;
}
