/* Protocol files (host_sim/sdre_sim_protocol_io.h): a file with every keyword, comments, CRLF
 * and defaults read into the blocks written here by hand; every refusal names its line and its
 * field; the --protocol qualification form; files that cannot be read; the example files of
 * tests/data/protocols; a protocol as the reference of a SIL run (the controller's setpoint,
 * the metrics' target and the tick's block/cycle fields equal sdre_protocol_eval()). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "sdre_sim_protocol_io.h"
#include "sdre_sim_sil.h"

static sdre_protocol g_protocol; /* large: off the stack */

static void expect_refusal(const char *text, const char *want)
{
    char message[512];
    sdre_protocol before;
    memset(&g_protocol, 0x5a, sizeof g_protocol);
    memcpy(&before, &g_protocol, sizeof before);
    message[0] = '\0';
    if (sdre_sim_protocol_parse(text, "t", 0.0, &g_protocol, message, sizeof message)) {
        fail_msg("accepted: %s", text);
    }
    if (strstr(message, want) == NULL) {
        fail_msg("message '%s' lacks '%s'", message, want);
    }
    assert_memory_equal(&before, &g_protocol, sizeof before);
}

static void test_every_keyword(void **state)
{
    const char *text =
        "# comment line\r\n"
        "\n"
        "   sine amplitude_m=0.05 frequency_hz=0.5 cycles=3   # trailing comment\r\n"
        "sine\tamplitude_m=0.02 peak_velocity_m_s=0.1 cycles=0 ramp_cycles=2\n"
        "triangle amplitude_m=0.03 frequency_hz=0.25 turn_s=0.4 cycles=2\n"
        "hold duration_s=1.5\n"
        "move to_m=-0.05 velocity_m_s=0.1\n"
        "move velocity_m_s=0.2 ramp_s=0.1 to_m=0.01\n"
        "qualification D_m=0.04 T_s=1.5 cycles=11";
    char message[512];
    const sdre_protocol_block *b = g_protocol.block;
    (void)state;
    assert_true(sdre_sim_protocol_parse(text, "t", 0.0, &g_protocol, message, sizeof message));
    assert_int_equal(g_protocol.count, 6u + SDRE_PROTOCOL_QUALIFICATION_BLOCKS);
    assert_int_equal(b[0].kind, SDRE_PROTOCOL_SINE);
    assert_true(b[0].amplitude_m == 0.05 && b[0].frequency_hz == 0.5 &&
                b[0].peak_velocity_m_s == 0.0 && b[0].cycles == 3u && b[0].ramp_cycles == 1u);
    assert_true(b[1].amplitude_m == 0.02 && b[1].frequency_hz == 0.0 &&
                b[1].peak_velocity_m_s == 0.1 && b[1].cycles == 0u && b[1].ramp_cycles == 2u);
    assert_int_equal(b[2].kind, SDRE_PROTOCOL_TRIANGLE);
    assert_true(b[2].amplitude_m == 0.03 && b[2].frequency_hz == 0.25 &&
                b[2].transition_s == 0.4 && b[2].cycles == 2u && b[2].ramp_cycles == 1u);
    assert_int_equal(b[3].kind, SDRE_PROTOCOL_HOLD);
    assert_true(b[3].duration_s == 1.5);
    assert_int_equal(b[4].kind, SDRE_PROTOCOL_MOVE);
    assert_true(b[4].target_m == -0.05 && b[4].peak_velocity_m_s == 0.1 &&
                b[4].transition_s == SDRE_SIM_PROTOCOL_DEFAULT_RAMP_S);
    assert_true(b[5].target_m == 0.01 && b[5].peak_velocity_m_s == 0.2 &&
                b[5].transition_s == 0.1);
    /* the qualification line: 0.25 D first, 0.75 D last with its 11 cycles, 1/T_M */
    assert_int_equal(b[6].kind, SDRE_PROTOCOL_SINE);
    assert_true(fabs(b[6].amplitude_m - 0.01) < 1e-15);
    assert_true(fabs(b[6].frequency_hz - 1.0 / 1.5) < 1e-15);
    assert_int_equal(b[7].kind, SDRE_PROTOCOL_HOLD);
    assert_true(fabs(b[14].amplitude_m - 0.03) < 1e-15 && b[14].cycles == 11u);
}

