/* gd_casedir.c — a case folder written into a temporary sibling and
 * renamed into place whole (rules in gd_casedir.h; POSIX: opendir, lstat,
 * rename(2), rmdir, kill(pid, 0)).
 *
 * Why a folder rename and not a rename per file: renaming each of five
 * files leaves a mixed set when the third fails (a full disk, a folder in a
 * file's place); a folder is one name, replaced in two renames whose
 * failure can be undone. Why the old folder is emptied file by file rather
 * than removed recursively: it may hold what a user put there, and
 * geardyn deletes only what it writes.
 *
 * Deliberately not done: locking against a second run committing the same
 * case (the last commit wins, as with single files), fsync.
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_casedir.h"
#include "gd_casedir_reaper.h"

#include <assert.h>
#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/* mesh_stiffness.csv and transmission_error.csv: stiffness.model =
 * potential_energy (gd_pe_output.c); rating.json and rating.csv: a file
 * with [rating]. */
static const char *const case_files[] = {"params.json",        "response.csv", "summary.json",
                                         "spectrum.csv",       "modes.json",   "derived.json",
                                         "mesh_stiffness.csv", "transmission_error.csv",
                                         /* a sweep folder's (geardyn/sweep.h) */
                                         "sweep.csv",          "orders.csv",   "poincare.csv",
                                         "jumps.json",
                                         /* a Monte Carlo folder's (geardyn/montecarlo.h) */
                                         "samples.csv",        "statistics.json",
                                         /* [rating] (gd_rating_output.c) */
                                         "rating.json",        "rating.csv"};
#define CASE_FILES (sizeof case_files / sizeof case_files[0])
#define ANIMATION_DIR "animation"

/* Temporaries in a process-wide sequence, so that one run's cases (and a
 * second try of the same id) never share a name; atomic because the cases
 * of --jobs N commit their folders from several threads at once. */
static atomic_ulong next_serial;

/* "digits" spanning s[0 .. n): true with the value. */
static bool parse_digits(const char *s, size_t n, unsigned long *out)
{
    if (n == 0 || n > 18)
        return false;
    unsigned long v = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isdigit((unsigned char)s[i]))
            return false;
        v = v * 10 + (unsigned long)(s[i] - '0');
    }
    *out = v;
    return true;
}

/* A process that no longer exists: kill(pid, 0) fails with ESRCH (EPERM
 * means it exists under another user). */
static bool pid_dead(unsigned long pid)
{
    if (pid == 0 || pid > 0x7fffffffUL)
        return false;
    return kill((pid_t)pid, 0) == -1 && errno == ESRCH;
}

/* name = base ".tmp." pid, pid dead: a per-file temporary of gd_atomic_file
 * left by a killed run. */
static bool dead_file_temporary(const char *name, const char *base)
{
    size_t b = strlen(base);
    if (strncmp(name, base, b) != 0 || strncmp(name + b, ".tmp.", 5) != 0)
        return false;
    unsigned long pid;
    return parse_digits(name + b + 5, strlen(name + b + 5), &pid) && pid_dead(pid);
}

static bool pattern_4digits(const char *name, const char *prefix, const char *suffix)
{
    size_t p = strlen(prefix), s = strlen(suffix), n = strlen(name);
    unsigned long v;
    return n == p + 4 + s && strncmp(name, prefix, p) == 0 && strcmp(name + p + 4, suffix) == 0
           && parse_digits(name + p, 4, &v);
}

/* "up-<digits>" or "down-<digits>": a sweep's save point folder, and
 * "sample-<digits>" a Monte Carlo sample's; each holds response.csv only. */
static bool point_folder(const char *name)
{
    unsigned long v;
    const char *rest = strncmp(name, "up-", 3) == 0       ? name + 3
                       : strncmp(name, "down-", 5) == 0   ? name + 5
                       : strncmp(name, "sample-", 7) == 0 ? name + 7
                                                          : NULL;
    return rest != NULL && parse_digits(rest, strlen(rest), &v);
}

/* A subfolder of a case folder geardyn writes: 1 animation/, 2 a sweep's
 * point folder, 0 none. */
static int sub_kind(const char *name, const struct stat *sb)
{
    if (!S_ISDIR(sb->st_mode))
        return 0;
    if (strcmp(name, ANIMATION_DIR) == 0)
        return 1;
    return point_folder(name) ? 2 : 0;
}

