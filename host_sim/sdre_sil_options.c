/* The option table of sdre-sil, its setters, the command-line loop and the usage text. */
#include "sdre_sil_options.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sdre.h"
#include "sdre_cli.h"

static bool parse_double(const char *s, double *out)
{
    char *end = NULL;
    double v;
    if (s == NULL || *s == '\0') {
        return false;
    }
    errno = 0;
    v = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !isfinite(v)) {
        return false;
    }
    *out = v;
    return true;
}

static bool parse_u64(const char *s, unsigned long long *out)
{
    char *end = NULL;
    unsigned long long v;
    if (s == NULL || *s == '\0' || *s == '-') {
        return false;
    }
    errno = 0;
    v = strtoull(s, &end, 0);
    if (errno != 0 || end == s || *end != '\0') {
        return false;
    }
    *out = v;
    return true;
}

static bool copy_path(char *dst, const char *src)
{
    const size_t len = strlen(src);
    if (len >= SDRE_SIL_PATH_MAX) {
        return false;
    }
    memcpy(dst, src, len + 1u);
    return true;
}

/* Setters: each checks one option's value and writes it into the options. */

#define REFUSE(...)                                      \
    do {                                                 \
        snprintf(message, message_len, __VA_ARGS__);     \
        return SDRE_SIL_OPTION_BAD_VALUE;                \
    } while (0)

/* The identification scenario's position weight: a quarter of the paper's q (half its position
 * gain), so that a rig whose parameters are 30 % off the model stays well damped while the
 * profile excites it (docs/identification.md). */
#define SIL_IDENTIFICATION_Q 2.5e5

