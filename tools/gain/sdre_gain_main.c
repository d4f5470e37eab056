/**
 * @file sdre_gain_main.c
 * @brief sdre-gain: the core's SDRE gain for every row of a file, one output line per row.
 *
 *   sdre-gain --input FILE    hydraulic rows ydot,y,PL,vedot,ve,q,r[,...] -> status,K1,...,K5
 *   sdre-gain --generic FILE  generic cases `n A B Q r [| ...]`          -> status K1 ... Kn
 *
 * Exit status: 0 when the file was read (whatever the gain statuses), 2 for a usage error or a
 * file that cannot be read.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sdre.h"
#include "sdre_cli.h"
#include "sdre_csv.h"

#define EXIT_USAGE 2

typedef struct options {
    const char *input_path;   /* --input */
    const char *generic_path; /* --generic */
    sdre_gain_method method;
    bool method_given;
    unsigned long repeat;
    bool warm_start; /* --warm-start: one workspace carried from row to row */
    sdre_model_params params;
    bool version; /* --version */
} options;

static void print_usage(FILE *out)
{
    size_t i;
    fputs("Usage: sdre-gain (--input FILE | --generic FILE) [options]\n"
          "\n"
          "Computes the SDRE gain K (u = -K (x - x_d)) of every row of FILE.\n"
          "\n"
          "  --input FILE          hydraulic model rows: '#' comment lines, one header line, then\n"
          "                        ydot,y,PL,vedot,ve,q,r[,ignored...] (m/s, m, Pa, V/s, V, -, -);\n"
          "                        prints status,K1,K2,K3,K4,K5 per row (K empty unless ok);\n"
          "                        an unparsable row prints invalid_input,,,,, (blank lines are\n"
          "                        skipped)\n"
          "  --generic FILE        generic single-input cases 'n A(n*n) B(n) Q(n*n) r', row-major,\n"
          "                        text after '|' ignored; prints 'status K1 ... Kn' (only the\n"
          "                        status unless ok)\n"
          "  --method M            structured (default) or generic; for --input only\n"
          "                        (--generic always uses the generic route)\n"
          "  --repeat N            compute every row N times (N >= 1) before printing, for timing\n"
          "                        from outside; every computation starts from a freshly\n"
          "                        initialised workspace (cold start, no warm roots)\n"
          "  --warm-start          --input only: carry the workspace from row to row, so each\n"
          "                        gain starts from the previous row's roots (as the controller\n"
          "                        does tick to tick; for rows along a trajectory); not with\n"
          "                        --repeat\n"
          "  --model-param NAME=VALUE\n"
          "                        override a model parameter (repeatable), see below\n"
          "  --version             print 'sdre-gain VERSION' and exit\n"
          "  --help                this text\n"
          "\n"
          "Numbers are printed with 17 significant digits. Exit status: 0 when the file was read,\n"
          "whatever the statuses; 2 for a usage error or an unreadable file.\n"
          "\n"
          "Model parameters (defaults: the identified rig):\n",
          out);
    {
        sdre_model_params defaults;
        sdre_model_params_default(&defaults);
        for (i = 0u; i < sdre_model_param_count(); ++i) {
            const double *field = sdre_model_param_field(&defaults, i);
            fprintf(out, "  %-6s = %.17g\n", sdre_model_param_name(i),
                    field != NULL ? *field : 0.0);
        }
    }
}

static int usage_error(const char *message, const char *detail)
{
    fprintf(stderr, "sdre-gain: %s%s%s\n", message, detail != NULL ? ": " : "",
            detail != NULL ? detail : "");
    fputs("Try 'sdre-gain --help'.\n", stderr);
    return EXIT_USAGE;
}

static bool parse_repeat(const char *text, unsigned long *value)
{
    char *end = NULL;
    unsigned long v;
    if (text[0] < '0' || text[0] > '9') {
        return false;
    }
    errno = 0;
    v = strtoul(text, &end, 10);
    if (errno != 0 || end == text || *end != '\0' || v == 0ul) {
        return false;
    }
    *value = v;
    return true;
}

