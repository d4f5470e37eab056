/**
 * @file main.c
 * @brief Cortex-M7 image: the target demo over semihosting, then the stack high-water mark.
 *        Exit status 0 only when every check of the demo passed.
 */
#include <stddef.h>

#include "semihosting.h"
#include "startup.h"
#include "target_demo.h"

static void emit_semihost(void *ctx, const char *line)
{
    (void)ctx;
    sdre_semihost_write0(line);
}

static void write_unsigned(size_t value)
{
    char text[24];
    size_t n = sizeof text - 1u;
    text[n] = '\0';
    do {
        text[--n] = (char)('0' + (int)(value % 10u));
        value /= 10u;
    } while (value != 0u && n > 0u);
    sdre_semihost_write0(&text[n]);
}

int sdre_m7_main(void)
{
    unsigned gain_failures;
    unsigned loop_failures;
    unsigned tracking_failures;

    sdre_semihost_write0("sdre cortex-m7 image: mps2-an500, double FPU (fpv5-d16)\n");
    gain_failures = sdre_demo_gain_rows(emit_semihost, NULL);
    loop_failures = sdre_demo_closed_loop(emit_semihost, NULL);
    tracking_failures = sdre_demo_tracking_loop(emit_semihost, NULL);
    sdre_semihost_write0("stack_high_water_bytes=");
    write_unsigned(sdre_m7_stack_high_water());
    sdre_semihost_write0(",stack_reserved_bytes=");
    write_unsigned(sdre_m7_stack_size());
    sdre_semihost_write0("\n");
    if (gain_failures != 0u || loop_failures != 0u || tracking_failures != 0u) {
        sdre_semihost_write0("RESULT FAIL\n");
        return 1;
    }
    sdre_semihost_write0("RESULT PASS\n");
    return 0;
}