/* Within a sweep's point folder: response.csv and its dead temporaries. */
static bool point_file_known(const char *name)
{
    return strcmp(name, "response.csv") == 0 || dead_file_temporary(name, "response.csv");
}

bool gd_casedir_is_known(const char *name, bool in_animation)
{
    if (in_animation)
        return pattern_4digits(name, "frame_", ".png") || pattern_4digits(name, "poa_", ".png")
               || strcmp(name, "contact.webp") == 0 || strcmp(name, "frames.json") == 0;
    for (size_t i = 0; i < CASE_FILES; i++)
        if (strcmp(name, case_files[i]) == 0 || dead_file_temporary(name, case_files[i]))
            return true;
    return false;
}

static bool join(char *dst, size_t cap, const char *dir, const char *name)
{
    return (size_t)snprintf(dst, cap, "%s/%s", dir, name) < cap;
}

/* The first entry of dir that is not geardyn's, into bad (its path and
 * why); "" when every entry is. The animation/ folder and a sweep's point
 * folders are looked into. sub: 0 a case folder, 1 animation/, 2 a point
 * folder. */
static void find_foreign_in(const char *dir, int sub, char *bad, size_t cap);

static void find_foreign(const char *dir, bool in_animation, char *bad, size_t cap)
{
    find_foreign_in(dir, in_animation ? 1 : 0, bad, cap);
}

static bool known_in(const char *name, int sub)
{
    return sub == 2 ? point_file_known(name) : gd_casedir_is_known(name, sub == 1);
}

static void find_foreign_in(const char *dir, int sub, char *bad, size_t cap)
{
    bad[0] = '\0';
    DIR *d = opendir(dir);
    if (d == NULL) {
        snprintf(bad, cap, "'%s' cannot be read: %s", dir, strerror(errno));
        return;
    }
    struct dirent *e;
    char path[GD_ATOMIC_PATH_MAX];
    while (bad[0] == '\0' && (e = readdir(d)) != NULL) {
        const char *n = e->d_name;
        if (strcmp(n, ".") == 0 || strcmp(n, "..") == 0)
            continue;
        struct stat sb;
        if (!join(path, sizeof path, dir, n) || lstat(path, &sb) != 0) {
            snprintf(bad, cap, "'%s/%s' cannot be examined", dir, n);
            break;
        }
        if (sub == 0 && sub_kind(n, &sb) != 0) {
            find_foreign_in(path, sub_kind(n, &sb), bad, cap);
            continue;
        }
        if (known_in(n, sub) && S_ISREG(sb.st_mode))
            continue;
        if (known_in(n, sub))
            snprintf(bad, cap, "'%s' is %s, not a file geardyn wrote", path,
                     S_ISDIR(sb.st_mode) ? "a folder" : S_ISLNK(sb.st_mode) ? "a symbolic link"
                                                                          : "not a regular file");
        else
            snprintf(bad, cap, "'%s' was not written by geardyn", path);
    }
    closedir(d);
}

/* Removes dir's geardyn files (and its animation/ folder's and point
 * folders'), then dir if that emptied it. True when dir is gone. */
static bool remove_known_in(const char *dir, int sub);

static bool remove_known(const char *dir, bool in_animation)
{
    return remove_known_in(dir, in_animation ? 1 : 0);
}

static bool remove_known_in(const char *dir, int sub)
{
    DIR *d = opendir(dir);
    if (d == NULL)
        return errno == ENOENT;
    struct dirent *e;
    char path[GD_ATOMIC_PATH_MAX];
    while ((e = readdir(d)) != NULL) {
        const char *n = e->d_name;
        struct stat sb;
        if (strcmp(n, ".") == 0 || strcmp(n, "..") == 0 || !join(path, sizeof path, dir, n)
            || lstat(path, &sb) != 0)
            continue;
        if (sub == 0 && sub_kind(n, &sb) != 0)
            (void)remove_known_in(path, sub_kind(n, &sb));
        else if (S_ISREG(sb.st_mode) && known_in(n, sub))
            (void)unlink(path);
    }
    closedir(d);
    return rmdir(dir) == 0;
}

