/* test_spares.c — files of a replaced folder written over instead of
 * deleted (gd_atomic_file.h, "Spares"; README, Output files):
 * gd_atomic_file_adopt moves a file only when nobody could see it change
 * (another descriptor open on it, a second link, other permissions, a
 * symbolic link: each refused, the file untouched); a block writer over a
 * spare longer and one shorter than what it writes leaves exactly the new
 * bytes in the spare's inode; an aborted one leaves no temporary; the
 * reaper's last queued folder gives its file out once; and
 * `geardyn run --jobs 2` rerun into its own results folder writes the
 * bytes of a run into an empty one.
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* mkdtemp */

#include "gd_test.h"

#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "gd_atomic_file.h"
#include "gd_casedir_reaper.h"

static char *make_dir(void)
{
    char *dir = strdup("/tmp/gd_spares_XXXXXX");
    assert_non_null(mkdtemp(dir));
    return dir;
}

static void write_bytes(const char *path, char c, size_t n)
{
    char *bytes = malloc(n ? n : 1);
    assert_non_null(bytes);
    memset(bytes, c, n);
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(bytes, 1, n, fp), n);
    assert_int_equal(fclose(fp), 0);
    free(bytes);
}

static ino_t inode_of(const char *path)
{
    struct stat sb;
    assert_int_equal(stat(path, &sb), 0);
    return sb.st_ino;
}

static bool exists(const char *path)
{
    struct stat sb;
    return lstat(path, &sb) == 0;
}

/* Whether leases can be taken here (Linux, fs.leases-enable = 1): without
 * them every spare is refused, which the tests below then expect. */
static bool leases_on(void)
{
#if defined(__linux__)
    FILE *fp = fopen("/proc/sys/fs/leases-enable", "r");
    int on = 0;
    if (fp != NULL) {
        on = fgetc(fp) == '1';
        fclose(fp);
    }
    return on;
#else
    return false;
#endif
}

/* Each refusal leaves the spare where it was with its bytes; then, with
 * nothing in the way, it is moved and the descriptor is on its inode. */