static void test_refusals_name_line_and_field(void **state)
{
    static const struct {
        const char *text, *want;
    } cases[] = {
        {"sine amplitude_m=0.1 frequency_hz=1\n", "t:1: sine: field 'cycles': missing"},
        {"\n# c\nsine amplitude_m=abc frequency_hz=1 cycles=1",
         "t:3: sine: field 'amplitude_m': not a finite number (got 'abc')"},
        {"sine amplitude_m=-1 frequency_hz=1 cycles=1",
         "t:1: sine: field 'amplitude_m': must be > 0 (got '-1')"},
        {"sine amplitude_m=0.1 frequency_hz=inf cycles=1",
         "t:1: sine: field 'frequency_hz': not a finite number"},
        {"sine amplitude_m=0.1 frequency_hz=1 peak_velocity_m_s=0.1 cycles=1",
         "t:1: sine: field 'peak_velocity_m_s': give frequency_hz or peak_velocity_m_s, not both"},
        {"sine amplitude_m=0.1 cycles=1", "t:1: sine: field 'frequency_hz': missing"},
        {"sine amplitude_m=0.1 peak_velocity_m_s=0 cycles=1",
         "t:1: sine: field 'peak_velocity_m_s': must be > 0"},
        {"sine amplitude_m=0.1 frequency_hz=1 cycles=2.5",
         "t:1: sine: field 'cycles': must be a whole number 0..99998 (got '2.5')"},
        {"sine amplitude_m=0.1 frequency_hz=1 cycles=-1",
         "t:1: sine: field 'cycles': must be a whole number"},
        {"sine amplitude_m=0.1 frequency_hz=1 cycles=99999",
         "t:1: sine: field 'cycles': must be a whole number"},
        {"sine amplitude_m=0.1 frequency_hz=1 cycles=99998 ramp_cycles=2",
         "t:1: sine: field 'ramp_cycles': must be a whole number 1..1"},
        {"sine amplitude_m=0.1 frequency_hz=1 cycles=1 ramp_cycles=0",
         "t:1: sine: field 'ramp_cycles': must be a whole number 1.."},
        {"sine amplitude_m=0.1 frequency_hz=1 cycles=1 amp=1",
         "t:1: sine: field 'amp': unknown for this block"},
        {"hold duration_s=1 cycles=1", "t:1: hold: field 'cycles': unknown for this block"},
        {"sine amplitude_m=0.1 frequency_hz=1 cycles=1 cycles=2",
         "t:1: sine: field 'cycles': given twice"},
        {"hold duration_s=1\nsin amplitude_m=0.1", "t:2: unknown block 'sin'"},
        {"sine amplitude_m", "t:1: sine: 'amplitude_m' is not NAME=VALUE"},
        {"sine =0.1", "t:1: sine: '=0.1' is not NAME=VALUE"},
        {"sine amplitude_m=", "t:1: sine: 'amplitude_m=' is not NAME=VALUE"},
        {"amplitude_m=0.1 sine", "t:1: a line starts with a block keyword"},
        {"triangle amplitude_m=0.1 frequency_hz=1 cycles=1",
         "t:1: triangle: field 'turn_s': missing"},
        {"triangle amplitude_m=0.1 frequency_hz=1 cycles=1 turn_s=0.6",
         "t:1: triangle: field 'turn_s': longer than half the period"},
        {"triangle amplitude_m=0.1 frequency_hz=1 cycles=1 turn_s=0",
         "t:1: triangle: field 'turn_s': must be > 0"},
        {"hold duration_s=-1", "t:1: hold: field 'duration_s': must be >= 0"},
        {"hold", "t:1: hold: field 'duration_s': missing"},
        {"move to_m=0.1 velocity_m_s=0", "t:1: move: field 'velocity_m_s': must be > 0"},
        {"move to_m=nan velocity_m_s=0.1", "t:1: move: field 'to_m': not a finite number"},
        {"move to_m=0.1 velocity_m_s=0.1 ramp_s=0", "t:1: move: field 'ramp_s': must be > 0"},
        {"move velocity_m_s=0.1", "t:1: move: field 'to_m': missing"},
        {"qualification D_m=0 T_s=2", "t:1: qualification: field 'D_m': must be > 0"},
        {"qualification D_m=0.1", "t:1: qualification: field 'T_s': missing"},
        {"qualification D_m=0.1 T_s=2 cycles=9",
         "t:1: qualification: field 'cycles': must be a whole number 10..99998"},
        {"", "t: no blocks"},
        {"# only a comment\n\n", "t: no blocks"},
        {"hold duration_s=1e308\nhold duration_s=1e308",
         "t: the protocol's end time or extent overflows"},
        {"hold duration_s=1\nsine amplitude_m=1e300 peak_velocity_m_s=1e-300 cycles=1",
         "t:2: block refused by sdre_protocol_init()"},
        {"sine a=1 b=2 c=3 d=4 e=5 f=6 g=7 h=8 i=9", "t:1: sine: more than 8 fields"},
        {"sine aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa=1",
         "t:1: sine: field 'aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa' longer than 63 characters"},
        {"sineeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeeee",
         "t:1: a line starts with a block keyword"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        expect_refusal(cases[i].text, cases[i].want);
    }
}

static void test_limits(void **state)
{
    char *text = (char *)malloc(64u * 32u + 2048u);
    size_t i, n = 0;
    (void)state;
    assert_non_null(text);
    /* a line longer than the limit, on line 2 */
    n = (size_t)sprintf(text, "hold duration_s=1\nhold duration_s=1 ");
    memset(text + n, ' ', SDRE_SIM_PROTOCOL_LINE_MAX);
    text[n + SDRE_SIM_PROTOCOL_LINE_MAX] = '\0';
    expect_refusal(text, "t:2: line longer than 1024 characters");
    /* 64 blocks pass, the 65th is refused with its line */
    n = 0;
    for (i = 0; i < SDRE_PROTOCOL_MAX_BLOCKS; ++i) {
        n += (size_t)sprintf(text + n, "hold duration_s=0.1\n");
    }
    assert_true(sdre_sim_protocol_parse(text, "t", 0.0, &g_protocol, text + n + 1, 512u));
    (void)sprintf(text + n, "hold duration_s=0.1\n");
    expect_refusal(text, "t:65: more than 64 blocks");
    /* a qualification line that does not fit any more */
    n = 0;
    for (i = 0; i + SDRE_PROTOCOL_QUALIFICATION_BLOCKS <= SDRE_PROTOCOL_MAX_BLOCKS; ++i) {
        n += (size_t)sprintf(text + n, "hold duration_s=0.1\n");
    }
    (void)sprintf(text + n, "qualification D_m=0.1 T_s=2\n");
    expect_refusal(text, "t:57: more than 64 blocks");
    free(text);
}

static void test_spec(void **state)
{
    char message[512];
    (void)state;
    assert_true(sdre_sim_protocol_from_spec("qualification:D=0.1,T=2", 0.0, &g_protocol, message,
                                            sizeof message));
    assert_int_equal(g_protocol.count, SDRE_PROTOCOL_QUALIFICATION_BLOCKS);
    assert_int_equal(g_protocol.block[8].cycles, 10u);
    assert_true(fabs(g_protocol.block[6].amplitude_m - 0.1) < 1e-15);
    assert_true(sdre_sim_protocol_from_spec("qualification:T=3,N=12,D=0.05", 0.01, &g_protocol,
                                            message, sizeof message));
    assert_int_equal(g_protocol.block[8].cycles, 12u);
    assert_true(fabs(g_protocol.block[0].frequency_hz - 1.0 / 3.0) < 1e-15);
    assert_true(g_protocol.start_m[0] == 0.01);
    {
        static const struct {
            const char *spec, *want;
        } cases[] = {
            {"qualification:D=0.1", "missing T"},
            {"qualification:T=2", "missing D"},
            {"qualification:", "missing D"},
            {"qualification:D=0.1,T=2,X=3", "unknown parameter 'X=3'"},
            {"qualification:D=0.1,T=2,D=0.2", "repeated parameter 'D=0.2'"},
            {"qualification:D=0.1,T", "unknown parameter 'T'"},
            {"qualification:D=abc,T=2",
             "--protocol:1: qualification: field 'D_m': not a finite number"},
            {"qualification:D=0.1,T=2,N=3",
             "--protocol:1: qualification: field 'cycles': must be a whole number 10.."},
        };
        size_t i;
        for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
            message[0] = '\0';
            assert_false(sdre_sim_protocol_from_spec(cases[i].spec, 0.0, &g_protocol, message,
                                                     sizeof message));
            if (strstr(message, cases[i].want) == NULL) {
                fail_msg("%s: message '%s' lacks '%s'", cases[i].spec, message, cases[i].want);
            }
        }
    }
    {
        char spec[300];
        memset(spec, '1', sizeof spec - 1u);
        memcpy(spec, "qualification:D=", 16);
        spec[sizeof spec - 1u] = '\0';
        assert_false(sdre_sim_protocol_from_spec(spec, 0.0, &g_protocol, message, sizeof message));
        assert_non_null(strstr(message, "too long"));
    }
}