/* Whether OUT/<id> may be replaced: absent, or a folder of geardyn files. */
static gd_status check_replaceable(const gd_casedir *cd, bool *exists, gd_error *err)
{
    struct stat sb;
    *exists = false;
    if (lstat(cd->final_path, &sb) != 0) {
        if (errno == ENOENT)
            return GD_OK;
        return gd_error_set(err, GD_ERR_IO, "'%s': %s", cd->final_path, strerror(errno));
    }
    if (!S_ISDIR(sb.st_mode))
        return gd_error_set(err, GD_ERR_IO,
                            "'%s' exists and is not a folder; geardyn will not replace it "
                            "(move it away or choose another --out)", cd->final_path);
    *exists = true;
    char bad[GD_ATOMIC_PATH_MAX + 96];
    find_foreign(cd->final_path, false, bad, sizeof bad);
    if (bad[0] != '\0')
        return gd_error_set(err, GD_ERR_IO,
                            "%s; geardyn replaces a case folder only when it holds nothing but "
                            "its own files (move it away or choose another --out)", bad);
    return GD_OK;
}

/* A temporary name "<dir>/.<id>.<kind>-<pid>-<n>" not in use yet. */
static bool make_sibling(const gd_casedir *cd, const char *kind, char *dst, size_t cap)
{
    for (int tries = 0; tries < 1000; tries++) {
        unsigned long n = atomic_fetch_add(&next_serial, 1UL);
        if ((size_t)snprintf(dst, cap, "%s/.%s.%s-%ld-%lu", cd->out_dir, cd->id, kind,
                             (long)getpid(), n) >= cap)
            return false;
        struct stat sb;
        if (lstat(dst, &sb) != 0 && errno == ENOENT)
            return true;
    }
    return false;
}

/* ".<id>.<kind>-<pid>-<n>": the id and pid of one of our temporaries. */
static bool parse_sibling(const char *name, const char *kind, char *id, size_t id_cap,
                          unsigned long *pid)
{
    if (name[0] != '.')
        return false;
    char marker[16];
    snprintf(marker, sizeof marker, ".%s-", kind);
    const char *m = NULL;
    for (const char *p = strstr(name + 1, marker); p != NULL; p = strstr(p + 1, marker))
        m = p;   /* the last one: an id may itself contain ".tmp-" */
    if (m == NULL || m == name + 1)
        return false;
    const char *digits = m + strlen(marker);
    const char *dash = strchr(digits, '-');
    unsigned long serial;
    if (dash == NULL || !parse_digits(digits, (size_t)(dash - digits), pid)
        || !parse_digits(dash + 1, strlen(dash + 1), &serial))
        return false;
    size_t n = (size_t)(m - (name + 1));
    if (n >= id_cap)
        return false;
    memcpy(id, name + 1, n);
    id[n] = '\0';
    return true;
}

int gd_casedir_sweep(const char *out_dir)
{
    int done = 0;
    /* Two passes: restore old folders first, so that a dead run's new
     * folder is removed only after its predecessor is back in place. */
    static const char *const kinds[2] = {"old", "tmp"};
    for (int k = 0; k < 2; k++) {
        DIR *d = opendir(out_dir);
        if (d == NULL)
            return done;
        struct dirent *e;
        char path[GD_ATOMIC_PATH_MAX], final_path[GD_ATOMIC_PATH_MAX], id[GD_ATOMIC_PATH_MAX];
        while ((e = readdir(d)) != NULL) {
            unsigned long pid;
            struct stat sb;
            if (!parse_sibling(e->d_name, kinds[k], id, sizeof id, &pid) || !pid_dead(pid)
                || !join(path, sizeof path, out_dir, e->d_name) || lstat(path, &sb) != 0
                || !S_ISDIR(sb.st_mode))
                continue;
            if (k == 0 && join(final_path, sizeof final_path, out_dir, id)
                && lstat(final_path, &sb) != 0 && errno == ENOENT) {
                done += rename(path, final_path) == 0;
                continue;
            }
            done += remove_known(path, false);
        }
        closedir(d);
    }
    return done;
}