static void adopt_refuses_what_could_be_seen(void **state)
{
    (void)state;
    umask(022);
    char *dir = make_dir();
    char old[512], tmp[512], keep[512], link_path[512];
    snprintf(old, sizeof old, "%s/old", dir);
    snprintf(tmp, sizeof tmp, "%s/new", dir);
    assert_int_equal(mkdir(old, 0777), 0);
    assert_int_equal(mkdir(tmp, 0777), 0);
    snprintf(old, sizeof old, "%s/old/response.csv", dir);
    snprintf(tmp, sizeof tmp, "%s/new/response.csv.tmp.1", dir);
    snprintf(keep, sizeof keep, "%s/keep.csv", dir);
    snprintf(link_path, sizeof link_path, "%s/old/link.csv", dir);
    write_bytes(old, 'o', 1000);
    const ino_t ino = inode_of(old);

    /* Open elsewhere: a reader of the old results would see them change. */
    const int reader = open(old, O_RDONLY);
    assert_true(reader >= 0);
    assert_int_equal(gd_atomic_file_adopt(old, tmp), -1);
    assert_true(exists(old) && !exists(tmp));
    close(reader);

    /* A second link: a copy made with `cp -al` would change with it. */
    assert_int_equal(link(old, keep), 0);
    assert_int_equal(gd_atomic_file_adopt(old, tmp), -1);
    assert_true(exists(old) && !exists(tmp));
    assert_int_equal(unlink(keep), 0);

    /* Permissions a new file would not get (0644 under umask 022). */
    assert_int_equal(chmod(old, 0600), 0);
    assert_int_equal(gd_atomic_file_adopt(old, tmp), -1);
    assert_true(exists(old) && !exists(tmp));
    assert_int_equal(chmod(old, 0644), 0);

    /* A symbolic link is not followed. */
    assert_int_equal(symlink("response.csv", link_path), 0);
    assert_int_equal(gd_atomic_file_adopt(link_path, tmp), -1);
    assert_true(exists(old) && !exists(tmp));

    /* Absent. */
    snprintf(keep, sizeof keep, "%s/old/absent.csv", dir);
    assert_int_equal(gd_atomic_file_adopt(keep, tmp), -1);

    size_t n;
    char *bytes = gd_test_read_file(old, &n);
    assert_int_equal(n, 1000);
    assert_int_equal(bytes[0], 'o');
    free(bytes);

    const int fd = gd_atomic_file_adopt(old, tmp);
    if (!leases_on()) {
        assert_int_equal(fd, -1);
    } else {
        assert_true(fd >= 0);
        struct stat sb;
        assert_int_equal(fstat(fd, &sb), 0);
        assert_int_equal(sb.st_ino, ino);
        assert_false(exists(old));
        assert_int_equal(inode_of(tmp), ino);
        close(fd);
    }
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

/* The spare source of the tests: the one file spare_path, once. */
static char spare_path[512];
static int spare_calls;

static int test_spare(const char *name, const char *tmp_path)
{
    spare_calls++;
    if (strcmp(name, "response.csv") != 0 || spare_path[0] == '\0')
        return -1;
    const int fd = gd_atomic_file_adopt(spare_path, tmp_path);
    spare_path[0] = '\0';
    return fd;
}

static void assert_file_is(const char *path, const char *bytes, size_t n)
{
    size_t got;
    char *data = gd_test_read_file(path, &got);
    assert_non_null(data);
    assert_int_equal(got, n);
    assert_memory_equal(data, bytes, n);
    free(data);
}

/* Lines "<k>,<k*k>\n" for k = 0 .. n-1 through a block writer to path,
 * committed or, when not commit, aborted before its finish. A committed
 * file is checked to hold exactly those bytes; their count is returned. */
static size_t write_lines(const char *path, size_t n, bool commit)
{
    gd_atomic_blocks b;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_atomic_blocks_open(&b, path, 64, &err), GD_OK);
    char *all = malloc(n * 24 + 1);
    assert_non_null(all);
    size_t used = 0;
    for (size_t k = 0; k < n; k++) {
        char *at = gd_atomic_blocks_end(&b);
        const int w = snprintf(at, 64, "%zu,%zu\n", k, k * k);
        memcpy(all + used, at, (size_t)w);
        used += (size_t)w;
        assert_int_equal(gd_atomic_blocks_add(&b, (size_t)w, &err), GD_OK);
    }
    if (!commit) {
        gd_atomic_blocks_abort(&b);
        free(all);
        return 0;
    }
    assert_int_equal(gd_atomic_blocks_finish(&b, &err), GD_OK);
    assert_int_equal(gd_atomic_file_commit(&b.file, &err), GD_OK);
    assert_file_is(path, all, used);
    free(all);
    return used;
}

