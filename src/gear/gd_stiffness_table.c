/* gd_stiffness_table.c — reads a mesh stiffness table over one mesh period.
 *
 * Format (CSV): an optional header line (a first line that is not numbers),
 * blank lines and lines starting with '#' ignored, then either one value per
 * row, k in N/m at the phases tau = i / n, or rows "phase,k" with the phases
 * strictly increasing in [0, 1). Every k must be > 0 and there must be at
 * least 4 rows. A "phase,k" table is resampled onto an equally spaced grid
 * by periodic linear interpolation between its rows (the same rule
 * gd_stiffness_eval applies to the grid): onto its own n points if its phases
 * already are i / n (to 1e-9), else onto max(1024, 16 n) points, fine enough
 * that the second interpolation changes k by at most 1/256 of a row's
 * variation.
 *
 * Errors name the file and the line: "k.csv:7: "abc" is not a number".
 * The file is read through gd_text_file: a regular file of at most 1 MiB,
 * lines of at most 4094 characters, UTF-8 without NUL bytes.
 * The parser is hand-written: the table is two columns of numbers, and no
 * library on the project's list reads CSV.
 */
#include "geardyn/stiffness.h"

#include "gd_text_file.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LINE_MAX_CHARS 4096
#define MIN_ROWS 4

typedef struct {
    double *phase, *k;
    size_t n, cap;
} rows;

