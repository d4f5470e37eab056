/* Protocol files: one block a line, KEYWORD NAME=VALUE..., into the firmware's sdre_protocol. */
#include "sdre_sim_protocol_io.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FIELDS_MAX 8u
#define TOKEN_MAX 64u

typedef struct field {
    char name[TOKEN_MAX];
    char value[TOKEN_MAX];
    bool used;
} field;

/* One line being read: where it is, its keyword and fields, where a refusal goes. */
typedef struct line_ctx {
    const char *name;
    size_t lineno;
    char keyword[TOKEN_MAX];
    field fields[FIELDS_MAX];
    size_t count;
    char *message;
    size_t message_len;
} line_ctx;

static bool refuse_field(line_ctx *c, const char *fname, const char *why, const char *value)
{
    snprintf(c->message, c->message_len, "%s:%zu: %s: field '%s': %s%s%s%s", c->name, c->lineno,
             c->keyword, fname, why, value != NULL ? " (got '" : "", value != NULL ? value : "",
             value != NULL ? "')" : "");
    return false;
}

static field *find_field(line_ctx *c, const char *fname)
{
    size_t i;
    for (i = 0; i < c->count; ++i) {
        if (strcmp(c->fields[i].name, fname) == 0) {
            c->fields[i].used = true;
            return &c->fields[i];
        }
    }
    return NULL;
}

typedef enum range { ANY, POSITIVE, NON_NEGATIVE } range;

/* A number field: *out = its value, or dflt when absent and not required. */
static bool number(line_ctx *c, const char *fname, bool required, double dflt, range r,
                   double *out)
{
    const field *f = find_field(c, fname);
    char *end = NULL;
    double v;
    if (f == NULL) {
        if (required) {
            return refuse_field(c, fname, "missing", NULL);
        }
        *out = dflt;
        return true;
    }
    errno = 0;
    v = strtod(f->value, &end);
    if (end == f->value || *end != '\0' || errno != 0 || !isfinite(v)) {
        return refuse_field(c, fname, "not a finite number", f->value);
    }
    if (r == POSITIVE && !(v > 0.0)) {
        return refuse_field(c, fname, "must be > 0", f->value);
    }
    if (r == NON_NEGATIVE && !(v >= 0.0)) {
        return refuse_field(c, fname, "must be >= 0", f->value);
    }
    *out = v;
    return true;
}

/* A whole-number field in lo..hi. */
static bool whole(line_ctx *c, const char *fname, bool required, uint32_t dflt, uint32_t lo,
                  uint32_t hi, uint32_t *out)
{
    const field *f = find_field(c, fname);
    char *end = NULL;
    unsigned long v;
    char why[96];
    if (f == NULL) {
        if (required) {
            return refuse_field(c, fname, "missing", NULL);
        }
        *out = dflt;
        return true;
    }
    errno = 0;
    v = strtoul(f->value, &end, 10);
    snprintf(why, sizeof why, "must be a whole number %u..%u", (unsigned)lo, (unsigned)hi);
    if (f->value[0] < '0' || f->value[0] > '9' || *end != '\0' || errno != 0 || v < lo ||
        v > hi) {
        return refuse_field(c, fname, why, f->value);
    }
    *out = (uint32_t)v;
    return true;
}

/* A cycle block's period: exactly one of frequency_hz and peak_velocity_m_s. */
static bool cycle_fields(line_ctx *c, sdre_protocol_block *b)
{
    const bool has_f = find_field(c, "frequency_hz") != NULL;
    const bool has_v = find_field(c, "peak_velocity_m_s") != NULL;
    const uint32_t most = SDRE_PROTOCOL_MAX_CYCLES - 2u;
    if (!number(c, "amplitude_m", true, 0.0, POSITIVE, &b->amplitude_m)) {
        return false;
    }
    if (has_f == has_v) {
        return refuse_field(c, has_f ? "peak_velocity_m_s" : "frequency_hz",
                            has_f ? "give frequency_hz or peak_velocity_m_s, not both"
                                  : "missing (or give peak_velocity_m_s)",
                            NULL);
    }
    if ((has_f && !number(c, "frequency_hz", true, 0.0, POSITIVE, &b->frequency_hz)) ||
        (has_v && !number(c, "peak_velocity_m_s", true, 0.0, POSITIVE, &b->peak_velocity_m_s)) ||
        !whole(c, "cycles", true, 0u, 0u, most, &b->cycles) ||
        !whole(c, "ramp_cycles", false, 1u, 1u, (SDRE_PROTOCOL_MAX_CYCLES - b->cycles) / 2u,
               &b->ramp_cycles)) {
        return false;
    }
    return true;
}

