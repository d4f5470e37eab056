/**
 * @file gain_rows.c
 * @brief The gain at every row of hydraulic_gains.csv, as `status,K1,...,K5` lines (%.17g, so
 *        every double reads back exactly). Built for the host and for each target, so their
 *        outputs can be compared with each other and with the 60-digit reference
 *        (sdre-check-gains reads this format).
 * Usage: sdre_target_gain_rows REFERENCE.csv OUTPUT.csv [structured|generic]
 */
#include <stdio.h>
#include <string.h>

#include "sdre.h"
#include "sdre_reference.h"

#define MAX_ROWS 8192

int main(int argc, char **argv)
{
    static sdre_reference_row rows[MAX_ROWS];
    static sdre_gain_ws ws;
    sdre_model_params params;
    sdre_gain_method method = SDRE_METHOD_STRUCTURED;
    char message[256];
    size_t count = 0u;
    size_t i;
    FILE *out;

    if (argc < 3 || argc > 4) {
        fprintf(stderr, "usage: %s REFERENCE.csv OUTPUT.csv [structured|generic]\n", argv[0]);
        return 2;
    }
    if (argc == 4) {
        if (strcmp(argv[3], "generic") == 0) {
            method = SDRE_METHOD_GENERIC;
        } else if (strcmp(argv[3], "structured") != 0) {
            fprintf(stderr, "unknown method '%s'\n", argv[3]);
            return 2;
        }
    }
    if (sdre_reference_read_hydraulic(argv[1], rows, MAX_ROWS, &count, message, sizeof message) !=
        SDRE_REFERENCE_READ_OK) {
        fprintf(stderr, "%s\n", message);
        return 2;
    }
    out = fopen(argv[2], "w");
    if (out == NULL) {
        fprintf(stderr, "cannot write %s\n", argv[2]);
        return 2;
    }
    sdre_model_params_default(&params);
    for (i = 0u; i < count; ++i) {
        double K[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 0.0};
        sdre_status status;
        /* Cold start per row: the rows are unrelated states. */
        sdre_gain_ws_init(&ws);
        status = sdre_gain_hydraulic(&params, rows[i].in.x, rows[i].in.q, rows[i].in.r, method,
                                     &ws, K);
        if (status == SDRE_OK) {
            fprintf(out, "ok,%.17g,%.17g,%.17g,%.17g,%.17g\n", K[0], K[1], K[2], K[3], K[4]);
        } else {
            fprintf(out, "%s\n", sdre_status_name(status));
        }
    }
    if (fclose(out) != 0) {
        fprintf(stderr, "write error on %s\n", argv[2]);
        return 2;
    }
    printf("%lu rows, method %s\n", (unsigned long)count,
           method == SDRE_METHOD_GENERIC ? "generic" : "structured");
    return 0;
}