static gd_status rows_push(rows *r, double phase, double k, gd_error *err)
{
    if (r->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 64;
        if (cap > SIZE_MAX / sizeof(double))
            return gd_error_set(err, GD_ERR_NOMEM, "stiffness table too large");
        double *p = realloc(r->phase, cap * sizeof(double));
        if (p == NULL)
            return gd_error_set(err, GD_ERR_NOMEM, "out of memory reading a stiffness table");
        r->phase = p;
        double *q = realloc(r->k, cap * sizeof(double));
        if (q == NULL)
            return gd_error_set(err, GD_ERR_NOMEM, "out of memory reading a stiffness table");
        r->k = q;
        r->cap = cap;
    }
    r->phase[r->n] = phase;
    r->k[r->n] = k;
    r->n++;
    return GD_OK;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

/* Parses one field; true if it is a whole finite number. */
static bool parse_number(const char *field, double *out)
{
    if (*field == '\0')
        return false;
    char *end;
    errno = 0;
    double v = strtod(field, &end);
    if (*end != '\0' || errno == ERANGE || !isfinite(v))
        return false;
    *out = v;
    return true;
}

/* Splits line into at most 2 comma-separated fields; returns the count, or
 * 3 when there are more. */
static int split(char *line, char *field[2])
{
    int n = 0;
    char *s = line;
    for (;;) {
        char *comma = strchr(s, ',');
        if (comma)
            *comma = '\0';
        if (n == 2)
            return 3;
        field[n++] = trim(s);
        if (!comma)
            return n;
        s = comma + 1;
    }
}

/* (1 - w) k0 + w k1, not k0 + w (k1 - k0): with both k > 0 it stays > 0 and
 * between them even when w rounds to 1 and k1 is lost beside k0 (k0 = 5e80,
 * k1 = 84: the other form gives 0). */
static double lerp(double k0, double k1, double w)
{
    return (1.0 - w) * k0 + w * k1;
}

/* Periodic linear interpolation of the rows (phases increasing in [0,1)) at
 * tau in [0, 1); *seg is the running segment index (tau increases). */
static double rows_interp(const rows *r, double tau, size_t *seg)
{
    const size_t n = r->n;
    if (tau < r->phase[0]) {   /* between the last row (shifted by -1) and the first */
        double p0 = r->phase[n - 1] - 1.0, p1 = r->phase[0];
        double w = (tau - p0) / (p1 - p0);
        return lerp(r->k[n - 1], r->k[0], w);
    }
    while (*seg + 1 < n && r->phase[*seg + 1] <= tau)
        (*seg)++;
    size_t i = *seg, j = (i + 1) % n;
    double p0 = r->phase[i], p1 = j ? r->phase[j] : r->phase[0] + 1.0;
    double w = (tau - p0) / (p1 - p0);
    return lerp(r->k[i], r->k[j], w);
}

gd_status gd_stiffness_table_load(const char *path, double **values, size_t *count,
                                  gd_error *err)
{
    assert(path != NULL && values != NULL && count != NULL);
    *values = NULL;
    *count = 0;
    rows r = {0};
    gd_status st = GD_OK;
    char line[LINE_MAX_CHARS];
    int columns = 0, lineno = 0;
    bool seen_first = false;

    FILE *f = NULL;
    char why[160];
    const gd_status ost = gd_text_file_open(path, &f, why, sizeof why);
    if (ost == GD_ERR_IO)
        return gd_error_set(err, GD_ERR_IO, "cannot open stiffness table %s: %s", path, why);
    if (ost != GD_OK)
        return gd_error_set(err, GD_ERR_INPUT, "%s: %s", path, why);
    size_t bytes = 0;
    for (;;) {
        size_t len = 0, column = 0;
        const gd_text_result got =
            gd_text_file_read_line(f, line, LINE_MAX_CHARS - 2, &len, &bytes, &column);
        if (got == GD_TEXT_END || got == GD_TEXT_READ_ERROR)
            break;   /* a read error is reported below */
        lineno++;
        if (got != GD_TEXT_LINE) {
            gd_text_file_describe(got, line, len, LINE_MAX_CHARS - 2, column, why, sizeof why);
            st = got == GD_TEXT_TOO_BIG
                     ? gd_error_set(err, GD_ERR_INPUT, "%s: %s", path, why)
                     : gd_error_set(err, GD_ERR_INPUT, "%s:%d: %s", path, lineno, why);
            goto fail;
        }
        char *s = trim(line);
        if (*s == '\0' || *s == '#')
            continue;
        char copy[LINE_MAX_CHARS];
        snprintf(copy, sizeof copy, "%s", s);
        char *field[2];
        int nf = split(s, field);
        double v[2];
        bool numeric = nf <= 2;
        for (int i = 0; numeric && i < nf; i++)
            numeric = parse_number(field[i], &v[i]);
        if (!seen_first) {
            seen_first = true;
            if (!numeric)
                continue;   /* a header line */
        }
        if (nf > 2) {
            st = gd_error_set(err, GD_ERR_INPUT,
                              "%s:%d: \"%s\": expected \"k\" or \"phase,k\"", path, lineno,
                              copy);
            goto fail;
        }
        for (int i = 0; i < nf; i++)
            if (!parse_number(field[i], &v[i])) {
                st = gd_error_set(err, GD_ERR_INPUT, "%s:%d: \"%s\" is not a number", path,
                                  lineno, field[i]);
                goto fail;
            }
        if (columns == 0)
            columns = nf;
        else if (nf != columns) {
            st = gd_error_set(err, GD_ERR_INPUT,
                              "%s:%d: %d column(s), but the rows before have %d", path,
                              lineno, nf, columns);
            goto fail;
        }
        double phase = nf == 2 ? v[0] : 0.0, k = v[nf - 1];
        if (!(k > 0.0)) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%d: k = %g N/m: must be > 0", path,
                              lineno, k);
            goto fail;
        }
        if (nf == 2) {
            if (!(phase >= 0.0 && phase < 1.0)) {
                st = gd_error_set(err, GD_ERR_INPUT,
                                  "%s:%d: phase %g: must be in [0, 1)", path, lineno, phase);
                goto fail;
            }
            if (r.n > 0 && !(phase > r.phase[r.n - 1])) {
                st = gd_error_set(err, GD_ERR_INPUT,
                                  "%s:%d: phase %g does not increase (previous row %g)", path,
                                  lineno, phase, r.phase[r.n - 1]);
                goto fail;
            }
        }
        if ((st = rows_push(&r, phase, k, err)) != GD_OK)
            goto fail;
    }
    if (ferror(f)) {
        st = gd_error_set(err, GD_ERR_IO, "cannot read stiffness table %s: %s", path,
                          strerror(errno));
        goto fail;
    }
    if (r.n < MIN_ROWS) {
        st = gd_error_set(err, GD_ERR_INPUT,
                          "%s: %zu sample(s): a stiffness table needs at least %d rows", path,
                          r.n, MIN_ROWS);
        goto fail;
    }

    if (columns == 1) {
        *values = r.k;
        *count = r.n;
        free(r.phase);
        fclose(f);
        return GD_OK;
    }

    /* "phase,k": equally spaced already? */
    bool uniform = true;
    for (size_t i = 0; uniform && i < r.n; i++)
        uniform = fabs(r.phase[i] - (double)i / (double)r.n) <= 1e-9;
    size_t n_out = uniform ? r.n : (16 * r.n > 1024 ? 16 * r.n : 1024);
    if (n_out > SIZE_MAX / sizeof(double)) {
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: table too large", path);
        goto fail;
    }
    double *out = malloc(n_out * sizeof(double));
    if (out == NULL) {
        st = gd_error_set(err, GD_ERR_NOMEM, "out of memory resampling %s", path);
        goto fail;
    }
    size_t seg = 0;
    for (size_t i = 0; i < n_out; i++)
        out[i] = uniform ? r.k[i] : rows_interp(&r, (double)i / (double)n_out, &seg);
    *values = out;
    *count = n_out;
    free(r.phase);
    free(r.k);
    fclose(f);
    return GD_OK;

fail:
    free(r.phase);
    free(r.k);
    fclose(f);
    return st;
}
