/* test_kill.c — `geardyn run` killed with SIGKILL (README, "Output files":
 * a case folder is committed whole). The six cases of examples/paper.ini
 * (its two studies, 1 s each) run into OUT; the run is killed when the first
 * temporary folder appears and when the k-th case folder is committed
 * (k = 1..5), polling OUT every 0.2 ms. After each kill
 *   - every case folder in OUT is byte for byte the one a whole run writes,
 *   - every other entry is a temporary (.ID.tmp-PID-N, .ID.old-PID-N) of the
 *     killed pid,
 * and a second run over the same OUT exits 0, removes the temporaries and
 * leaves all six folders whole. Then the same over an OUT holding an
 * earlier run's folders (--stride 16: other bytes), killed when the k-th
 * folder has been replaced: each folder is the earlier run's or the new
 * run's, whole, or (killed between the two renames of a replacement) absent
 * with the earlier one whole aside as .ID.old-PID-N, which the second run
 * puts back before it replaces it.
 */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "gd_test.h"

#define NCASES 6
static const char *const ids[NCASES] = {"helix-10",   "helix-18",   "helix-25",
                                        "torque-100", "torque-200", "torque-300"};
static const char *const files[] = {"modes.json", "params.json", "response.csv", "spectrum.csv",
                                    "summary.json"};
#define NFILES (sizeof files / sizeof files[0])

static char work[256], ini[512], ref[512], old[512];

static pid_t spawn_run(const char *out, const char *stride)
{
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int fd = open("/dev/null", O_WRONLY);
        if (fd < 0 || dup2(fd, 1) < 0 || dup2(fd, 2) < 0)
            _exit(125);
        char *argv[] = {(char *)GD_GEARDYN_EXE, (char *)"run", ini, (char *)"--out", (char *)out,
                        (char *)"--quiet", (char *)"--stride", (char *)stride, NULL};
        if (stride == NULL)
            argv[6] = NULL;
        execv(GD_GEARDYN_EXE, argv);
        _exit(126);
    }
    return pid;
}

static int wait_exit(pid_t pid)
{
    int ws;
    assert_int_equal(waitpid(pid, &ws, 0), pid);
    return WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
}

static void run_whole(const char *out, const char *stride)
{
    assert_int_equal(wait_exit(spawn_run(out, stride)), 0);
}

/* Whether folder a holds exactly the five files of folder b, byte for byte. */
static bool same_folder(const char *a, const char *b)
{
    DIR *d = opendir(a);
    if (d == NULL)
        return false;
    size_t n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        n += e->d_name[0] != '.';
    closedir(d);
    if (n != NFILES)
        return false;
    for (size_t i = 0; i < NFILES; i++) {
        char pa[800], pb[800];
        snprintf(pa, sizeof pa, "%s/%s", a, files[i]);
        snprintf(pb, sizeof pb, "%s/%s", b, files[i]);
        if (!gd_test_same_file(pa, pb))
            return false;
    }
    return true;
}

static int case_index(const char *name)
{
    for (int c = 0; c < NCASES; c++)
        if (strcmp(name, ids[c]) == 0)
            return c;
    return -1;
}

/* ".ID.KIND-PID-N" with PID = pid: the case index, else -1. */
static int temporary_of(const char *name, long pid, char *kind)
{
    for (int c = 0; c < NCASES; c++) {
        for (int k = 0; k < 2; k++) {
            char head[128];
            int len = snprintf(head, sizeof head, ".%s.%s-%ld-", ids[c], k ? "old" : "tmp", pid);
            if (strncmp(name, head, (size_t)len) == 0 && name[len] >= '0' && name[len] <= '9') {
                *kind = k ? 'o' : 't';
                return c;
            }
        }
    }
    return -1;
}

typedef struct {
    int committed;           /* case folders present */
    int temporaries;         /* .ID.tmp-* of any pid */
    int replaced;            /* case folders whose inode is not inode[c] */
} out_state;