/* The blocks of one line (a qualification line gives several) appended to blocks[*n]. */
static bool line_blocks(line_ctx *c, sdre_protocol_block *blocks, size_t *n)
{
    sdre_protocol_block b;
    size_t i, added = 1u;
    memset(&b, 0, sizeof b);
    if (strcmp(c->keyword, "sine") == 0 || strcmp(c->keyword, "triangle") == 0) {
        b.kind = c->keyword[0] == 's' ? SDRE_PROTOCOL_SINE : SDRE_PROTOCOL_TRIANGLE;
        if (!cycle_fields(c, &b) ||
            (b.kind == SDRE_PROTOCOL_TRIANGLE &&
             !number(c, "turn_s", true, 0.0, POSITIVE, &b.transition_s))) {
            return false;
        }
    } else if (strcmp(c->keyword, "hold") == 0) {
        b.kind = SDRE_PROTOCOL_HOLD;
        if (!number(c, "duration_s", true, 0.0, NON_NEGATIVE, &b.duration_s)) {
            return false;
        }
    } else if (strcmp(c->keyword, "move") == 0) {
        b.kind = SDRE_PROTOCOL_MOVE;
        if (!number(c, "to_m", true, 0.0, ANY, &b.target_m) ||
            !number(c, "velocity_m_s", true, 0.0, POSITIVE, &b.peak_velocity_m_s) ||
            !number(c, "ramp_s", false, SDRE_SIM_PROTOCOL_DEFAULT_RAMP_S, POSITIVE,
                    &b.transition_s)) {
            return false;
        }
    } else if (strcmp(c->keyword, "qualification") == 0) {
        double d, t;
        uint32_t cycles;
        added = SDRE_PROTOCOL_QUALIFICATION_BLOCKS;
        if (!number(c, "D_m", true, 0.0, POSITIVE, &d) ||
            !number(c, "T_s", true, 0.0, POSITIVE, &t) ||
            !whole(c, "cycles", false, SDRE_PROTOCOL_QUALIFICATION_MIN_FINAL_CYCLES,
                   SDRE_PROTOCOL_QUALIFICATION_MIN_FINAL_CYCLES, SDRE_PROTOCOL_MAX_CYCLES - 2u,
                   &cycles)) {
            return false;
        }
        if (*n + added > SDRE_PROTOCOL_MAX_BLOCKS) {
            snprintf(c->message, c->message_len, "%s:%zu: more than %u blocks", c->name,
                     c->lineno, SDRE_PROTOCOL_MAX_BLOCKS);
            return false;
        }
        (void)sdre_protocol_qualification(d, t, cycles, &blocks[*n]);
    } else {
        snprintf(c->message, c->message_len,
                 "%s:%zu: unknown block '%s' (known: sine, triangle, hold, move, qualification)",
                 c->name, c->lineno, c->keyword);
        return false;
    }
    for (i = 0; i < c->count; ++i) {
        if (!c->fields[i].used) {
            return refuse_field(c, c->fields[i].name, "unknown for this block", NULL);
        }
    }
    if (added == 1u) {
        if (b.kind == SDRE_PROTOCOL_TRIANGLE && sdre_protocol_block_check(&b) != SDRE_OK) {
            /* the only rule the fields alone do not settle: the turns must not overlap */
            return refuse_field(c, "turn_s", "longer than half the period", NULL);
        }
        if (*n >= SDRE_PROTOCOL_MAX_BLOCKS) {
            snprintf(c->message, c->message_len, "%s:%zu: more than %u blocks", c->name,
                     c->lineno, SDRE_PROTOCOL_MAX_BLOCKS);
            return false;
        }
        blocks[*n] = b;
    }
    *n += added;
    return true;
}