static int parse_model_param(const char *text, sdre_model_params *params)
{
    const sdre_cli_param_result r = sdre_cli_set_model_param(params, text);
    if (r != SDRE_CLI_PARAM_SET) {
        char message[64];
        snprintf(message, sizeof message, "--model-param: %s", sdre_cli_param_message(r));
        return usage_error(message, text);
    }
    return 0;
}

static int parse_options(int argc, char **argv, options *opt, bool *help)
{
    int i;
    opt->input_path = NULL;
    opt->generic_path = NULL;
    opt->method = SDRE_METHOD_STRUCTURED;
    opt->method_given = false;
    opt->repeat = 1ul;
    opt->warm_start = false;
    sdre_model_params_default(&opt->params);
    opt->version = false;
    *help = false;

    for (i = 1; i < argc; ++i) {
        const char *arg = argv[i];
        const char *value = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            *help = true;
            return 0;
        }
        if (strcmp(arg, "--version") == 0) {
            opt->version = true;
            return 0;
        }
        if (strcmp(arg, "--warm-start") == 0) {
            opt->warm_start = true;
            continue;
        }
        if (strcmp(arg, "--input") != 0 && strcmp(arg, "--generic") != 0 &&
            strcmp(arg, "--method") != 0 && strcmp(arg, "--repeat") != 0 &&
            strcmp(arg, "--model-param") != 0) {
            return usage_error("unknown option", arg);
        }
        if (value == NULL) {
            return usage_error("option needs a value", arg);
        }
        ++i;
        if (strcmp(arg, "--input") == 0) {
            if (opt->input_path != NULL) {
                return usage_error("--input given twice", NULL);
            }
            opt->input_path = value;
        } else if (strcmp(arg, "--generic") == 0) {
            if (opt->generic_path != NULL) {
                return usage_error("--generic given twice", NULL);
            }
            opt->generic_path = value;
        } else if (strcmp(arg, "--method") == 0) {
            if (strcmp(value, "structured") == 0) {
                opt->method = SDRE_METHOD_STRUCTURED;
            } else if (strcmp(value, "generic") == 0) {
                opt->method = SDRE_METHOD_GENERIC;
            } else {
                return usage_error("--method must be structured or generic", value);
            }
            opt->method_given = true;
        } else if (strcmp(arg, "--repeat") == 0) {
            if (!parse_repeat(value, &opt->repeat)) {
                return usage_error("--repeat expects a positive integer", value);
            }
        } else {
            int rc = parse_model_param(value, &opt->params);
            if (rc != 0) {
                return rc;
            }
        }
    }
    if ((opt->input_path == NULL) == (opt->generic_path == NULL)) {
        return usage_error("give exactly one of --input FILE and --generic FILE", NULL);
    }
    if (opt->generic_path != NULL && opt->method_given && opt->method != SDRE_METHOD_GENERIC) {
        return usage_error("--generic cases always use the generic method", NULL);
    }
    if (opt->warm_start && (opt->generic_path != NULL || opt->repeat != 1ul)) {
        return usage_error("--warm-start goes with --input and without --repeat", NULL);
    }
    if (sdre_model_params_check(&opt->params) != SDRE_OK) {
        return usage_error("--model-param: the parameter set is not physically meaningful",
                           NULL);
    }
    return 0;
}

/* One workspace, re-initialised before every computation (each gain a cold start) unless
 * --warm-start carries it from row to row. */
static sdre_gain_ws g_hydraulic_ws;
static sdre_generic_ws g_generic_ws;