static out_state look(const char *out, const ino_t inode[NCASES])
{
    out_state s = {0, 0, 0};
    DIR *d = opendir(out);
    if (d == NULL)
        return s;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        int c = case_index(e->d_name);
        if (c >= 0) {
            s.committed++;
            char p[800];
            struct stat sb;
            snprintf(p, sizeof p, "%s/%s", out, e->d_name);
            if (inode != NULL && lstat(p, &sb) == 0 && sb.st_ino != inode[c])
                s.replaced++;
        } else if (strstr(e->d_name, ".tmp-") != NULL) {
            s.temporaries++;
        }
    }
    closedir(d);
    return s;
}

/* OUT after the kill of pid: each case folder new-whole (or old-whole when
 * earlier != NULL), each other entry a temporary of pid; an absent folder
 * is allowed only fresh, or with the earlier one aside whole. Returns the
 * number of new-whole folders. */
static int check_after_kill(const char *out, long pid, const char *earlier)
{
    bool present[NCASES] = {false}, aside[NCASES] = {false};
    int fresh = 0;
    DIR *d = opendir(out);
    assert_non_null(d);
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        char p[800], w[800];
        snprintf(p, sizeof p, "%s/%s", out, e->d_name);
        int c = case_index(e->d_name);
        if (c >= 0) {
            present[c] = true;
            snprintf(w, sizeof w, "%s/%s", ref, ids[c]);
            bool is_new = same_folder(p, w);
            snprintf(w, sizeof w, "%s/%s", earlier != NULL ? earlier : ref, ids[c]);
            if (!is_new && !same_folder(p, w)) {
                fprintf(stderr, "test_kill: %s is neither the new nor the old folder whole\n", p);
                fail();
            }
            fresh += is_new;
            continue;
        }
        char kind = 0;
        c = temporary_of(e->d_name, pid, &kind);
        if (c < 0) {
            fprintf(stderr, "test_kill: %s is not a temporary of the killed pid %ld\n", p, pid);
            fail();
        }
        if (kind == 'o') {
            snprintf(w, sizeof w, "%s/%s", earlier != NULL ? earlier : ref, ids[c]);
            assert_non_null(earlier);
            aside[c] = same_folder(p, w);
        }
    }
    closedir(d);
    for (int c = 0; c < NCASES; c++)
        if (!present[c] && earlier != NULL && !aside[c]) {
            fprintf(stderr, "test_kill: %s/%s is gone and not aside whole\n", out, ids[c]);
            fail();
        }
    return fresh;
}

/* The second run over out: exit 0, no temporary left, all six new-whole. */
static void check_rerun(const char *out)
{
    run_whole(out, NULL);
    DIR *d = opendir(out);
    assert_non_null(d);
    struct dirent *e;
    int n = 0;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        int c = case_index(e->d_name);
        if (c < 0) {
            fprintf(stderr, "test_kill: %s/%s left after the second run\n", out, e->d_name);
            fail();
        }
        char p[800], w[800];
        snprintf(p, sizeof p, "%s/%s", out, e->d_name);
        snprintf(w, sizeof w, "%s/%s", ref, ids[c]);
        assert_true(same_folder(p, w));
        n++;
    }
    closedir(d);
    assert_int_equal(n, NCASES);
}

/* 1 when the kill landed; 0 when the run had finished first (exit 0). */
static int assert_killed(pid_t pid)
{
    int st = wait_exit(pid);
    assert_true(st == -1 || st == 0);
    if (st == 0)
        printf("test_kill: the run finished before the kill\n");
    return st == -1;
}

static void pause_briefly(void)
{
    struct timespec ts = {0, 200000};
    nanosleep(&ts, NULL);
}

