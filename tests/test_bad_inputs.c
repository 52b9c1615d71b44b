/* test_bad_inputs.c — the table of bad inputs (tests/data/bad_inputs.txt)
 * run through the geardyn program: for every row, a case file made from
 * tests/data/bad_inputs/base.ini by the row's edit (or a folder for
 * `report --from`), the command run in a fresh folder, and three checks:
 * the exit status, the whole of stderr (exactly, or its first part when the
 * expected text ends in "..."), and that nothing was written (the folder
 * `out` absent or empty; for --from, no index.html or figures/ in the
 * folder given). A changed message fails the test with the row's line, its
 * comment, the expected and the got.
 *
 * GD_BAD_INPUTS_PRINT=1 in the environment prints each row's status and
 * stderr instead of comparing (for writing a new row; read what it prints
 * before pasting it into the table).
 *
 * Not here: the messages' wording rules (test_casefile, test_cli), or any
 * input that is solved: each row must stop before the solve.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, strdup, mkfifo */

#include "gd_test.h"

#include <dirent.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define TABLE GD_SOURCE_DIR "/tests/data/bad_inputs.txt"
#define BASE GD_SOURCE_DIR "/tests/data/bad_inputs/base.ini"
#define MAX_LINES 256

static char work[256];

/* ---- text ---- */

/* The table's escapes: \n newline, \t tab, \x hex byte pairs (\xff), \\. */
static size_t unescape(const char *in, char *out)
{
    size_t n = 0;
    for (const char *p = in; *p; p++) {
        if (*p != '\\' || p[1] == '\0') {
            out[n++] = *p;
            continue;
        }
        p++;
        if (*p == 'n') out[n++] = '\n';
        else if (*p == 't') out[n++] = '\t';
        else if (*p == 'x' && p[1] && p[2]) {
            char hex[3] = {p[1], p[2], 0};
            out[n++] = (char)strtol(hex, NULL, 16);
            p += 2;
        } else out[n++] = *p;
    }
    out[n] = '\0';
    return n;
}

static void trim(char *s)
{
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\n' || s[n - 1] == '\r'))
        s[--n] = '\0';
    size_t k = 0;
    while (s[k] == ' ')
        k++;
    memmove(s, s + k, strlen(s + k) + 1);
}

static void write_bytes(const char *path, const char *data, size_t len)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, len, f), len);
    fclose(f);
}

/* ---- the base case and its edits ---- */

static char *base_lines[MAX_LINES];
static size_t base_count;

/* The working lines from text (the base, or the base with edits so far). */
static void set_base(const char *text)
{
    char *copy = strdup(text);
    assert_non_null(copy);
    for (size_t i = 0; i < base_count; i++)
        free(base_lines[i]);
    base_count = 0;
    for (char *line = strtok(copy, "\n"); line != NULL; line = strtok(NULL, "\n")) {
        assert_true(base_count < MAX_LINES);
        base_lines[base_count++] = strdup(line);
    }
    free(copy);
}

static void load_base(void)
{
    size_t len = 0;
    char *text = gd_test_read_file(BASE, &len);
    assert_non_null(text);
    set_base(text);
    free(text);
}

/* The lines of the base with "sec.key = value" set (replaced where the
 * section has the key, else added right after the section's header, or a
 * new section at the end), or the key deleted (value NULL). */
static char *edited(const char *dotted, const char *value)
{
    char sec[64], key[128], header[80];
    const char *dot = strchr(dotted, '.');
    assert_non_null(dot);
    snprintf(sec, sizeof sec, "%.*s", (int)(dot - dotted), dotted);
    snprintf(key, sizeof key, "%s", dot + 1);
    snprintf(header, sizeof header, "[%s]", sec);
    size_t cap = 4096 + (value ? strlen(value) : 0) + base_count * 128;
    char *out = calloc(1, cap);
    assert_non_null(out);
    bool in_sec = false, done = false;
    for (size_t i = 0; i < base_count; i++) {
        const char *l = base_lines[i];
        if (l[0] == '[')
            in_sec = strcmp(l, header) == 0;
        size_t kl = strlen(key);
        bool is_key = in_sec && strncmp(l, key, kl) == 0 && strncmp(l + kl, " =", 2) == 0;
        if (is_key) {
            if (value != NULL)
                snprintf(out + strlen(out), cap - strlen(out), "%s = %s\n", key, value);
            done = true;
            continue;
        }
        snprintf(out + strlen(out), cap - strlen(out), "%s\n", l);
        if (in_sec && l[0] == '[' && value != NULL && !done) {
            /* added right after the header, unless the key comes later */
            bool later = false;
            for (size_t j = i + 1; j < base_count && base_lines[j][0] != '['; j++)
                later = later || (strncmp(base_lines[j], key, kl) == 0 &&
                                  strncmp(base_lines[j] + kl, " =", 2) == 0);
            if (!later) {
                snprintf(out + strlen(out), cap - strlen(out), "%s = %s\n", key, value);
                done = true;
            }
        }
    }
    if (!done && value != NULL)
        snprintf(out + strlen(out), cap - strlen(out), "%s\n%s = %s\n", header, key, value);
    return out;
}

