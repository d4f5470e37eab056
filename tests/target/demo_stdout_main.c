/**
 * @file demo_stdout_main.c
 * @brief The Cortex-M7 image's computation (firmware/ports/cortex_m7/target_demo.c) on a
 *        system with a C library: the host reference for the image's output, and the same
 *        run on the PowerPC under qemu-ppc. Prints what the image prints over semihosting.
 */
#include <stdio.h>

#include "target_demo.h"

static void emit_stdout(void *ctx, const char *line)
{
    (void)ctx;
    fputs(line, stdout);
}

int main(void)
{
    unsigned failures = sdre_demo_gain_rows(emit_stdout, NULL);
    failures += sdre_demo_closed_loop(emit_stdout, NULL);
    failures += sdre_demo_tracking_loop(emit_stdout, NULL);
    puts(failures == 0u ? "RESULT PASS" : "RESULT FAIL");
    return failures == 0u ? 0 : 1;
}