static void test_files(void **state)
{
    const char *path = "test_protocol_io.tmp";
    char message[512];
    FILE *f;
    size_t i;
    static const char *const examples[] = {"qualification.protocol", "mixed.protocol"};
    (void)state;
    assert_false(sdre_sim_protocol_load("no/such/file.protocol", 0.0, &g_protocol, message,
                                        sizeof message));
    assert_non_null(strstr(message, "cannot open no/such/file.protocol"));
    /* from_spec takes anything but the qualification form as a path */
    assert_false(sdre_sim_protocol_from_spec("no/such/file.protocol", 0.0, &g_protocol, message,
                                             sizeof message));
    assert_non_null(strstr(message, "cannot open"));
    f = fopen(path, "wb");
    assert_non_null(f);
    fputs("hold duration_s=1\n", f);
    fputc('\0', f);
    fclose(f);
    assert_false(sdre_sim_protocol_load(path, 0.0, &g_protocol, message, sizeof message));
    assert_non_null(strstr(message, "not a text file"));
    f = fopen(path, "wb");
    assert_non_null(f);
    for (i = 0; i <= SDRE_SIM_PROTOCOL_FILE_MAX / 16u; ++i) {
        fputs("# 16 characters\n", f);
    }
    fclose(f);
    assert_false(sdre_sim_protocol_load(path, 0.0, &g_protocol, message, sizeof message));
    assert_non_null(strstr(message, "larger than 1 MiB"));
    f = fopen(path, "wb");
    assert_non_null(f);
    fputs("hold duration_s=1\nmove to_m=0.1 velocity_m_s=0.1\n", f);
    fclose(f);
    assert_true(sdre_sim_protocol_load(path, 0.0, &g_protocol, message, sizeof message));
    assert_int_equal(g_protocol.count, 2u);
    remove(path);
    /* the examples of the documentation */
    for (i = 0; i < sizeof examples / sizeof examples[0]; ++i) {
        char full[1024];
        snprintf(full, sizeof full, "%s/%s", SDRE_PROTOCOL_DATA_DIR, examples[i]);
        if (!sdre_sim_protocol_load(full, 0.0, &g_protocol, message, sizeof message)) {
            fail_msg("%s", message);
        }
    }
    {
        char full[1024];
        snprintf(full, sizeof full, "%s/bad_field.protocol", SDRE_PROTOCOL_DATA_DIR);
        assert_false(sdre_sim_protocol_load(full, 0.0, &g_protocol, message, sizeof message));
        assert_non_null(strstr(message, "bad_field.protocol:4: sine: field 'amplitude_m': not a "
                                        "finite number (got '0,02')"));
    }
}

