/* sdre-sil: the SDRE controller against the desktop plant, with the paper's metrics.
 * Options: sdre_sil_options.c (sdre-sil --help). Exit status: 0 run completed, 1 file or set-up
 * error, 2 usage error, 3 plant or controller went non-finite (sdre_sil_run_status). */
#include <stdio.h>

#include "sdre.h"
#include "sdre_sil_options.h"
#include "sdre_sil_run.h"

static void print_stdout(void *user, const char *text)
{
    (void)user;
    fputs(text, stdout);
}

int main(int argc, char **argv)
{
    static sdre_sil_options options;
    sdre_sil_result result;
    sdre_sil_hooks hooks = {NULL, NULL, print_stdout, NULL};
    char message[SDRE_SIL_MESSAGE_MAX];
    sdre_sil_option_status parsed;
    sdre_sil_run_status status;

    sdre_sil_options_default(&options);
    parsed = sdre_sil_options_parse_args(&options, argc, argv, message, sizeof(message));
    if (parsed != SDRE_SIL_OPTION_SET) {
        fprintf(stderr, "sdre-sil: %s\n", message);
        if (parsed == SDRE_SIL_OPTION_UNKNOWN) {
            sdre_sil_options_usage(stderr);
        }
        return (int)SDRE_SIL_RUN_BAD_OPTIONS;
    }
    if (options.help) {
        sdre_sil_options_usage(stdout);
        return (int)SDRE_SIL_RUN_COMPLETED;
    }
    if (options.version) {
        printf("sdre-sil %s\n", SDRE_VERSION_STRING);
        return (int)SDRE_SIL_RUN_COMPLETED;
    }
    status = sdre_sil_run(&options, &hooks, &result, message, sizeof(message));
    if (result.campaign.enabled) {
        /* a soak's memory: the peak resident set must not grow after the first third */
        fprintf(stderr, "sdre-sil: max RSS %ld KiB after 1/3 of the ticks, %ld KiB at the end\n",
                result.max_rss_third_kib, result.max_rss_end_kib);
    }
    if (status != SDRE_SIL_RUN_COMPLETED) {
        fprintf(stderr, "sdre-sil: %s\n", message);
    }
    return (int)status;
}