/* The next token of *rest delimited by any of delims (NUL-terminated in place), NULL at the
 * end; strtok without its hidden state. */
static char *next_token(char **rest, const char *delims)
{
    char *start = *rest + strspn(*rest, delims);
    char *end;
    if (*start == '\0') {
        *rest = start;
        return NULL;
    }
    end = start + strcspn(start, delims);
    if (*end != '\0') {
        *end++ = '\0';
    }
    *rest = end;
    return start;
}

/* Split one line (comment removed) into keyword and fields; false with a message. */
static bool split_line(line_ctx *c, char *text)
{
    char *tok, *rest = text;
    char *hash = strchr(text, '#');
    if (hash != NULL) {
        *hash = '\0';
    }
    c->count = 0u;
    c->keyword[0] = '\0';
    for (tok = next_token(&rest, " \t\r"); tok != NULL; tok = next_token(&rest, " \t\r")) {
        char *eq;
        field *f;
        if (c->keyword[0] == '\0') {
            if (strlen(tok) >= TOKEN_MAX || strchr(tok, '=') != NULL) {
                snprintf(c->message, c->message_len,
                         "%s:%zu: a line starts with a block keyword, not '%.40s'", c->name,
                         c->lineno, tok);
                return false;
            }
            strcpy(c->keyword, tok);
            continue;
        }
        eq = strchr(tok, '=');
        if (eq == NULL || eq == tok || eq[1] == '\0') {
            snprintf(c->message, c->message_len, "%s:%zu: %s: '%.40s' is not NAME=VALUE",
                     c->name, c->lineno, c->keyword, tok);
            return false;
        }
        *eq = '\0';
        if (strlen(tok) >= TOKEN_MAX || strlen(eq + 1) >= TOKEN_MAX) {
            snprintf(c->message, c->message_len, "%s:%zu: %s: field '%.40s' longer than %u "
                     "characters", c->name, c->lineno, c->keyword, tok, TOKEN_MAX - 1u);
            return false;
        }
        if (find_field(c, tok) != NULL) {
            return refuse_field(c, tok, "given twice", NULL);
        }
        if (c->count >= FIELDS_MAX) {
            snprintf(c->message, c->message_len, "%s:%zu: %s: more than %u fields", c->name,
                     c->lineno, c->keyword, FIELDS_MAX);
            return false;
        }
        f = &c->fields[c->count++];
        strcpy(f->name, tok);
        strcpy(f->value, eq + 1);
        f->used = false;
    }
    return true;
}

bool sdre_sim_protocol_parse(const char *text, const char *name, double start_position_m,
                             sdre_protocol *out, char *message, size_t message_len)
{
    sdre_protocol_block blocks[SDRE_PROTOCOL_MAX_BLOCKS];
    size_t lines[SDRE_PROTOCOL_MAX_BLOCKS];
    size_t n = 0u, bad = 0u;
    line_ctx c;
    const char *p = text;
    char buf[SDRE_SIM_PROTOCOL_LINE_MAX + 2u];
    memset(&c, 0, sizeof c);
    c.name = name;
    c.message = message;
    c.message_len = message_len;
    while (p != NULL && *p != '\0') {
        const char *nl = strchr(p, '\n');
        const size_t len = nl != NULL ? (size_t)(nl - p) : strlen(p);
        const size_t before = n;
        size_t i;
        ++c.lineno;
        if (len > SDRE_SIM_PROTOCOL_LINE_MAX) {
            snprintf(message, message_len, "%s:%zu: line longer than %u characters", name,
                     c.lineno, SDRE_SIM_PROTOCOL_LINE_MAX);
            return false;
        }
        memcpy(buf, p, len);
        buf[len] = '\0';
        p = nl != NULL ? nl + 1 : NULL;
        if (!split_line(&c, buf)) {
            return false;
        }
        if (c.keyword[0] == '\0') {
            continue; /* blank or comment */
        }
        if (!line_blocks(&c, blocks, &n)) {
            return false;
        }
        for (i = before; i < n; ++i) {
            lines[i] = c.lineno;
        }
    }
    if (n == 0u) {
        snprintf(message, message_len, "%s: no blocks (docs/protocols.md)", name);
        return false;
    }
    if (sdre_protocol_init(out, blocks, n, start_position_m, &bad) != SDRE_OK) {
        if (bad < n) {
            snprintf(message, message_len, "%s:%zu: block refused by sdre_protocol_init()", name,
                     lines[bad]);
        } else {
            snprintf(message, message_len, "%s: the protocol's end time or extent overflows",
                     name);
        }
        return false;
    }
    return true;
}