gd_status gd_casedir_begin(gd_casedir *cd, const char *out_dir, const char *id, gd_error *err)
{
    assert(cd != NULL && out_dir != NULL && id != NULL);
    memset(cd, 0, sizeof *cd);
    if (id[0] == '\0' || strchr(id, '/') != NULL || strcmp(id, ".") == 0 ||
        strcmp(id, "..") == 0)
        return gd_error_set(err, GD_ERR_INPUT,
                            "case id '%s' cannot be a folder name (empty, '.', '..' or with '/')",
                            id);
    if ((size_t)snprintf(cd->id, sizeof cd->id, "%s", id) >= sizeof cd->id
        || (size_t)snprintf(cd->out_dir, sizeof cd->out_dir, "%s", out_dir) >= sizeof cd->out_dir
        || (size_t)snprintf(cd->final_path, sizeof cd->final_path, "%s/%s", out_dir, id)
               >= sizeof cd->final_path - 64)
        return gd_error_set(err, GD_ERR_IO, "output folder '%s/%s' is too long", out_dir, id);
    gd_status st = gd_atomic_file_mkdirs(out_dir, err);
    if (st != GD_OK)
        return st;
    (void)gd_casedir_sweep(out_dir);
    bool exists;
    st = check_replaceable(cd, &exists, err);
    if (st != GD_OK)
        return st;
    if (!make_sibling(cd, "tmp", cd->tmp_path, sizeof cd->tmp_path))
        return gd_error_set(err, GD_ERR_IO, "'%s': no free temporary folder name",
                            cd->final_path);
    if (mkdir(cd->tmp_path, 0777) != 0)
        return gd_error_set(err, GD_ERR_IO, "cannot create folder '%s': %s", cd->tmp_path,
                            strerror(errno));
    cd->open = true;
    return GD_OK;
}

void gd_casedir_abort(gd_casedir *cd)
{
    assert(cd != NULL);
    if (!cd->open)
        return;
    (void)remove_known(cd->tmp_path, false);
    cd->open = false;
}

gd_status gd_casedir_commit(gd_casedir *cd, gd_error *err)
{
    assert(cd != NULL && cd->open);
    bool exists;
    gd_status st = check_replaceable(cd, &exists, err);
    if (st != GD_OK) {
        gd_casedir_abort(cd);
        return st;
    }
    if (!exists) {
        if (rename(cd->tmp_path, cd->final_path) == 0) {
            cd->open = false;
            return GD_OK;
        }
        /* ENOTEMPTY / EEXIST: a folder appeared meanwhile; replace it below. */
        if (errno != ENOTEMPTY && errno != EEXIST) {
            int e = errno;
            gd_casedir_abort(cd);
            return gd_error_set(err, GD_ERR_IO, "cannot rename '%s' to '%s': %s", cd->tmp_path,
                                cd->final_path, strerror(e));
        }
    }
    char old[GD_ATOMIC_PATH_MAX];
    if (!make_sibling(cd, "old", old, sizeof old)) {
        gd_casedir_abort(cd);
        return gd_error_set(err, GD_ERR_IO, "'%s': no free temporary folder name",
                            cd->final_path);
    }
    if (rename(cd->final_path, old) != 0) {
        int e = errno;
        gd_casedir_abort(cd);
        return gd_error_set(err, GD_ERR_IO, "cannot rename '%s' to '%s': %s", cd->final_path,
                            old, strerror(e));
    }
    if (rename(cd->tmp_path, cd->final_path) != 0) {
        int e = errno;
        (void)rename(old, cd->final_path);   /* put the old folder back */
        gd_casedir_abort(cd);
        return gd_error_set(err, GD_ERR_IO, "cannot rename '%s' to '%s': %s", cd->tmp_path,
                            cd->final_path, strerror(e));
    }
    cd->open = false;
    /* With a reaper (gd_casedir_reaper.h), the old folder checked again
     * (something not geardyn's may have appeared since the check above):
     * only a clean one goes to it, so that what is kept is reported here.
     * Without one, the removal below finds that itself. */
    if (gd_casedir_reaper_running()) {
        char bad[GD_ATOMIC_PATH_MAX + 96];
        find_foreign(old, false, bad, sizeof bad);
        if (bad[0] == '\0' && gd_casedir_reaper_take(old, cd->final_path))
            return GD_OK;
    }
    (void)gd_casedir_remove_replaced(old, cd->final_path, cd->kept_path, sizeof cd->kept_path);
    return GD_OK;
}

bool gd_casedir_remove_replaced(const char *old, const char *final_path, char *kept_path,
                                size_t kept_cap)
{
    if (remove_known(old, false))
        return true;
    /* Something not geardyn's is in it: keep it all, under a name that
     * says whose it was. */
    char kept[GD_ATOMIC_PATH_MAX];
    const bool renamed =
        (size_t)snprintf(kept, sizeof kept, "%s.kept-%ld", final_path, (long)getpid())
            < sizeof kept
        && rename(old, kept) == 0;
    if (kept_path != NULL)
        snprintf(kept_path, kept_cap, "%s", renamed ? kept : old);
    return false;
}
