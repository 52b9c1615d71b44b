/* test_faults.c — `geardyn run` under injected failures (tests/fault/gd_fault.c):
 * a run of two short cases is made once without a fault to count geardyn's
 * allocations or I/O calls, then once with the N-th one failing for every
 * N from 1 to the count in steps of STRIDE (and the last N), into a fresh
 * OUT and into an OUT that holds the folders of an earlier run. Each run
 * (and the first call of every distinct call stack, so that a sparse
 * stride still fails each call site once; gd_fault.c's GD_FAULT_SITES)
 * must
 *   - exit with 0, 1 or 2, never by a signal, an abort or a sanitizer
 *     report (LeakSanitizer on: a leak on an error path exits 86);
 *   - print nothing on stdout, and on stderr exactly: nothing (exit 0);
 *     one line "geardyn: ID: not written: WHY" per failed case and then
 *     "geardyn: K of 2 cases failed" (exit 1); one line (exit 2); every line
 *     printable, ending in '\n', with no "nan", "(null)" or "Success" (an
 *     errno lost on the way);
 *   - leave every case folder whole: a case that was not reported failed is
 *     byte for byte the reference run's, a failed one is absent (fresh
 *     OUT) or byte for byte the earlier run's (that OUT), and OUT holds no
 *     temporary (.ID.tmp-*, .ID.old-*) and nothing else.
 * Exit 0 after an injected failure is right only when geardyn absorbed it
 * (a mkdir of a folder that exists, say): then both folders must be the
 * reference's, which a silently lost write could not give.
 *
 * usage: test_faults alloc|io STRIDE [alternate]
 * (alternate: each N into one of the two OUTs in turn, not both)
 */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "gd_test.h"

#define NCASES 2
static const char *const ids[NCASES] = {"h10", "h25"};
static const char *const files[] = {"modes.json", "params.json", "response.csv", "spectrum.csv",
                                    "summary.json"};
#define NFILES (sizeof files / sizeof files[0])

static char work[256], ini[512];
static int failures;