static char *base_text(void)
{
    char *out = calloc(1, base_count * 128 + 1);
    assert_non_null(out);
    for (size_t i = 0; i < base_count; i++)
        snprintf(out + strlen(out), base_count * 128 + 1 - strlen(out), "%s\n", base_lines[i]);
    return out;
}

/* Runs geardyn with args in dir; stderr into got (NUL-terminated). */
static int run_in(const char *dir, const char *args, char *got, size_t size)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "cd '%s' && exec '%s' %s >stdout.txt 2>stderr.txt </dev/null",
             dir, GD_GEARDYN_EXE, args);
    int st = system(cmd);
    char path[512];
    snprintf(path, sizeof path, "%s/stderr.txt", dir);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    size_t n = fread(got, 1, size - 1, f);
    got[n] = '\0';
    fclose(f);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* A row's case.ini (or folder). Returns false for an edit it does not know. */
static bool prepare(const char *dir, const char *edit)
{
    char path[1024], buf[8192];
    snprintf(path, sizeof path, "%s/case.ini", dir);
    if (strcmp(edit, "-") == 0) {
        char *t = base_text();
        write_bytes(path, t, strlen(t));
        free(t);
    } else if (strncmp(edit, "set ", 4) == 0 || strncmp(edit, "del ", 4) == 0) {
        /* one or more, joined by " && ", each on the result of the last */
        char all[4096];
        snprintf(all, sizeof all, "%s", edit);
        char *t = NULL;
        for (char *one = all; one != NULL;) {
            char *next = strstr(one, " && ");
            if (next != NULL)
                *next = '\0', next += 4;
            if (strncmp(one, "set ", 4) != 0 && strncmp(one, "del ", 4) != 0)
                return false;
            char *spec = one + 4;
            char *eq = strstr(spec, " = ");
            if (eq != NULL)
                *eq = '\0';
            if (one[0] == 's' && eq == NULL)
                return false;
            char *value = NULL;
            if (eq != NULL) {
                value = buf;
                unescape(eq + 3, value);
            }
            free(t);
            t = edited(spec, value);
            if (next != NULL)
                set_base(t);
            one = next;
        }
        write_bytes(path, t, strlen(t));
        free(t);
        load_base(); /* the next row starts from the file again */
    } else if (strncmp(edit, "append ", 7) == 0) {
        char *t = base_text();
        size_t n = unescape(edit + 7, buf);
        FILE *f = fopen(path, "wb");
        assert_non_null(f);
        fputs(t, f);
        fwrite(buf, 1, n, f);
        fputc('\n', f);
        fclose(f);
        free(t);
    } else if (strncmp(edit, "file ", 5) == 0) {
        size_t n = unescape(edit + 5, buf);
        write_bytes(path, buf, n);
    } else if (strcmp(edit, "special dir") == 0) {
        assert_int_equal(mkdir(path, 0755), 0);
    } else if (strcmp(edit, "special fifo") == 0) {
        assert_int_equal(mkfifo(path, 0644), 0);
    } else if (strcmp(edit, "special big") == 0) {
        /* the base, then comments past the reader's 1 MiB */
        char *t = base_text();
        FILE *f = fopen(path, "wb");
        assert_non_null(f);
        fputs(t, f);
        for (int i = 0; i < 15000; i++)
            fputs("# padding padding padding padding padding padding padding padding padding\n",
                  f);
        fclose(f);
        free(t);
    } else if (strncmp(edit, "folder ", 7) == 0) {
        /* res/: what `report --from res` is given */
        const char *kind = edit + 7;
        char res[600];
        snprintf(res, sizeof res, "%s/res", dir);
        if (strcmp(kind, "file") == 0) {
            write_bytes(res, "x\n", 2);
            return true;
        }
        if (strcmp(kind, "none") == 0)
            return true;
        if (strcmp(kind, "run") == 0) {
            char *t = base_text();
            write_bytes(path, t, strlen(t));
            free(t);
            char got[4096];
            return run_in(dir, "run case.ini --out res --quiet", got, sizeof got) == 0;
        }
        assert_int_equal(mkdir(res, 0755), 0);
        if (strcmp(kind, "empty") == 0)
            return true;
        snprintf(path, sizeof path, "%s/cases.json", res);
        if (strcmp(kind, "cases-not-json") == 0) {
            write_bytes(path, "{\"cases\": [\n", 12);
            return true;
        }
        if (strcmp(kind, "cases-no-list") == 0) {
            write_bytes(path, "{\"case\": []}\n", 13);
            return true;
        }
        static const char one[] = "{\"cases\": [{\"id\": \"a\", \"title\": \"A\", \"study\": \"\"}]}\n";
        if (strcmp(kind, "case-missing") == 0) {
            write_bytes(path, one, strlen(one));
            return true;
        }
        if (strcmp(kind, "case-bad-id") == 0) {
            static const char bad[] = "{\"cases\": [{\"id\": \"../a\", \"title\": \"A\", "
                                      "\"study\": \"\"}]}\n";
            write_bytes(path, bad, strlen(bad));
            return true;
        }
        return false;
    } else {
        if (strncmp(edit, "special ", 8) != 0)
            return false;
        /* the base with a byte that no case file holds */
        char *t = base_text();
        size_t n = strlen(t);
        char *line3 = strchr(strchr(t, '\n') + 1, '\n') + 1;
        if (strcmp(edit, "special nul") == 0)
            line3[1] = '\0';
        else if (strcmp(edit, "special utf8") == 0)
            line3[1] = (char)0xff;
        else if (strcmp(edit, "special overlong") == 0)
            line3[1] = (char)0xc0, line3[2] = (char)0xaf;
        else {
            free(t);
            return false;
        }
        write_bytes(path, t, n);
        free(t);
    }
    return true;
}