static sdre_sil_option_status set_scenario(sdre_sil_options *o, const char *v, char *message,
                                           size_t message_len)
{
    if (strcmp(v, "identification") == 0) {
        o->sil.identification = true;
        sdre_excitation_config_default(&o->sil.excitation);
        o->sil.controller.q = SIL_IDENTIFICATION_Q;
        return SDRE_SIL_OPTION_SET;
    }
    if (strcmp(v, "paper-sine") != 0) {
        REFUSE("unknown scenario '%s' (known: paper-sine, identification)", v);
    }
    o->sil.identification = false;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_amplitude(sdre_sil_options *o, const char *v, char *message,
                                            size_t message_len)
{
    double a;
    if (!parse_double(v, &a) || a < 0.0) {
        REFUSE("bad amplitude '%s'", v);
    }
    o->sil.reference.sine.amplitude_m = a;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_frequency(sdre_sil_options *o, const char *v, char *message,
                                            size_t message_len)
{
    double f;
    if (!parse_double(v, &f) || !(f > 0.0)) {
        REFUSE("bad frequency '%s'", v);
    }
    o->sil.reference.sine.frequency_hz = f;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_duration(sdre_sil_options *o, const char *v, char *message,
                                           size_t message_len)
{
    double d;
    if (!parse_double(v, &d) || !(d > 0.0) || d > 1e5) {
        REFUSE("bad duration '%s'", v);
    }
    o->duration_s = d;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_trajectory(sdre_sil_options *o, const char *v, char *message,
                                             size_t message_len)
{
    if (!copy_path(o->trajectory_path, v)) {
        REFUSE("trajectory path longer than %u characters", SDRE_SIL_PATH_MAX - 1u);
    }
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_protocol(sdre_sil_options *o, const char *v, char *message,
                                           size_t message_len)
{
    /* read and checked by sdre_sil_run(), which names the line and field of a bad file */
    if (!copy_path(o->protocol_spec, v)) {
        REFUSE("protocol longer than %u characters", SDRE_SIL_PATH_MAX - 1u);
    }
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_trajectory_bandwidth(sdre_sil_options *o, const char *v,
                                                       char *message, size_t message_len)
{
    /* the range the smoother accepts depends on the file's sample period: sdre_sil_run() */
    double hz;
    if (!parse_double(v, &hz) || !(hz > 0.0)) {
        REFUSE("bad trajectory bandwidth '%s' (HZ > 0)", v);
    }
    o->trajectory_bandwidth_hz = hz;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_speed_shaping(sdre_sil_options *o, const char *v,
                                                char *message, size_t message_len)
{
    double volts;
    if (!parse_double(v, &volts) || !(volts >= 0.0)) {
        REFUSE("bad speed-shaping command '%s' (V >= 0, 0 for off)", v);
    }
    o->speed_shaping_command_V = volts;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_speed_shaping_lead(sdre_sil_options *o, const char *v,
                                                     char *message, size_t message_len)
{
    double share;
    if (!parse_double(v, &share) || !(share >= 0.0 && share <= 1.0)) {
        REFUSE("bad speed-shaping lead share '%s' (0 to 1)", v);
    }
    o->speed_shaping_lead_share = share;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_controller(sdre_sil_options *o, const char *v, char *message,
                                             size_t message_len)
{
    if (strcmp(v, "paper") == 0) {
        o->sil.controller.mode = SDRE_MODE_PAPER;
    } else if (strcmp(v, "tracking") == 0) {
        o->sil.controller.mode = SDRE_MODE_TRACKING;
    } else {
        REFUSE("unknown controller '%s' (known: paper, tracking)", v);
    }
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_q(sdre_sil_options *o, const char *v, char *message,
                                    size_t message_len)
{
    double q;
    if (!parse_double(v, &q) || q < 0.0) {
        REFUSE("bad q '%s'", v);
    }
    o->sil.controller.q = q;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_r(sdre_sil_options *o, const char *v, char *message,
                                    size_t message_len)
{
    double r;
    if (!parse_double(v, &r) || !(r > 0.0)) {
        REFUSE("bad r '%s'", v);
    }
    o->sil.controller.r = r;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_position_filter(sdre_sil_options *o, const char *v,
                                                  char *message, size_t message_len)
{
    /* the filter is discretised for the tick: below its Nyquist limit (500 Hz at 1 ms) */
    const double nyquist_hz = 0.5 / o->sil.controller.tick_s;
    double hz;
    if (!parse_double(v, &hz) || !(hz > 0.0) || !(hz < nyquist_hz)) {
        REFUSE("bad position filter bandwidth '%s' (0 < HZ < %g)", v, nyquist_hz);
    }
    o->sil.controller.position_filter_hz = hz;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_deadband(sdre_sil_options *o, const char *v, char *message,
                                           size_t message_len)
{
    double c;
    if (!parse_double(v, &c) || c < 0.0 || c > 1.0) {
        REFUSE("bad dead-band compensation '%s' (0..1)", v);
    }
    o->sil.controller.deadband_compensation = c;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_param(sdre_model_params *p, const char *what, const char *v,
                                        char *message, size_t message_len)
{
    const sdre_cli_param_result r = sdre_cli_set_model_param(p, v);
    if (r == SDRE_CLI_PARAM_SET) {
        return SDRE_SIL_OPTION_SET;
    }
    snprintf(message, message_len, "bad %s parameter '%s'", what, v);
    return r == SDRE_CLI_PARAM_UNKNOWN_NAME ? SDRE_SIL_OPTION_UNKNOWN_PARAMETER
                                            : SDRE_SIL_OPTION_BAD_VALUE;
}

static sdre_sil_option_status set_plant_param(sdre_sil_options *o, const char *v, char *message,
                                              size_t message_len)
{
    return set_param(&o->sil.rig.plant.model, "plant", v, message, message_len);
}

static sdre_sil_option_status set_model_param(sdre_sil_options *o, const char *v, char *message,
                                              size_t message_len)
{
    return set_param(&o->sil.controller.model, "model", v, message, message_len);
}

/* NAME=VALUE lines (sdre-identify's output; blank lines and '#' comments skipped) into the
 * controller's model; the first bad line is named. */
static sdre_sil_option_status set_model_params_file(sdre_sil_options *o, const char *v,
                                                    char *message, size_t message_len)
{
    char line[256];
    size_t lineno = 0u;
    sdre_model_params model = o->sil.controller.model;
    FILE *f = fopen(v, "r");
    if (f == NULL) {
        REFUSE("cannot open %s: %s", v, strerror(errno));
    }
    while (fgets(line, sizeof line, f) != NULL) {
        char *p = line;
        size_t len;
        ++lineno;
        while (*p == ' ' || *p == '\t') ++p;
        len = strlen(p);
        while (len > 0u && (p[len - 1u] == '\n' || p[len - 1u] == '\r' || p[len - 1u] == ' ')) {
            p[--len] = '\0';
        }
        if (*p == '\0' || *p == '#') {
            continue;
        }
        if (sdre_cli_set_model_param(&model, p) != SDRE_CLI_PARAM_SET) {
            fclose(f);
            REFUSE("%s:%zu: bad model parameter '%s'", v, lineno, p);
        }
    }
    fclose(f);
    o->sil.controller.model = model;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_plant_flow(sdre_sil_options *o, const char *v, char *message,
                                             size_t message_len)
{
    if (strcmp(v, "orifice") == 0) {
        o->sil.rig.plant.flow_law = SDRE_SIM_FLOW_ORIFICE;
    } else if (strcmp(v, "symmetric") == 0) {
        o->sil.rig.plant.flow_law = SDRE_SIM_FLOW_SYMMETRIC;
    } else {
        REFUSE("bad plant flow '%s' (orifice|symmetric)", v);
    }
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_specimen(sdre_sil_options *o, const char *v, char *message,
                                           size_t message_len)
{
    if (!sdre_sim_specimen_kind_parse(v, &o->sil.rig.plant.specimen.kind)) {
        REFUSE("unknown specimen '%s' (lrb|fps|linear|none)", v);
    }
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_specimen_param(sdre_sil_options *o, const char *v,
                                                 char *message, size_t message_len)
{
    const sdre_sim_specimen_kind kind = o->sil.rig.plant.specimen.kind;
    switch (sdre_sim_specimen_set_param(&o->sil.rig.plant.specimen, v)) {
    case SDRE_SIM_SPECIMEN_PARAM_SET:
        return SDRE_SIL_OPTION_SET;
    case SDRE_SIM_SPECIMEN_PARAM_UNKNOWN_NAME:
        snprintf(message, message_len, "unknown specimen parameter '%s' (names: --help)", v);
        return SDRE_SIL_OPTION_UNKNOWN_PARAMETER;
    case SDRE_SIM_SPECIMEN_PARAM_WRONG_KIND:
        REFUSE("specimen parameter '%s' is not one of --specimen %s (give --specimen first)", v,
               sdre_sim_specimen_kind_name(kind));
    case SDRE_SIM_SPECIMEN_PARAM_BAD_VALUE:
    default:
        REFUSE("bad specimen parameter value '%s' (ranges: --help)", v);
    }
}

static sdre_sil_option_status set_substeps(sdre_sil_options *o, const char *v, char *message,
                                           size_t message_len)
{
    unsigned long long n;
    if (!parse_u64(v, &n) || n == 0u || n > 10000u) {
        REFUSE("bad substeps '%s' (1..10000)", v);
    }
    o->sil.rig.substeps = (unsigned)n;
    return SDRE_SIL_OPTION_SET;
}

/* "on" or "off" into *out; false (and *out untouched) for anything else. */
static bool parse_on_off(const char *v, bool *out)
{
    if (strcmp(v, "on") == 0 || strcmp(v, "off") == 0) {
        *out = v[1] == 'n';
        return true;
    }
    return false;
}

static sdre_sil_option_status set_noise(sdre_sil_options *o, const char *v, char *message,
                                        size_t message_len)
{
    if (!parse_on_off(v, &o->sil.rig.noise)) {
        REFUSE("--noise takes on or off");
    }
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_force_observer(sdre_sil_options *o, const char *v,
                                                 char *message, size_t message_len)
{
    if (!parse_on_off(v, &o->sil.controller.force_observer)) {
        REFUSE("--force-observer takes on or off");
    }
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_seed(sdre_sil_options *o, const char *v, char *message,
                                       size_t message_len)
{
    unsigned long long seed;
    if (!parse_u64(v, &seed)) {
        REFUSE("bad seed '%s'", v);
    }
    o->sil.rig.seed = (uint64_t)seed;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_log(sdre_sil_options *o, const char *v, char *message,
                                      size_t message_len)
{
    if (!copy_path(o->log_path, v)) {
        REFUSE("log path longer than %u characters", SDRE_SIL_PATH_MAX - 1u);
    }
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_metrics(sdre_sil_options *o, const char *v, char *message,
                                          size_t message_len)
{
    if (!copy_path(o->metrics_path, v)) {
        REFUSE("metrics path longer than %u characters", SDRE_SIL_PATH_MAX - 1u);
    }
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_cycles_csv(sdre_sil_options *o, const char *v, char *message,
                                             size_t message_len)
{
    if (!copy_path(o->cycles_csv_path, v)) {
        REFUSE("cycles CSV path longer than %u characters", SDRE_SIL_PATH_MAX - 1u);
    }
    return SDRE_SIL_OPTION_SET;
}

/* CH:KIND:START[:END[:VALUE]] into the rig's fault schedule. */
static bool parse_fault(sdre_sim_rig_config *rig, const char *arg)
{
    static const char *const channels[] = {"position", "pressure_a", "pressure_b", "spool",
                                           "read",     "write",      "valve",      "setpoint",
                                           "clock"};
    static const char *const kinds[] = {"none",   "stuck",   "nan",  "fixed",
                                        "offset", "dropout", "drift"};
    const size_t nchannels = sizeof(channels) / sizeof(channels[0]);
    const size_t nkinds = sizeof(kinds) / sizeof(kinds[0]);
    char buf[256];
    char *field[5] = {NULL, NULL, NULL, NULL, NULL};
    size_t nfield = 0, i;
    char *p;
    sdre_sim_fault f;
    sdre_sim_fault *slot = NULL;
    if (strlen(arg) >= sizeof(buf)) {
        return false;
    }
    strcpy(buf, arg);
    p = buf;
    while (nfield < 5u) {
        char *colon = strchr(p, ':');
        field[nfield++] = p;
        if (colon == NULL) {
            break;
        }
        *colon = '\0';
        p = colon + 1;
    }
    if (nfield < 3u || strchr(p, ':') != NULL) {
        return false;
    }
    for (i = 0; i < nchannels; ++i) {
        if (strcmp(field[0], channels[i]) == 0) {
            sdre_sim_fault *const slots[] = {&rig->fault[0],    &rig->fault[1],
                                             &rig->fault[2],    &rig->fault[3],
                                             &rig->read_fault,  &rig->write_fault,
                                             &rig->valve_fault, &rig->setpoint_fault,
                                             &rig->clock_fault};
            slot = slots[i];
        }
    }
    if (slot == NULL) {
        return false;
    }
    f.kind = SDRE_SIM_FAULT_NONE;
    for (i = 1; i < nkinds; ++i) {
        if (strcmp(field[1], kinds[i]) == 0) {
            f.kind = (sdre_sim_fault_kind)i;
        }
    }
    f.end_s = (double)INFINITY;
    f.value_V = 0.0;
    if (f.kind == SDRE_SIM_FAULT_NONE || !parse_double(field[2], &f.start_s) ||
        (nfield > 3u && !parse_double(field[3], &f.end_s)) ||
        (nfield > 4u && !parse_double(field[4], &f.value_V))) {
        return false;
    }
    *slot = f;
    return true;
}

static sdre_sil_option_status set_fault(sdre_sil_options *o, const char *v, char *message,
                                        size_t message_len)
{
    if (!parse_fault(&o->sil.rig, v)) {
        REFUSE("bad fault '%s' (CH:KIND:START[:END[:VALUE]])", v);
    }
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_fault_campaign(sdre_sil_options *o, const char *v,
                                                 char *message, size_t message_len)
{
    unsigned long long seed;
    if (!parse_u64(v, &seed)) {
        REFUSE("bad fault campaign seed '%s'", v);
    }
    o->sil.fault_campaign = true;
    o->sil.fault_campaign_seed = (uint64_t)seed;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_frozen_ticks(sdre_sil_options *o, const char *v, char *message,
                                               size_t message_len)
{
    unsigned long long n;
    if (!parse_u64(v, &n) || n > 1000000u) {
        REFUSE("bad frozen ticks '%s' (0..1000000)", v);
    }
    o->sil.controller.frozen_ticks = (uint32_t)n;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_estop(sdre_sil_options *o, const char *v, char *message,
                                        size_t message_len)
{
    char buf[128];
    char *colon;
    o->sil.rig.estop.kind = SDRE_SIM_FAULT_FIXED;
    o->sil.rig.estop.end_s = (double)INFINITY;
    if (strlen(v) >= sizeof(buf)) {
        REFUSE("bad E-stop time '%s'", v);
    }
    strcpy(buf, v);
    colon = strchr(buf, ':');
    if (colon != NULL) {
        *colon = '\0';
    }
    if (!parse_double(buf, &o->sil.rig.estop.start_s) ||
        (colon != NULL && !parse_double(colon + 1, &o->sil.rig.estop.end_s))) {
        REFUSE("bad E-stop time '%s' (START[:END])", v);
    }
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_quiet(sdre_sil_options *o, const char *v, char *message,
                                        size_t message_len)
{
    (void)v;
    (void)message;
    (void)message_len;
    o->quiet = true;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_help(sdre_sil_options *o, const char *v, char *message,
                                       size_t message_len)
{
    (void)v;
    (void)message;
    (void)message_len;
    o->help = true;
    return SDRE_SIL_OPTION_SET;
}

static sdre_sil_option_status set_version(sdre_sil_options *o, const char *v, char *message,
                                          size_t message_len)
{
    (void)v;
    (void)message;
    (void)message_len;
    o->version = true;
    return SDRE_SIL_OPTION_SET;
}

#undef REFUSE

#define SIL_STRINGIFY_(x) #x
#define SIL_STRINGIFY(x) SIL_STRINGIFY_(x) /* a macro's value as text, for the help */

/* The table, in the order of the usage text. */
static const sdre_sil_option option_table[] = {
    {"scenario", SDRE_SIL_ARG_TEXT, "paper-sine|identification", false,
     "sine reference (default: 0.04 m, 1 Hz); identification:\n"
     "the commissioning profile (docs/identification.md)\n"
     "at q = 2.5e5",
     set_scenario},
    {"amplitude", SDRE_SIL_ARG_NUMBER, "M", false, "sine amplitude (m)", set_amplitude},
    {"frequency", SDRE_SIL_ARG_NUMBER, "HZ", false, "sine frequency (Hz)", set_frequency},
    {"duration", SDRE_SIL_ARG_NUMBER, "S", false,
     "simulated time (s); default 5 (at least 5 periods),\nor the file's end", set_duration},
    {"trajectory", SDRE_SIL_ARG_TEXT, "FILE", false,
     "CSV 'time_s,position_m' with a header line; paper:\n"
     "linearly interpolated, velocity from the slope;\n"
     "tracking: uniformly sampled, through the firmware's\n"
     "smoother (five derivatives); metrics against the\n"
     "linear interpolation in both",
     set_trajectory},
    {"protocol", SDRE_SIL_ARG_TEXT, "FILE|qualification:D=M,T=S[,N=C]", false,
     "test protocol: a file of blocks (docs/protocols.md) or\n"
     "the isolator qualification sequence (D in m, T_M in\n"
     "s, N cycles at 0.75 D, default 10); the reference of\n"
     "controller and metrics; default duration its end + 1 s",
     set_protocol},
    {"trajectory-bandwidth", SDRE_SIL_ARG_NUMBER, "HZ", false,
     "tracking: the smoother's bandwidth (Hz, default " SIL_STRINGIFY(
         SDRE_SIL_TRAJECTORY_BANDWIDTH_HZ) ";\n"
     "the file's sample period bounds it)",
     set_trajectory_bandwidth},
    {"speed-shaping", SDRE_SIL_ARG_NUMBER, "V", false,
     "tracking, trajectory file: reshape the table to the\n"
     "model's cruising speed at a command of V volts,\n"
     "spreading each shortfall before and after it\n"
     "(default: the DAC's limit, 10 V; 0: off; docs/tracking.md)",
     set_speed_shaping},
    {"speed-shaping-lead", SDRE_SIL_ARG_NUMBER, "S", false,
     "the share of each shortfall the shaped table leads\n"
     "by before its stretch, the rest lagged after it (0 to 1;\n"
     "default " SIL_STRINGIFY(SDRE_TRAJECTORY_SHAPING_LEAD_SHARE) ": the piston lags at the valve's limit)",
     set_speed_shaping_lead},
    {"controller", SDRE_SIL_ARG_TEXT, "MODE", false,
     "paper (default): the paper's SDRE law; tracking: model-\n"
     "inverse reference and feed-forward (docs/tracking.md)",
     set_controller},
    {"q", SDRE_SIL_ARG_NUMBER, "Q", false, "position weight, >= 0 (default: the controller's)",
     set_q},
    {"r", SDRE_SIL_ARG_NUMBER, "R", false, "input weight, > 0 (default: the controller's)",
     set_r},
    {"position-filter-hz", SDRE_SIL_ARG_NUMBER, "HZ", false,
     "bandwidth of the position state-variable filter (Hz),\n"
     "0 < HZ < 500 (default: the controller's default)",
     set_position_filter},
    {"deadband-compensation", SDRE_SIL_ARG_NUMBER, "C", false,
     "fraction 0..1 of the model's dead band added to the\n"
     "command (default 0: the paper's law)",
     set_deadband},
    {"plant-param", SDRE_SIL_ARG_NAME_VALUE, "NAME=VALUE", true,
     "plant parameter (repeatable)", set_plant_param},
    {"model-param", SDRE_SIL_ARG_NAME_VALUE, "NAME=VALUE", true,
     "controller model parameter (repeatable)", set_model_param},
    {"model-params", SDRE_SIL_ARG_TEXT, "FILE", false,
     "controller model parameters from NAME=VALUE lines\n"
     "(sdre-identify's output; '#' comments)",
     set_model_params_file},
    {"plant-flow", SDRE_SIL_ARG_TEXT, "orifice|symmetric", false,
     "load-flow law of the plant (default orifice)", set_plant_flow},
    {"specimen", SDRE_SIL_ARG_TEXT, "lrb|fps|linear|none", false,
     "an isolator: a force the model does not\n"
     "know (lead-rubber bearing, friction pendulum,\n"
     "spring-damper; default none)",
     set_specimen},
    {"specimen-param", SDRE_SIL_ARG_NAME_VALUE, "NAME=VALUE", true,
     "parameter of the --specimen given before it\n(repeatable; names and ranges below)",
     set_specimen_param},
    {"substeps", SDRE_SIL_ARG_COUNT, "N", false, "RK4 sub-steps per 1 ms tick (default 10)",
     set_substeps},
    {"noise", SDRE_SIL_ARG_ON_OFF, "on|off", false, "sensor noise (default on)", set_noise},
    {"force-observer", SDRE_SIL_ARG_ON_OFF, "on|off", false,
     "tracking: the specimen force estimated from the\n"
     "pressures enters the inverse (default on)",
     set_force_observer},
    {"seed", SDRE_SIL_ARG_COUNT, "N", false, "noise seed (default 1)", set_seed},
    {"log", SDRE_SIL_ARG_TEXT, "FILE.csv", false,
     "every tick: reference, measured, estimated and true\n"
     "states, command, gain, statuses",
     set_log},
    {"metrics", SDRE_SIL_ARG_TEXT, "FILE.json", false,
     "metrics over the window after the first period\n"
     "(after the first second for a trajectory file)",
     set_metrics},
    {"cycles-csv", SDRE_SIL_ARG_TEXT, "FILE.csv", false,
     "a protocol's full cycles, one row each: k_eff, energy,\n"
     "xi_eq, strength from the measured and the true force\n"
     "(docs/isolator-tests.md; also the metrics' cycles)",
     set_cycles_csv},
    {"fault", SDRE_SIL_ARG_TEXT, "CH:KIND:START[:END[:VALUE]]", true,
     "inject a fault (repeatable); CH: position,\n"
     "pressure_a, pressure_b, spool (sensors), read, write\n"
     "(HAL), valve (its input), setpoint, clock; KIND: stuck,\n"
     "nan, fixed, offset (VALUE in V), drift (VALUE in V/s),\n"
     "dropout; valve: fixed/offset (V); setpoint: nan, offset\n"
     "(VALUE in m); clock: any kind repeats the last time\n"
     "(docs/faults.md)",
     set_fault},
    {"fault-campaign", SDRE_SIL_ARG_COUNT, "SEED", false,
     "inject faults of every detector's kind at random\n"
     "times from SEED, remove and reset each (soak runs;\n"
     "docs/faults.md)",
     set_fault_campaign},
    {"frozen-ticks", SDRE_SIL_ARG_COUNT, "N", false,
     "ticks without a change of half an LSB before a\n"
     "reading counts as frozen (default 100; 0 disables:\n"
     "needed with --noise off at rest)",
     set_frozen_ticks},
    {"estop", SDRE_SIL_ARG_TEXT, "START[:END]", false,
     "press the E-stop from START (s) until END", set_estop},
    {"quiet", SDRE_SIL_ARG_FLAG, NULL, false, "no table on stdout", set_quiet},
    {"version", SDRE_SIL_ARG_ACTION, NULL, false, "print the version and exit", set_version},
    {"help", SDRE_SIL_ARG_ACTION, NULL, false, "this text", set_help},
};

#define OPTION_COUNT (sizeof(option_table) / sizeof(option_table[0]))

void sdre_sil_options_default(sdre_sil_options *o)
{
    memset(o, 0, sizeof(*o));
    sdre_sim_sil_config_paper(&o->sil);
    o->sil.reference.sine.amplitude_m = 0.04;
    o->sil.reference.sine.frequency_hz = 1.0;
    o->sil.rig.noise = true;
    o->sil.rig.seed = 1u;
    o->sil.rig.substeps = 10u;
    o->duration_s = (double)NAN;
    o->trajectory_bandwidth_hz = SDRE_SIL_TRAJECTORY_BANDWIDTH_HZ;
    o->speed_shaping_command_V = (double)NAN; /* the DAC's limit */
    o->speed_shaping_lead_share = SDRE_TRAJECTORY_SHAPING_LEAD_SHARE;
}

size_t sdre_sil_option_count(void)
{
    return OPTION_COUNT;
}

const sdre_sil_option *sdre_sil_option_at(size_t index)
{
    return index < OPTION_COUNT ? &option_table[index] : NULL;
}

const sdre_sil_option *sdre_sil_option_find(const char *name)
{
    size_t i;
    for (i = 0; i < OPTION_COUNT; ++i) {
        if (strcmp(option_table[i].name, name) == 0) {
            return &option_table[i];
        }
    }
    return NULL;
}

static bool takes_value(const sdre_sil_option *opt)
{
    return opt->kind != SDRE_SIL_ARG_FLAG && opt->kind != SDRE_SIL_ARG_ACTION;
}

sdre_sil_option_status sdre_sil_options_set(sdre_sil_options *o, const char *name,
                                            const char *value, char *message,
                                            size_t message_len)
{
    const sdre_sil_option *opt = sdre_sil_option_find(name);
    if (opt == NULL) {
        snprintf(message, message_len, "unknown option '--%s'", name);
        return SDRE_SIL_OPTION_UNKNOWN;
    }
    if (takes_value(opt) && value == NULL) {
        snprintf(message, message_len, "--%s needs a value", name);
        return SDRE_SIL_OPTION_NEEDS_VALUE;
    }
    if (!takes_value(opt) && value != NULL) {
        snprintf(message, message_len, "--%s takes no value", name);
        return SDRE_SIL_OPTION_TAKES_NO_VALUE;
    }
    return opt->set(o, value, message, message_len);
}

sdre_sil_option_status sdre_sil_options_parse_args(sdre_sil_options *o, int argc,
                                                   char *const *argv, char *message,
                                                   size_t message_len)
{
    int i;
    for (i = 1; i < argc; ++i) {
        const char *arg = argv[i];
        const sdre_sil_option *opt;
        const char *value = NULL;
        sdre_sil_option_status status;
        if (strcmp(arg, "-h") == 0) {
            arg = "--help";
        }
        opt = strncmp(arg, "--", 2) == 0 ? sdre_sil_option_find(arg + 2) : NULL;
        if (opt == NULL) {
            snprintf(message, message_len, "unknown option '%s'", argv[i]);
            return SDRE_SIL_OPTION_UNKNOWN;
        }
        if (takes_value(opt)) {
            if (i + 1 >= argc) {
                snprintf(message, message_len, "%s needs a value", arg);
                return SDRE_SIL_OPTION_NEEDS_VALUE;
            }
            value = argv[++i];
        }
        status = opt->set(o, value, message, message_len);
        if (status != SDRE_SIL_OPTION_SET || opt->kind == SDRE_SIL_ARG_ACTION) {
            return status;
        }
    }
    return SDRE_SIL_OPTION_SET;
}

/* The names of --specimen-param by kind (from sdre_sim_specimen.c's table), their units and
 * ranges. */
static void sdre_sil_specimen_usage(FILE *f)
{
    static const sdre_sim_specimen_kind kinds[] = {
        SDRE_SIM_SPECIMEN_LINEAR, SDRE_SIM_SPECIMEN_LRB, SDRE_SIM_SPECIMEN_FPS};
    size_t i, k;
    fputs("\n  NAME of --specimen-param (host_sim/sdre_sim_specimen.h), by --specimen:", f);
    for (i = 0; i < sizeof(kinds) / sizeof(kinds[0]); ++i) {
        fprintf(f, "\n    %s:", sdre_sim_specimen_kind_name(kinds[i]));
        for (k = 0; k < sdre_sim_specimen_param_count(); ++k) {
            if (sdre_sim_specimen_param_kind(k) == kinds[i]) {
                fprintf(f, " %s", sdre_sim_specimen_param_name(k));
            }
        }
    }
    fputs("\n    linear: F_s = k y + c ydot; k (N/m) >= 0, c (N s/m) >= 0\n"
          "    lrb: F_s = alpha k0 y + (1 - alpha) F_y z, k0 = F_y/u_y,\n"
          "      zdot = ydot/u_y (A - |z|^eta (gamma + beta sgn(z ydot))); F_y (N) > 0,\n"
          "      0 <= alpha <= 1, u_y (m) > 0, k0 (N/m) sets u_y = F_y/k0, A > 0,\n"
          "      beta >= gamma, beta + gamma > 0, 0.5 <= eta <= 100\n"
          "    fps: F_s = (W/R) y + mu(|ydot|) W z, mu(v) = mu_fast - (mu_fast - mu_slow)\n"
          "      exp(-a v), z: tanh-like onset over u_slide; W (N) > 0, R (m) > 0,\n"
          "      0 <= mu_slow <= mu_fast <= 1, a (s/m) >= 0, u_slide (m) > 0",
          f);
}

void sdre_sil_options_usage(FILE *f)
{
    /* "  --name METAVAR" padded to this column, then the help; continuation lines align. */
    enum { HELP_COLUMN = 28 };
    size_t i, k, col;
    fputs("usage: sdre-sil [options]\n", f);
    for (i = 0; i < OPTION_COUNT; ++i) {
        const sdre_sil_option *opt = &option_table[i];
        const char *line = opt->help;
        int n = fprintf(f, "  --%s%s%s", opt->name, opt->metavar != NULL ? " " : "",
                        opt->metavar != NULL ? opt->metavar : "");
        if (n < 0) {
            return;
        }
        /* pad to the help column; two spaces after an argument that runs past it */
        fprintf(f, "%*s", n < HELP_COLUMN ? HELP_COLUMN - n : 2, "");
        for (;;) {
            const char *nl = strchr(line, '\n');
            if (nl == NULL) {
                fprintf(f, "%s\n", line);
                break;
            }
            fprintf(f, "%.*s\n%*s", (int)(nl - line), line, HELP_COLUMN, "");
            line = nl + 1;
        }
    }
    /* the parameter names come from the core, wrapped at 80 columns */
    fputs("  NAME of --plant-param and --model-param:", f);
    col = strlen("  NAME of --plant-param and --model-param:");
    for (k = 0; k < sdre_model_param_count(); ++k) {
        const char *name = sdre_model_param_name(k);
        if (col + 1u + strlen(name) > 80u) {
            fputs("\n   ", f);
            col = 3u;
        }
        fprintf(f, " %s", name);
        col += 1u + strlen(name);
    }
    sdre_sil_specimen_usage(f);
    fputs("\nexit status: 0 completed, 1 file or set-up error, 2 usage error, 3 non-finite\n", f);
}
