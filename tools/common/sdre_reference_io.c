/**
 * @file sdre_reference_io.c
 * @brief Readers of the reference data and of the gain tools' output (sdre_reference.h).
 *        C99 stdio through sdre_csv.h, so that the golden tests also build for the targets.
 */
#include "sdre_reference.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* One line buffer: the longest line of the formats (an n = 8 generic case is about 4 KiB). */
static char reference_line[SDRE_CSV_LINE_MAX];

static void say(char *message, size_t size, const char *format, ...)
{
    va_list args;
    if (message == NULL || size == 0u) {
        return;
    }
    va_start(args, format);
    (void)vsnprintf(message, size, format, args);
    va_end(args);
}

static bool copy_status(char *dst, const char *src)
{
    size_t len = strlen(src);
    if (len >= SDRE_REFERENCE_STATUS_MAX) {
        return false;
    }
    memcpy(dst, src, len + 1u);
    return true;
}

/* Reads the next line that counts into reference_line; false at the end of the file, with
 * *status set when the line could not be read. */
static bool next_line(FILE *f, const char *path, bool skip_comments, size_t *line_no,
                      sdre_reference_read_status *status, char *message, size_t message_size)
{
    for (;;) {
        const sdre_csv_line_kind kind = sdre_csv_read_line(f, reference_line, sizeof reference_line);
        if (kind == SDRE_CSV_LINE_EOF) {
            return false;
        }
        ++*line_no;
        if (kind != SDRE_CSV_LINE_OK) {
            say(message, message_size, "%s:%lu: unreadable or too long line", path,
                (unsigned long)*line_no);
            *status = SDRE_REFERENCE_READ_MALFORMED;
            return false;
        }
        if (!skip_comments || !sdre_csv_is_skippable(reference_line)) {
            return true;
        }
    }
}

static void fill_nan(double *K, size_t n)
{
    size_t i;
    for (i = 0u; i < n; ++i) {
        K[i] = (double)NAN;
    }
}

/* The five gains of an ok row from fields[0..4]; false, with the message, when one does not
 * parse. */
static bool parse_gains(char *const *fields, double K[SDRE_REFERENCE_N], const char *path,
                        size_t line_no, char *message, size_t message_size)
{
    size_t i;
    for (i = 0u; i < SDRE_REFERENCE_N; ++i) {
        if (!sdre_csv_parse_double(fields[i], &K[i])) {
            say(message, message_size, "%s:%lu: K%lu is not a number", path,
                (unsigned long)line_no, (unsigned long)(i + 1u));
            return false;
        }
    }
    return true;
}

/* Closes @p f; an error-free read of no entry is SDRE_REFERENCE_READ_EMPTY. */
static sdre_reference_read_status finish(FILE *f, sdre_reference_read_status status, size_t count,
                                         const char *path, const char *what, char *message,
                                         size_t message_size)
{
    fclose(f);
    if (status == SDRE_REFERENCE_READ_OK && count == 0u) {
        say(message, message_size, "%s: no %s", path, what);
        return SDRE_REFERENCE_READ_EMPTY;
    }
    return status;
}

sdre_reference_read_status sdre_reference_read_hydraulic(const char *path, sdre_reference_row *rows,
                                                         size_t max_rows, size_t *count,
                                                         char *message, size_t message_size)
{
    sdre_reference_read_status status = SDRE_REFERENCE_READ_OK;
    char *fields[SDRE_CSV_MAX_FIELDS];
    bool header_seen = false;
    size_t line_no = 0u;
    FILE *f = fopen(path, "r");
    *count = 0u;
    if (f == NULL) {
        say(message, message_size, "%s: cannot open", path);
        return SDRE_REFERENCE_READ_CANNOT_OPEN;
    }
    while (status == SDRE_REFERENCE_READ_OK &&
           next_line(f, path, true, &line_no, &status, message, message_size)) {
        sdre_reference_row *row;
        size_t n;
        if (!header_seen) {
            header_seen = true; /* ydot,y,PL,vedot,ve,q,r,status,K1,...,K5 */
            continue;
        }
        if (*count >= max_rows) {
            say(message, message_size, "%s: more than %lu rows", path, (unsigned long)max_rows);
            status = SDRE_REFERENCE_READ_TOO_MANY;
            break;
        }
        row = &rows[*count];
        row->line = line_no;
        n = sdre_csv_split(reference_line, fields, SDRE_CSV_MAX_FIELDS);
        if (n != 8u + SDRE_REFERENCE_N || !sdre_csv_parse_hydraulic(fields, n, &row->in)) {
            say(message, message_size, "%s:%lu: not a row of 13 fields with a numeric state",
                path, (unsigned long)line_no);
            status = SDRE_REFERENCE_READ_MALFORMED;
            break;
        }
        row->ok = strcmp(fields[7], "ok") == 0;
        if (!row->ok && strcmp(fields[7], "not_stabilizable") != 0) {
            say(message, message_size, "%s:%lu: unknown status '%s'", path,
                (unsigned long)line_no, fields[7]);
            status = SDRE_REFERENCE_READ_MALFORMED;
            break;
        }
        fill_nan(row->K, SDRE_REFERENCE_N);
        if (row->ok &&
            !parse_gains(fields + 8u, row->K, path, line_no, message, message_size)) {
            status = SDRE_REFERENCE_READ_MALFORMED;
            break;
        }
        ++*count;
    }
    return finish(f, status, *count, path, "rows", message, message_size);
}