/* The SIL run with a protocol: every tick's fields against sdre_protocol_eval(). */
typedef struct tick_check {
    const sdre_protocol *protocol;
    unsigned ticks, full_ticks, blocks_seen;
    int32_t last_block;
} tick_check;

static void on_tick(void *user, const sdre_sim_tick *tick)
{
    tick_check *c = (tick_check *)user;
    sdre_flat_reference flat;
    sdre_protocol_where where;
    assert_int_equal(sdre_protocol_eval(c->protocol, tick->time_s, &flat, &where), SDRE_OK);
    assert_true(tick->setpoint.position_m == flat.y[0]);
    assert_true(tick->setpoint.velocity_m_s == flat.y[1]);
    assert_true(tick->demand.position_m == flat.y[0]);
    assert_true(tick->demand.crackle_m_s5 == flat.y[5]);
    assert_int_equal(tick->protocol_block, where.block);
    assert_int_equal(tick->protocol_cycle, where.cycle);
    assert_int_equal(tick->protocol_full_cycle, where.full_cycle);
    c->ticks++;
    c->full_ticks += tick->protocol_full_cycle ? 1u : 0u;
    if (tick->protocol_block != c->last_block) {
        c->blocks_seen++;
        c->last_block = tick->protocol_block;
    }
}