/* The entries of dir but . and .. */
static int entries_in(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

/* Over a spare of 3 MB (longer than the 1.1 MB written: cut at finish)
 * and one of 10 bytes (shorter: grown); an aborted writer leaves no
 * temporary and the spare it took is gone with it; with no source, and
 * for a name the source does not give, a new file. */
static void blocks_write_over_spares(void **state)
{
    (void)state;
    umask(022);
    char *dir = make_dir();
    char path[512], listing[512];
    snprintf(path, sizeof path, "%s/old", dir);
    assert_int_equal(mkdir(path, 0777), 0);
    snprintf(path, sizeof path, "%s/new", dir);
    assert_int_equal(mkdir(path, 0777), 0);
    gd_atomic_file_set_spares(test_spare);
    const bool on = leases_on();

    const size_t sizes[2] = {3u << 20, 10};
    for (int i = 0; i < 2; i++) {
        snprintf(spare_path, sizeof spare_path, "%s/old/response.csv", dir);
        write_bytes(spare_path, 'x', sizes[i]);
        const ino_t ino = inode_of(spare_path);
        snprintf(path, sizeof path, "%s/new/response.csv", dir);
        const size_t n = write_lines(path, 80000, true);
        assert_true(n > 2 * GD_ATOMIC_BLOCK && n < sizes[0]);
        snprintf(listing, sizeof listing, "%s/old/response.csv", dir);
        assert_true(on ? inode_of(path) == ino && !exists(listing)
                       : inode_of(path) != ino && exists(listing));
        if (!on)
            assert_int_equal(unlink(listing), 0);
    }

    /* Aborted over a spare: neither the temporary nor the spare is left. */
    snprintf(spare_path, sizeof spare_path, "%s/old/response.csv", dir);
    write_bytes(spare_path, 'y', 5000);
    snprintf(path, sizeof path, "%s/new/again/response.csv", dir);
    snprintf(listing, sizeof listing, "%s/new/again", dir);
    assert_int_equal(mkdir(listing, 0777), 0);
    (void)write_lines(path, 1000, false);
    assert_int_equal(entries_in(listing), 0);
    snprintf(listing, sizeof listing, "%s/old/response.csv", dir);
    assert_int_equal(exists(listing), !on);

    /* A name the source does not give, and no source: new files. */
    spare_calls = 0;
    snprintf(spare_path, sizeof spare_path, "%s/old/response.csv", dir);
    write_bytes(spare_path, 'z', 100);
    snprintf(path, sizeof path, "%s/new/spectrum.csv", dir);
    (void)write_lines(path, 10, true);
    assert_int_equal(spare_calls, 1);
    gd_atomic_file_set_spares(NULL);
    snprintf(path, sizeof path, "%s/new/response.csv", dir);
    (void)write_lines(path, 10, true);
    assert_int_equal(spare_calls, 1);
    assert_true(exists(spare_path));
    spare_path[0] = '\0';
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

/* Through the reaper's queue (gd_casedir_reaper.h): a replaced folder
 * queued last gives its response.csv to the next block writer of that
 * name, once; the folder is gone by the end. The thread deletes the
 * queue from its oldest end, so 40 folders are queued at once before it
 * to keep the thread busy meanwhile (a writer taking from the oldest end
 * would find their files missing); should the thread still reach the
 * last one first (the test thread stalled for milliseconds), the
 * attempt is repeated, up to 5. */
static void reaper_gives_spares(void **state)
{
    (void)state;
    umask(022);
    char *dir = make_dir();
    char old[512], final_path[512], path[600];
    gd_casedir_reaper_begin();
    bool taken = false;
    int attempt = 0;
    for (; attempt < 5 && !taken; attempt++) {
        /* Every folder made first, then all queued at once. */
        for (int k = 0; k < 40; k++) {
            snprintf(old, sizeof old, "%s/.d%d.old-%ld-%d", dir, k, (long)getpid(), attempt);
            assert_int_equal(mkdir(old, 0777), 0);
            snprintf(path, sizeof path, "%s/params.json", old);
            write_bytes(path, '{', 100);
        }
        snprintf(old, sizeof old, "%s/.a.old-%ld-%d", dir, (long)getpid(), attempt);
        assert_int_equal(mkdir(old, 0777), 0);
        snprintf(path, sizeof path, "%s/response.csv", old);
        write_bytes(path, 'x', 1u << 20);
        const ino_t ino = inode_of(path);
        for (int k = 0; k < 40; k++) {
            snprintf(old, sizeof old, "%s/.d%d.old-%ld-%d", dir, k, (long)getpid(), attempt);
            snprintf(final_path, sizeof final_path, "%s/d%d", dir, k);
            assert_true(gd_casedir_reaper_take(old, final_path));
        }
        snprintf(old, sizeof old, "%s/.a.old-%ld-%d", dir, (long)getpid(), attempt);
        snprintf(final_path, sizeof final_path, "%s/a", dir);
        assert_true(gd_casedir_reaper_take(old, final_path));

        snprintf(path, sizeof path, "%s/t%d", dir, attempt);
        assert_int_equal(mkdir(path, 0777), 0);
        snprintf(path, sizeof path, "%s/t%d/response.csv", dir, attempt);
        (void)write_lines(path, 30000, true);
        taken = inode_of(path) == ino;
        if (taken) {
            /* Given out once: the next writer of the name gets a new file. */
            snprintf(path, sizeof path, "%s/t%d/again", dir, attempt);
            assert_int_equal(mkdir(path, 0777), 0);
            snprintf(path, sizeof path, "%s/t%d/again/response.csv", dir, attempt);
            (void)write_lines(path, 100, true);
            assert_true(inode_of(path) != ino);
        }
    }
    gd_casedir_reaper_end();
    printf("reaper_gives_spares: %s\n",
           !taken ? "not taken" : attempt == 1 ? "taken at the first try" : "taken at a later try");
    assert_int_equal(taken, leases_on());
    /* Only the writers' folders are left. */
    DIR *d = opendir(dir);
    assert_non_null(d);
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        assert_true(e->d_name[0] == 't' || strcmp(e->d_name, ".") == 0
                    || strcmp(e->d_name, "..") == 0);
    closedir(d);
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

/* examples/paper.ini (six cases) run at --jobs 2 into A and B, then into
 * A twice more: A's files are B's bytes each time, whichever of them went
 * over a replaced folder's files. One lane a thread (GD_BATCH_LANES=1),
 * so that each thread's later cases start after its earlier ones were
 * committed. How many went over one is printed (it depends on when the
 * deleting thread reaches each old folder: 2-7 a rerun in 38 runs of
 * this test, under ASan and with both vCPUs busy too); with leases, at
 * least one over the two reruns, so that the run's own writers are seen
 * to take spares. */
static void rerun_writes_the_same_bytes(void **state)
{
    (void)state;
    char *dir = make_dir();
    char cmd[2048];
    const char *ids[] = {"helix-10",   "helix-18",   "helix-25",
                         "torque-100", "torque-200", "torque-300"};
    snprintf(cmd, sizeof cmd,
             "'%s' run '%s/examples/paper.ini' --out '%s/b' --jobs 2 --quiet && "
             "'%s' run '%s/examples/paper.ini' --out '%s/a' --jobs 2 --quiet",
             GD_GEARDYN_EXE, GD_SOURCE_DIR, dir, GD_GEARDYN_EXE, GD_SOURCE_DIR, dir);
    assert_int_equal(system(cmd), 0);
    int reused_in_all = 0;
    for (int rerun = 0; rerun < 2; rerun++) {
        ino_t before[12];
        char a[600], b[600];
        for (int i = 0; i < 12; i++) {
            snprintf(a, sizeof a, "%s/a/%s/%s", dir, ids[i / 2],
                     i % 2 ? "spectrum.csv" : "response.csv");
            before[i] = inode_of(a);
        }
        snprintf(cmd, sizeof cmd,
                 "GD_BATCH_LANES=1 '%s' run '%s/examples/paper.ini' --out '%s/a' --jobs 2 "
                 "--quiet",
                 GD_GEARDYN_EXE, GD_SOURCE_DIR, dir);
        assert_int_equal(system(cmd), 0);
        int reused = 0;
        for (int i = 0; i < 6; i++) {
            snprintf(a, sizeof a, "%s/a", dir);
            snprintf(b, sizeof b, "%s/b", dir);
            gd_test_assert_same_case_files(a, b, ids[i]);
            for (int k = 0; k < 2; k++) {
                snprintf(a, sizeof a, "%s/a/%s/%s", dir, ids[i],
                         k ? "spectrum.csv" : "response.csv");
                const ino_t now = inode_of(a);
                for (int j = 0; j < 12; j++)
                    reused += now == before[j];
            }
        }
        printf("rerun %d: %d of 12 response.csv and spectrum.csv over a replaced one\n",
               rerun + 1, reused);
        reused_in_all += reused;
        snprintf(a, sizeof a, "%s/a", dir);
        assert_int_equal(entries_in(a), 6);   /* no hidden old folder left */
    }
    assert_int_equal(reused_in_all > 0, leases_on());
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(adopt_refuses_what_could_be_seen),
        cmocka_unit_test(blocks_write_over_spares),
        cmocka_unit_test(reaper_gives_spares),
        cmocka_unit_test(rerun_writes_the_same_bytes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