bool sdre_reference_read_parameter(const char *path, const char *name, double *value)
{
    static const char prefix[] = "# Parameters:";
    const size_t name_len = strlen(name);
    bool found = false;
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return false;
    }
    while (!found && sdre_csv_read_line(f, reference_line, sizeof reference_line) ==
                         SDRE_CSV_LINE_OK) {
        const char *cursor = reference_line + (sizeof prefix - 1u);
        char token[128];
        if (strncmp(reference_line, prefix, sizeof prefix - 1u) != 0) {
            continue;
        }
        while (!found && sdre_csv_next_token(&cursor, token, sizeof token)) {
            found = strncmp(token, name, name_len) == 0 && token[name_len] == '=' &&
                    sdre_csv_parse_double(token + name_len + 1u, value);
        }
        break; /* one parameters line */
    }
    fclose(f);
    return found;
}

double sdre_reference_edge_distance(const sdre_reference_row *row, double v_ep, double v_en)
{
    const double ve = row->in.x[4];
    if (ve > 0.0) {
        return fabs(ve / v_ep - 1.0);
    }
    if (ve < 0.0) {
        return fabs(ve / v_en - 1.0);
    }
    return (double)INFINITY;
}

sdre_reference_read_status sdre_reference_read_generic(const char *path,
                                                       sdre_reference_generic *cases,
                                                       size_t max_cases, size_t *count,
                                                       char *message, size_t message_size)
{
    sdre_reference_read_status status = SDRE_REFERENCE_READ_OK;
    size_t line_no = 0u;
    FILE *f = fopen(path, "r");
    *count = 0u;
    if (f == NULL) {
        say(message, message_size, "%s: cannot open", path);
        return SDRE_REFERENCE_READ_CANNOT_OPEN;
    }
    while (status == SDRE_REFERENCE_READ_OK &&
           next_line(f, path, true, &line_no, &status, message, message_size)) {
        sdre_reference_generic *c;
        const char *rest = NULL;
        char token[64];
        size_t i;
        if (*count >= max_cases) {
            say(message, message_size, "%s: more than %lu cases", path, (unsigned long)max_cases);
            status = SDRE_REFERENCE_READ_TOO_MANY;
            break;
        }
        c = &cases[*count];
        c->line = line_no;
        fill_nan(c->K, SDRE_REFERENCE_GENERIC_MAX_N);
        if (!sdre_csv_parse_generic(reference_line, &c->in, &rest) || *rest == '\0' ||
            !sdre_csv_next_token(&rest, c->status, sizeof c->status)) {
            say(message, message_size, "%s:%lu: not 'n A B Q r | status K'", path,
                (unsigned long)line_no);
            status = SDRE_REFERENCE_READ_MALFORMED;
            break;
        }
        for (i = 0u; strcmp(c->status, "ok") == 0 && i < c->in.n; ++i) {
            if (!sdre_csv_next_token(&rest, token, sizeof token) ||
                !sdre_csv_parse_double(token, &c->K[i])) {
                say(message, message_size, "%s:%lu: K%lu is not a number", path,
                    (unsigned long)line_no, (unsigned long)(i + 1u));
                status = SDRE_REFERENCE_READ_MALFORMED;
                break;
            }
        }
        if (status == SDRE_REFERENCE_READ_OK) {
            ++*count;
        }
    }
    return finish(f, status, *count, path, "cases", message, message_size);
}

sdre_reference_read_status sdre_reference_read_outputs(const char *path,
                                                       sdre_reference_output *rows,
                                                       size_t max_rows, size_t *count,
                                                       char *message, size_t message_size)
{
    sdre_reference_read_status status = SDRE_REFERENCE_READ_OK;
    char *fields[SDRE_CSV_MAX_FIELDS];
    size_t line_no = 0u;
    FILE *f = fopen(path, "r");
    *count = 0u;
    if (f == NULL) {
        say(message, message_size, "%s: cannot open", path);
        return SDRE_REFERENCE_READ_CANNOT_OPEN;
    }
    while (status == SDRE_REFERENCE_READ_OK &&
           next_line(f, path, false, &line_no, &status, message, message_size)) {
        sdre_reference_output *row;
        size_t n;
        if (*count >= max_rows) {
            say(message, message_size, "%s: more than %lu lines", path, (unsigned long)max_rows);
            status = SDRE_REFERENCE_READ_TOO_MANY;
            break;
        }
        row = &rows[*count];
        row->line = line_no;
        fill_nan(row->K, SDRE_REFERENCE_N);
        n = sdre_csv_split(reference_line, fields, SDRE_CSV_MAX_FIELDS);
        if (!copy_status(row->status, fields[0])) {
            say(message, message_size, "%s:%lu: status too long", path, (unsigned long)line_no);
            status = SDRE_REFERENCE_READ_MALFORMED;
            break;
        }
        row->ok = strcmp(row->status, "ok") == 0;
        if (row->ok && n < 1u + SDRE_REFERENCE_N) {
            say(message, message_size, "%s:%lu: ok without five gains", path,
                (unsigned long)line_no);
            status = SDRE_REFERENCE_READ_MALFORMED;
            break;
        }
        if (row->ok &&
            !parse_gains(fields + 1u, row->K, path, line_no, message, message_size)) {
            status = SDRE_REFERENCE_READ_MALFORMED;
            break;
        }
        ++*count;
    }
    return finish(f, status, *count, path, "lines", message, message_size);
}