static void setup_files(void)
{
    if (work[0] != '\0')
        return;
    snprintf(work, sizeof work, "/tmp/gd_kill_XXXXXX");
    assert_non_null(mkdtemp(work));
    snprintf(ini, sizeof ini, "%s/case.ini", work);
    FILE *in = fopen(GD_SOURCE_DIR "/examples/paper.ini", "r");
    FILE *out = fopen(ini, "w");
    assert_non_null(in);
    assert_non_null(out);
    char line[512];
    while (fgets(line, sizeof line, in) != NULL && strncmp(line, "[sensitivity", 12) != 0)
        fputs(line, out);
    fclose(in);
    assert_int_equal(fclose(out), 0);
    snprintf(ref, sizeof ref, "%s/ref", work);
    snprintf(old, sizeof old, "%s/old", work);
    double t0 = gd_test_now_s();
    run_whole(ref, NULL);
    printf("test_kill: a whole run of %d cases takes %.3f s\n", NCASES, gd_test_now_s() - t0);
    run_whole(old, "16");
    char a[800], b[800];
    snprintf(a, sizeof a, "%s/%s", ref, ids[0]);
    snprintf(b, sizeof b, "%s/%s", old, ids[0]);
    assert_false(same_folder(a, b));
}

static void kill_fresh(void **state)
{
    (void)state;
    setup_files();
    char out[600];
    snprintf(out, sizeof out, "%s/out", work);
    int landed = 0;
    for (int k = 0; k < NCASES; k++) {
        assert_true(access(out, F_OK) != 0 || gd_test_remove_dir(out) == 0);
        pid_t pid = spawn_run(out, NULL);
        /* k = 0: the first temporary; else the k-th committed folder. */
        out_state s;
        do {
            pause_briefly();
            s = look(out, NULL);
        } while (k == 0 ? s.temporaries == 0 && s.committed == 0 : s.committed < k);
        assert_int_equal(kill(pid, SIGKILL), 0);
        landed += assert_killed(pid);
        int whole = check_after_kill(out, (long)pid, NULL);
        out_state after = look(out, NULL);
        printf("test_kill: fresh OUT, killed at %s %d: %d folders whole, %d temporaries\n",
               k == 0 ? "temporary" : "folder", k, whole, after.temporaries);
        assert_true(whole >= k);
        check_rerun(out);
    }
    assert_true(landed >= NCASES - 1);   /* the kills, not finished runs, were tested */
}

static void copy_tree(const char *from, const char *to)
{
    char cmd[1400];
    snprintf(cmd, sizeof cmd, "cp -a '%s' '%s'", from, to);
    assert_int_equal(system(cmd), 0);
}

static void kill_over_earlier(void **state)
{
    (void)state;
    setup_files();
    char out[600];
    snprintf(out, sizeof out, "%s/out_old", work);
    int landed = 0;
    for (int k = 1; k < NCASES; k++) {
        assert_true(access(out, F_OK) != 0 || gd_test_remove_dir(out) == 0);
        copy_tree(old, out);
        ino_t inode[NCASES];
        for (int c = 0; c < NCASES; c++) {
            char p[800];
            struct stat sb;
            snprintf(p, sizeof p, "%s/%s", out, ids[c]);
            assert_int_equal(lstat(p, &sb), 0);
            inode[c] = sb.st_ino;
        }
        pid_t pid = spawn_run(out, NULL);
        out_state s;
        do {
            pause_briefly();
            s = look(out, inode);
        } while (s.replaced < k);
        assert_int_equal(kill(pid, SIGKILL), 0);
        landed += assert_killed(pid);
        int whole = check_after_kill(out, (long)pid, old);
        printf("test_kill: earlier OUT, killed at replacement %d: %d folders new, the others "
               "old\n",
               k, whole);
        assert_true(whole >= k);
        check_rerun(out);
    }
    assert_true(landed >= NCASES - 2);
}

static int teardown(void **state)
{
    (void)state;
    return work[0] != '\0' ? gd_test_remove_dir(work) : 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(kill_fresh),
        cmocka_unit_test(kill_over_earlier),
    };
    return cmocka_run_group_tests(tests, NULL, teardown);
}