bool sdre_sim_protocol_load(const char *path, double start_position_m, sdre_protocol *out,
                            char *message, size_t message_len)
{
    FILE *f = fopen(path, "rb");
    char *text;
    size_t n;
    bool ok;
    if (f == NULL) {
        snprintf(message, message_len, "cannot open %s: %s", path, strerror(errno));
        return false;
    }
    text = (char *)malloc(SDRE_SIM_PROTOCOL_FILE_MAX + 1u);
    if (text == NULL) {
        fclose(f);
        snprintf(message, message_len, "%s: out of memory", path);
        return false;
    }
    n = fread(text, 1u, SDRE_SIM_PROTOCOL_FILE_MAX + 1u, f);
    if (ferror(f) || n > SDRE_SIM_PROTOCOL_FILE_MAX) {
        snprintf(message, message_len, "%s: %s", path,
                 ferror(f) ? "read error" : "larger than 1 MiB");
        fclose(f);
        free(text);
        return false;
    }
    fclose(f);
    text[n] = '\0';
    if (memchr(text, '\0', n) != NULL) {
        snprintf(message, message_len, "%s: not a text file (NUL byte)", path);
        free(text);
        return false;
    }
    ok = sdre_sim_protocol_parse(text, path, start_position_m, out, message, message_len);
    free(text);
    return ok;
}

bool sdre_sim_protocol_from_spec(const char *spec, double start_position_m, sdre_protocol *out,
                                 char *message, size_t message_len)
{
    static const char prefix[] = "qualification:";
    static const char *const names[3] = {"D", "T", "N"};
    static const char *const fields[3] = {"D_m", "T_s", "cycles"};
    char line[SDRE_SIM_PROTOCOL_LINE_MAX + 1u];
    char args[SDRE_SIM_PROTOCOL_LINE_MAX + 1u];
    char *tok, *rest = args;
    size_t used = 0u;
    bool seen[3] = {false, false, false};
    if (strncmp(spec, prefix, sizeof prefix - 1u) != 0) {
        return sdre_sim_protocol_load(spec, start_position_m, out, message, message_len);
    }
    if (strlen(spec) > 200u) {
        snprintf(message, message_len, "--protocol qualification: too long");
        return false;
    }
    strcpy(args, spec + sizeof prefix - 1u);
    used = (size_t)snprintf(line, sizeof line, "qualification");
    for (tok = next_token(&rest, ","); tok != NULL; tok = next_token(&rest, ",")) {
        char *eq = strchr(tok, '=');
        size_t k;
        for (k = 0; k < 3u; ++k) {
            if (eq != NULL && (size_t)(eq - tok) == strlen(names[k]) &&
                strncmp(tok, names[k], strlen(names[k])) == 0) {
                break;
            }
        }
        if (k == 3u || seen[k]) {
            snprintf(message, message_len,
                     "--protocol qualification: %s parameter '%.40s' (D=METRES,T=SECONDS[,N="
                     "CYCLES])",
                     k == 3u ? "unknown" : "repeated", tok);
            return false;
        }
        seen[k] = true;
        used += (size_t)snprintf(line + used, sizeof line - used, " %s=%s", fields[k], eq + 1);
    }
    if (!seen[0] || !seen[1]) {
        snprintf(message, message_len,
                 "--protocol qualification: missing %s (D=METRES,T=SECONDS[,N=CYCLES])",
                 !seen[0] ? "D" : "T");
        return false;
    }
    return sdre_sim_protocol_parse(line, "--protocol", start_position_m, out, message,
                                   message_len);
}