static void test_sil_run(void **state)
{
    static sdre_sim_sil_config cfg;
    static sdre_sim_sil work;
    sdre_sim_metrics m;
    char message[512];
    tick_check c = {NULL, 0u, 0u, 0u, -2};
    sdre_setpoint sp;
    size_t cursor = 0;
    (void)state;
    assert_true(sdre_sim_protocol_parse("sine amplitude_m=0.01 frequency_hz=2 cycles=2\n"
                                        "hold duration_s=0.25\n"
                                        "move to_m=0.02 velocity_m_s=0.05 ramp_s=0.25\n",
                                        "t", 0.0, &g_protocol, message, sizeof message));
    sdre_sim_sil_config_paper(&cfg);
    cfg.controller.mode = SDRE_MODE_TRACKING;
    cfg.rig.substeps = 10u;
    cfg.reference.protocol = &g_protocol;
    cfg.duration_s = g_protocol.start_s[g_protocol.count] + 0.25;
    cfg.metrics_start_s = 0.0;
    c.protocol = &g_protocol;
    assert_int_equal(sdre_sim_sil_run(&cfg, &work, on_tick, &c, &m), SDRE_SIM_SIL_COMPLETED);
    assert_int_equal(m.faults, 0u);
    assert_false(m.has_sine_fit);
    /* sine (2 ramp + 2 full cycles of 0.5 s), hold, move, after the end: four stretches */
    assert_int_equal(c.blocks_seen, 4u);
    assert_int_equal(c.full_ticks, 1000u);
    if (!(m.max_abs_error_m < 2e-4)) {
        fail_msg("max error %g m", m.max_abs_error_m);
    }
    /* a time the protocol refuses reaches the controller as NaN (a setpoint fault) */
    sdre_sim_reference_eval(&cfg.reference, (double)NAN, &cursor, &sp);
    assert_true(isnan(sp.position_m) && isnan(sp.crackle_m_s5));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_keyword),
        cmocka_unit_test(test_refusals_name_line_and_field),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_spec),
        cmocka_unit_test(test_files),
        cmocka_unit_test(test_sil_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