static int run_hydraulic(const options *opt, FILE *in)
{
    static char line[SDRE_CSV_LINE_MAX];
    char *fields[SDRE_CSV_MAX_FIELDS];
    bool header_seen = false;
    sdre_gain_ws_init(&g_hydraulic_ws);
    for (;;) {
        sdre_csv_line_kind kind = sdre_csv_read_line(in, line, sizeof line);
        sdre_csv_hydraulic_row row;
        bool parsed = false;
        if (kind == SDRE_CSV_LINE_EOF) {
            return 0;
        }
        if (kind == SDRE_CSV_LINE_ERROR) {
            fprintf(stderr, "sdre-gain: read error on %s\n", opt->input_path);
            return EXIT_USAGE;
        }
        if (kind == SDRE_CSV_LINE_OK) {
            if (sdre_csv_is_skippable(line)) {
                continue;
            }
            if (!header_seen) {
                header_seen = true;
                continue;
            }
            {
                size_t count = sdre_csv_split(line, fields, SDRE_CSV_MAX_FIELDS);
                if (count > SDRE_CSV_MAX_FIELDS) {
                    count = SDRE_CSV_MAX_FIELDS;
                }
                parsed = sdre_csv_parse_hydraulic(fields, count, &row);
            }
        } else if (!header_seen) {
            /* an overlong first line is the header */
            header_seen = true;
            continue;
        }
        if (!parsed) {
            puts("invalid_input,,,,,");
            continue;
        }
        {
            double K[SDRE_MODEL_N] = {0.0, 0.0, 0.0, 0.0, 0.0};
            sdre_status status = SDRE_INVALID_INPUT;
            unsigned long k;
            for (k = 0ul; k < opt->repeat; ++k) {
                if (!opt->warm_start) {
                    sdre_gain_ws_init(&g_hydraulic_ws);
                }
                status = sdre_gain_hydraulic(&opt->params, row.x, row.q, row.r, opt->method,
                                             &g_hydraulic_ws, K);
            }
            if (status == SDRE_OK) {
                printf("ok,%.17g,%.17g,%.17g,%.17g,%.17g\n", K[0], K[1], K[2], K[3], K[4]);
            } else {
                printf("%s,,,,,\n", sdre_status_name(status));
            }
        }
    }
}

static int run_generic(const options *opt, FILE *in)
{
    static char line[SDRE_CSV_LINE_MAX];
    static sdre_csv_generic_case c;
    for (;;) {
        sdre_csv_line_kind kind = sdre_csv_read_line(in, line, sizeof line);
        bool parsed = false;
        if (kind == SDRE_CSV_LINE_EOF) {
            return 0;
        }
        if (kind == SDRE_CSV_LINE_ERROR) {
            fprintf(stderr, "sdre-gain: read error on %s\n", opt->generic_path);
            return EXIT_USAGE;
        }
        if (kind == SDRE_CSV_LINE_OK) {
            if (sdre_csv_is_skippable(line)) {
                continue;
            }
            parsed = sdre_csv_parse_generic(line, &c, NULL);
        }
        if (!parsed || c.n > SDRE_MAX_N) {
            puts(sdre_status_name(SDRE_INVALID_INPUT));
            continue;
        }
        {
            double K[SDRE_MAX_N];
            sdre_status status = SDRE_INVALID_INPUT;
            unsigned long k;
            size_t i;
            for (k = 0ul; k < opt->repeat; ++k) {
                memset(&g_generic_ws, 0, sizeof g_generic_ws);
                status = sdre_gain_generic(c.n, c.A, c.B, c.Q, c.r, &g_generic_ws, K);
            }
            fputs(sdre_status_name(status), stdout);
            if (status == SDRE_OK) {
                for (i = 0u; i < c.n; ++i) {
                    printf(" %.17g", K[i]);
                }
            }
            putchar('\n');
        }
    }
}

int main(int argc, char **argv)
{
    options opt;
    bool help = false;
    FILE *in;
    const char *path;
    int rc = parse_options(argc, argv, &opt, &help);
    if (rc != 0) {
        return rc;
    }
    if (help) {
        print_usage(stdout);
        return 0;
    }
    if (opt.version) {
        printf("sdre-gain %s\n", SDRE_VERSION_STRING);
        return 0;
    }
    path = (opt.input_path != NULL) ? opt.input_path : opt.generic_path;
    in = fopen(path, "r");
    if (in == NULL) {
        fprintf(stderr, "sdre-gain: cannot open %s: %s\n", path, strerror(errno));
        return EXIT_USAGE;
    }
    rc = (opt.input_path != NULL) ? run_hydraulic(&opt, in) : run_generic(&opt, in);
    fclose(in);
    if (fflush(stdout) != 0) {
        fputs("sdre-gain: cannot write the output\n", stderr);
        return EXIT_USAGE;
    }
    return rc;
}