/* Nothing written: dir/out absent or empty, and no report in dir/res. */
static bool nothing_written(const char *dir, char *why, size_t size)
{
    char path[512];
    snprintf(path, sizeof path, "%s/out", dir);
    DIR *d = opendir(path);
    if (d != NULL) {
        struct dirent *e;
        int n = 0;
        while ((e = readdir(d)) != NULL)
            n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
        closedir(d);
        if (n > 0) {
            snprintf(why, size, "out/ holds %d entries", n);
            return false;
        }
    }
    static const char *const report_files[] = {"res/index.html", "res/figures", "res/report.css"};
    for (size_t i = 0; i < 3; i++) {
        struct stat sb;
        snprintf(path, sizeof path, "%s/%s", dir, report_files[i]);
        if (stat(path, &sb) == 0) {
            snprintf(why, size, "%s was written", report_files[i]);
            return false;
        }
    }
    return true;
}

static void test_table(void **state)
{
    (void)state;
    load_base();
    FILE *t = fopen(TABLE, "rb");
    assert_non_null(t);
    const bool print = getenv("GD_BAD_INPUTS_PRINT") != NULL;
    static char line[16384], want[8192], got[65536];
    int lineno = 0, rows = 0, failures = 0;
    double t0 = gd_test_now_s();
    while (fgets(line, sizeof line, t) != NULL) {
        lineno++;
        if (line[0] == '#' || line[strspn(line, " \r\n")] == '\0')
            continue;
        /* status | command | edit | expected | comment */
        char *field[5] = {0};
        int nf = 0;
        char *p = line;
        while (nf < 5) {
            field[nf++] = p;
            char *bar = strstr(p, " | ");
            if (bar == NULL)
                break;
            *bar = '\0';
            p = bar + 3;
        }
        if (nf != 5) {
            printf("bad_inputs.txt:%d: %d fields, expected 5 (status | command | edit | "
                   "expected | comment)\n", lineno, nf);
            failures++;
            continue;
        }
        for (int i = 0; i < 5; i++)
            trim(field[i]);
        rows++;
        char dir[320];
        snprintf(dir, sizeof dir, "%s/row%d", work, lineno);
        assert_int_equal(mkdir(dir, 0755), 0);
        if (!prepare(dir, field[2])) {
            printf("bad_inputs.txt:%d: cannot make edit '%s'\n", lineno, field[2]);
            failures++;
            continue;
        }
        const int status = run_in(dir, field[1], got, sizeof got);
        const int want_status = atoi(field[0]);
        unescape(field[3], want);
        size_t gl = strlen(got);
        if (gl > 0 && got[gl - 1] == '\n')
            got[--gl] = '\0';
        if (print) {
            printf("%d | %d | %s\n", lineno, status, got);
            continue;
        }
        size_t wl = strlen(want);
        const bool prefix = wl >= 3 && strcmp(want + wl - 3, "...") == 0;
        const bool text_ok = prefix ? strncmp(got, want, wl - 3) == 0 : strcmp(got, want) == 0;
        char why[128] = "";
        const bool clean = nothing_written(dir, why, sizeof why);
        if (status != want_status || !text_ok || !clean) {
            failures++;
            printf("bad_inputs.txt:%d: %s\n  command:  geardyn %s\n  edit:     %s\n"
                   "  expected: exit %d, stderr %s\"%s\"\n  got:      exit %d, stderr \"%s\"\n%s%s%s",
                   lineno, field[4], field[1], field[2], want_status,
                   prefix ? "starting " : "", want, status, got, clean ? "" : "  written:  ",
                   why, clean ? "" : "\n");
        }
    }
    fclose(t);
    printf("bad_inputs.txt: %d rows in %.2f s, %d failed\n", rows, gd_test_now_s() - t0,
           failures);
    for (size_t i = 0; i < base_count; i++)
        free(base_lines[i]);
    assert_true(rows >= 80);
    assert_int_equal(failures, 0);
}

static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_bad_inputs.XXXXXX");
    return mkdtemp(work) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    return gd_test_remove_dir(work);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_table, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