static void bad(unsigned long n, const char *variant, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "FAIL N=%lu (%s): ", n, variant);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    failures++;
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap + 1);
    size_t k;
    while (buf != NULL && (k = fread(buf + n, 1, cap - n, f)) > 0) {
        n += k;
        if (n == cap) {
            cap *= 2;
            char *b = realloc(buf, cap + 1);
            if (b == NULL)
                free(buf);
            buf = b;
        }
    }
    fclose(f);
    if (buf == NULL) {
        fprintf(stderr, "test_faults: out of memory reading %s\n", path);
        exit(1);
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

/* The case file: examples/paper.ini without its studies at t_end 0.05 s,
 * and a study of two cases (the helix study's 10 and 25 deg). */
static void write_case_file(void)
{
    FILE *out = fopen(ini, "w");
    if (out == NULL ||
        gd_test_write_short_case(out, GD_SOURCE_DIR "/examples/paper.ini", "0.05", "0.025") != 0) {
        fprintf(stderr, "test_faults: cannot read paper.ini or write %s\n", ini);
        exit(1);
    }
    fputs("[study helix]\npair.helix_angle_deg = 10, 25\n"
          "stiffness.mean_N_per_m = 5.2e8, 4.7e8\nstiffness.amplitude_N_per_m = 1.8e8, 0.9e8\n"
          "ids = h10, h25\n",
          out);
    if (fclose(out) != 0)
        exit(1);
}

typedef struct {
    int status;   /* exit status; -1 - signal number when killed */
    char *out, *err;
    size_t out_len, err_len;
    unsigned long alloc, io, injected;
} run_result;

static void result_free(run_result *r)
{
    free(r->out);
    free(r->err);
}

/* geardyn_faulty run INI --out OUT --quiet --jobs 1 [--stride STRIDE], with
 * GD_FAULT_<kind>=n (n 0: none). */
static const char *sites_path;   /* the reference run's GD_FAULT_SITES */

static run_result run_faulty(const char *kind, unsigned long n, const char *out,
                             const char *stride)
{
    char outf[300], errf[300], cntf[300];
    snprintf(outf, sizeof outf, "%s/stdout", work);
    snprintf(errf, sizeof errf, "%s/stderr", work);
    snprintf(cntf, sizeof cntf, "%s/count", work);
    unlink(cntf);
    pid_t pid = fork();
    if (pid == 0) {
        int fo = open(outf, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int fe = open(errf, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fo < 0 || fe < 0 || dup2(fo, 1) < 0 || dup2(fe, 2) < 0)
            _exit(125);
        char var[64], val[32];
        snprintf(var, sizeof var, "GD_FAULT_%s", strcmp(kind, "alloc") == 0 ? "ALLOC" : "IO");
        snprintf(val, sizeof val, "%lu", n);
        if (n > 0)
            setenv(var, val, 1);
        setenv("GD_FAULT_COUNT", cntf, 1);
        if (sites_path != NULL)
            setenv("GD_FAULT_SITES", sites_path, 1);
        /* A leak is a failure with its own status; abort_on_error off so
         * that the report is read, not a core. */
        setenv("ASAN_OPTIONS", "detect_leaks=1:exitcode=86:abort_on_error=0", 1);
        setenv("UBSAN_OPTIONS", "halt_on_error=1:exitcode=87:print_stacktrace=1", 1);
        /* --jobs 1: the N-th call is counted on one thread, so that every
         * run takes the reference run's calls in the same order (the
         * counters of gd_fault.c are not meant for several threads). */
        char *argv[] = {(char *)GD_FAULTY_EXE, (char *)"run", ini, (char *)"--out", (char *)out,
                        (char *)"--quiet", (char *)"--jobs", (char *)"1", (char *)"--stride",
                        (char *)stride, NULL};
        if (stride == NULL)
            argv[8] = NULL;
        execv(GD_FAULTY_EXE, argv);
        _exit(126);
    }
    int ws;
    run_result r = {0};
    if (pid < 0 || waitpid(pid, &ws, 0) != pid) {
        fprintf(stderr, "test_faults: cannot run %s: %s\n", GD_FAULTY_EXE, strerror(errno));
        exit(1);
    }
    r.status = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1 - WTERMSIG(ws);
    r.out = slurp(outf, &r.out_len);
    r.err = slurp(errf, &r.err_len);
    size_t len;
    char *cnt = slurp(cntf, &len);
    if (cnt != NULL)
        sscanf(cnt, "alloc %lu\nio %lu\ninjected %lu", &r.alloc, &r.io, &r.injected);
    free(cnt);
    if (r.out == NULL || r.err == NULL) {
        fprintf(stderr, "test_faults: the run's stdout/stderr are missing\n");
        exit(1);
    }
    return r;
}

/* Whether folders a and b hold the same five files, byte for byte, and
 * nothing else (b: a reference known to). Why not, into why. */
static bool same_folder(const char *a, const char *b, char *why, size_t cap)
{
    DIR *d = opendir(a);
    if (d == NULL) {
        snprintf(why, cap, "%s is missing", a);
        return false;
    }
    struct dirent *e;
    size_t n = 0;
    bool ok = true;
    while (ok && (e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        bool known = false;
        for (size_t i = 0; i < NFILES; i++)
            known |= strcmp(e->d_name, files[i]) == 0;
        if (!known) {
            snprintf(why, cap, "%s/%s is not a case file", a, e->d_name);
            ok = false;
        }
        n++;
    }
    closedir(d);
    if (ok && n != NFILES) {
        snprintf(why, cap, "%s holds %zu files, not %zu", a, n, NFILES);
        ok = false;
    }
    for (size_t i = 0; ok && i < NFILES; i++) {
        char pa[700], pb[700];
        snprintf(pa, sizeof pa, "%s/%s", a, files[i]);
        snprintf(pb, sizeof pb, "%s/%s", b, files[i]);
        size_t la = 0, lb = 0;
        char *ta = slurp(pa, &la), *tb = slurp(pb, &lb);
        if (ta == NULL || tb == NULL || la != lb || memcmp(ta, tb, la) != 0) {
            snprintf(why, cap, "%s differs from %s", pa, pb);
            ok = false;
        }
        free(ta);
        free(tb);
    }
    return ok;
}

static void remove_tree(const char *dir)
{
    if (access(dir, F_OK) == 0 && gd_test_remove_dir(dir) != 0)
        exit(1);
}

/* Copies the case folders of from (one level of folders of files) to to. */
static void copy_out(const char *from, const char *to)
{
    if (mkdir(to, 0777) != 0)
        exit(1);
    for (int c = 0; c < NCASES; c++) {
        char df[600], dt[600];
        snprintf(df, sizeof df, "%s/%s", from, ids[c]);
        snprintf(dt, sizeof dt, "%s/%s", to, ids[c]);
        if (mkdir(dt, 0777) != 0)
            exit(1);
        for (size_t i = 0; i < NFILES; i++) {
            char pf[700], pt[700];
            snprintf(pf, sizeof pf, "%s/%s", df, files[i]);
            snprintf(pt, sizeof pt, "%s/%s", dt, files[i]);
            size_t len;
            char *t = slurp(pf, &len);
            FILE *f = fopen(pt, "wb");
            if (t == NULL || f == NULL || fwrite(t, 1, len, f) != len || fclose(f) != 0)
                exit(1);
            free(t);
        }
    }
}

/* The stderr of a run against its exit status; failed[c]: case c was
 * reported not written. */
static void check_messages(unsigned long n, const char *variant, const run_result *r,
                           bool failed[NCASES])
{
    for (int c = 0; c < NCASES; c++)
        failed[c] = false;
    if (r->out_len != 0)
        bad(n, variant, "stdout is not empty: %.200s", r->out);
    if (r->err_len > 0 && r->err[r->err_len - 1] != '\n')
        bad(n, variant, "stderr does not end in a newline: %.400s", r->err);
    int lines = 0, not_written = 0;
    unsigned long reported = 0, total = 0;
    bool summary_last = false, nothing_solved = false;
    for (const char *p = r->err; *p != '\0';) {
        const char *nl = strchr(p, '\n');
        size_t len = nl != NULL ? (size_t)(nl - p) : strlen(p);
        char line[2048];
        snprintf(line, sizeof line, "%.*s", (int)len, p);
        p += len + (nl != NULL);
        lines++;
        if (len == 0)
            bad(n, variant, "an empty line on stderr");
        for (size_t i = 0; i < len; i++)
            if ((unsigned char)line[i] < 0x20 || (unsigned char)line[i] > 0x7e) {
                bad(n, variant, "a non-printable byte 0x%02x on stderr: %s",
                     (unsigned char)line[i], line);
                break;
            }
        if (strstr(line, "nan") != NULL || strstr(line, "(null)") != NULL
            || strstr(line, "Success") != NULL)
            bad(n, variant, "a garbled message: %s", line);
        summary_last = false;
        int c;
        for (c = 0; c < NCASES; c++) {
            char head[64];
            snprintf(head, sizeof head, "geardyn: %s: not written: ", ids[c]);
            if (strncmp(line, head, strlen(head)) == 0 && len > strlen(head)) {
                failed[c] = true;
                not_written++;
                break;
            }
        }
        if (c < NCASES)
            continue;
        char tail;
        if (sscanf(line, "geardyn: %lu of %lu cases failed%c", &reported, &total, &tail) == 2)
            summary_last = true;
        else if (r->status == 1 && lines == 1 && strncmp(line, "geardyn run: ", 13) == 0
                 && strstr(line, ": nothing solved") != NULL) {
            /* the run failed before any case: every case as it was */
            nothing_solved = true;
            for (int k = 0; k < NCASES; k++)
                failed[k] = true;
        } else if (r->status != 2)
            bad(n, variant, "an unexpected line on stderr: %s", line);
    }
    if (r->status == 0 && lines != 0)
        bad(n, variant, "exit 0 with %d lines on stderr: %.400s", lines, r->err);
    if (r->status == 1 && !(nothing_solved && lines == 1)
        && !(summary_last && not_written >= 1 && (unsigned long)not_written == reported
             && total == NCASES && lines == not_written + 1))
        bad(n, variant, "exit 1 without one line per failed case and the count: %.800s", r->err);
    if (r->status == 2 && lines != 1)
        bad(n, variant, "exit 2 with %d lines on stderr (one expected): %.800s", lines, r->err);
}

/* OUT after a run: every case folder whole (ref's, or old's when the case
 * failed; absent when it failed and old is NULL), no other entry. */
static void check_out(unsigned long n, const char *variant, const char *out, const char *ref,
                      const char *old, const run_result *r, const bool failed[NCASES])
{
    DIR *d = opendir(out);
    if (d == NULL) {
        if (old != NULL || r->status == 0)
            bad(n, variant, "%s is missing", out);
        return;
    }
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        bool known = false;
        for (int c = 0; c < NCASES; c++)
            known |= strcmp(e->d_name, ids[c]) == 0;
        if (!known)
            bad(n, variant, "%s/%s left behind", out, e->d_name);
    }
    closedir(d);
    for (int c = 0; c < NCASES; c++) {
        char got[600], want[600], why[1600];
        snprintf(got, sizeof got, "%s/%s", out, ids[c]);
        const bool kept_old = r->status == 2 || failed[c];
        if (kept_old && old == NULL) {
            if (access(got, F_OK) == 0)
                bad(n, variant, "%s exists though the case was not written", got);
            continue;
        }
        snprintf(want, sizeof want, "%s/%s", kept_old ? old : ref, ids[c]);
        if (!same_folder(got, want, why, sizeof why))
            bad(n, variant, "%s: %s", kept_old ? "not the old folder" : "not the new folder",
                 why);
    }
}

int main(int argc, char **argv)
{
    if (argc < 3 || (strcmp(argv[1], "alloc") != 0 && strcmp(argv[1], "io") != 0)) {
        fprintf(stderr, "usage: test_faults alloc|io STRIDE [alternate]\n");
        return 2;
    }
    const char *kind = argv[1];
    const unsigned long stride = strtoul(argv[2], NULL, 10);
    snprintf(work, sizeof work, "/tmp/gd_fault_%s_XXXXXX", kind);
    if (stride == 0 || mkdtemp(work) == NULL)
        return 2;
    snprintf(ini, sizeof ini, "%s/case.ini", work);
    write_case_file();
    char ref[300], old[300], out[300];
    snprintf(ref, sizeof ref, "%s/ref", work);
    snprintf(old, sizeof old, "%s/old", work);
    snprintf(out, sizeof out, "%s/out", work);

    /* The reference (and the count), then the earlier run at another
     * stride (other bytes in three of the five files). */
    char sites[300];
    snprintf(sites, sizeof sites, "%s/sites", work);
    sites_path = sites;
    const double t0 = gd_test_now_s();
    run_result r = run_faulty(kind, 0, ref, NULL);
    const double t_run = gd_test_now_s() - t0;
    sites_path = NULL;
    bool failed[NCASES];
    check_messages(0, "reference", &r, failed);
    check_out(0, "reference", ref, ref, NULL, &r, failed);
    const unsigned long count = strcmp(kind, "alloc") == 0 ? r.alloc : r.io;
    if (r.status != 0 || r.injected != 0 || count == 0) {
        fprintf(stderr, "test_faults: the reference run: exit %d, %lu calls counted: %s\n",
                r.status, count, r.err);
        return 1;
    }
    result_free(&r);
    r = run_faulty(kind, 0, old, "4");
    check_messages(0, "earlier run", &r, failed);
    if (r.status != 0)
        return 1;
    result_free(&r);
    char why[1600];
    if (same_folder(old, ref, why, sizeof why)) {
        fprintf(stderr, "test_faults: the earlier run equals the reference\n");
        return 1;
    }
    /* The N to fail: 1, 1 + STRIDE, ..., the last, and the first call of
     * each distinct stack. */
    bool *pick = calloc(count + 1, 1);
    unsigned long long *seen = calloc(count, sizeof *seen);
    size_t nseen = 0, distinct = 0;
    FILE *sf = fopen(sites, "r");
    if (pick == NULL || seen == NULL || sf == NULL)
        return 1;
    char line[64], want = strcmp(kind, "alloc") == 0 ? 'a' : 'i';
    unsigned long k = 0;
    while (fgets(line, sizeof line, sf) != NULL) {
        char c;
        unsigned long long h;
        if (sscanf(line, "%c %llx", &c, &h) != 2 || c != want)
            continue;
        k++;
        size_t j = 0;
        while (j < nseen && seen[j] != h)
            j++;
        if (j == nseen && k <= count) {
            seen[nseen++] = h;
            pick[k] = true;
            distinct++;
        }
    }
    fclose(sf);
    free(seen);
    if (k != count) {
        fprintf(stderr, "test_faults: %lu calls in the sites file, %lu counted\n", k, count);
        return 1;
    }
    for (unsigned long n = 1; n <= count; n += stride)
        pick[n] = true;
    pick[count] = true;
    unsigned long picked = 0;
    for (unsigned long n = 1; n <= count; n++)
        picked += pick[n];
    printf("test_faults %s: %lu calls in a run of %d cases (%.3f s) from %zu distinct stacks; "
           "failing %lu of them (every %lu-th and the first of each stack)\n",
           kind, count, NCASES, t_run, distinct, picked, stride);
    fflush(stdout);

    const bool alternate = argc > 3 && strcmp(argv[3], "alternate") == 0;
    unsigned long runs = 0, exits[3] = {0, 0, 0}, picks = 0;
    for (unsigned long n = 1; n <= count; n++) {
        if (!pick[n])
            continue;
        picks++;
        for (int v = alternate ? (int)(picks % 2) : 0; v < (alternate ? (int)(picks % 2) + 1 : 2);
             v++) {
            const char *variant = v == 0 ? "fresh OUT" : "OUT of an earlier run";
            remove_tree(out);
            if (v == 1)
                copy_out(old, out);
            r = run_faulty(kind, n, out, NULL);
            runs++;
            if (r.status < 0 || r.status > 2) {
                bad(n, variant, "exit %d (%s): %.2000s", r.status,
                     r.status == 86 ? "a leak" : r.status < 0 ? "a signal" : "?", r.err);
                result_free(&r);
                continue;
            }
            exits[r.status]++;
            if (r.injected != 1)
                bad(n, variant, "%lu failures injected, not 1 (the run took another path)",
                     r.injected);
            check_messages(n, variant, &r, failed);
            check_out(n, variant, out, ref, v == 1 ? old : NULL, &r, failed);
            result_free(&r);
        }
        if (failures > 0)
            break;
    }
    free(pick);
    printf("test_faults %s: %lu runs: %lu exit 0 (absorbed), %lu exit 1, %lu exit 2; %d "
           "failures\n",
           kind, runs, exits[0], exits[1], exits[2], failures);
    if (failures == 0)
        remove_tree(work);
    else
        fprintf(stderr, "test_faults: the files are kept in %s\n", work);
    return failures == 0 ? 0 : 1;
}
