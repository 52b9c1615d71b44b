/* gd_casedir.h — a case folder OUT/<id>/ committed whole (README, Output
 * files, "How a case folder is replaced"): every file of the case is written
 * into a temporary sibling OUT/.<id>.tmp-<pid>-<n>/ and the folder is
 * renamed into place only when all of them are complete (closed without a
 * write error). An existing OUT/<id>/ is replaced as a whole: renamed aside
 * to OUT/.<id>.old-<pid>-<n>/, the new folder renamed in, then the old
 * one's geardyn files removed and the folder with them.
 *
 * What counts as geardyn's (gd_casedir_is_known): the regular files
 * params.json, response.csv, summary.json, spectrum.csv, modes.json,
 * derived.json, and a sweep folder's sweep.csv, orders.csv, poincare.csv,
 * jumps.json, a Monte Carlo folder's samples.csv, statistics.json; the
 * per-file temporaries "<one of those>.tmp.<pid>" of a
 * process that no longer runs; an animation/ folder holding only
 * frame_NNNN.png, poa_NNNN.png, contact.webp, frames.json; and a sweep's
 * save-point folders up-<digits>/, down-<digits>/ and a Monte Carlo
 * section's sample-<digits>/ holding only response.csv (geardyn/sweep.h,
 * geardyn/montecarlo.h). Anything else
 * in OUT/<id>/ (a user's notes, a folder where a file should be, a
 * symbolic link) makes the case fail before anything is renamed, naming
 * the entry: geardyn never deletes what it did not write.
 *
 * Not here: what the files contain (gd_output.c, gd_analysis_output.c,
 * gd_study_derived.c), fsync (gd_atomic_file.h says why not).
 */
#ifndef GD_CASEDIR_H
#define GD_CASEDIR_H

#include <stdbool.h>
#include <stddef.h>

#include "gd_atomic_file.h"
#include "geardyn/status.h"

typedef struct {
    char final_path[GD_ATOMIC_PATH_MAX];   /* OUT/<id> */
    char tmp_path[GD_ATOMIC_PATH_MAX];     /* OUT/.<id>.tmp-<pid>-<n>: write here */
    char out_dir[GD_ATOMIC_PATH_MAX];
    char id[128];
    bool open;                             /* tmp_path exists and is ours */
    /* Set by a commit that could not remove the old folder because
     * something not geardyn's appeared in it meanwhile: where it was kept. */
    char kept_path[GD_ATOMIC_PATH_MAX];
} gd_casedir;

/* Checks the case id (not empty, ".", ".." or with '/': GD_ERR_INPUT),
 * creates OUT if needed, removes what dead runs left in OUT (their
 * temporaries, restoring an old folder a dead run had renamed aside when
 * OUT/<id> is missing: gd_casedir_sweep), checks that an existing
 * OUT/<id> can be replaced (GD_ERR_IO naming the entry that is not
 * geardyn's), and creates the temporary folder. */
gd_status gd_casedir_begin(gd_casedir *cd, const char *out_dir, const char *id, gd_error *err);

/* Renames the temporary folder onto OUT/<id> as described above; checks
 * the old folder again first. On failure the temporary is removed
 * (gd_casedir_abort) and OUT/<id> is as it was. The replaced folder is
 * removed before the return, or by the reaper when one runs
 * (gd_casedir_reaper.h). */
gd_status gd_casedir_commit(gd_casedir *cd, gd_error *err);

/* Removes old, a folder that final_path replaced (renamed aside by
 * gd_casedir_commit): its geardyn files, then the folder. True when it is
 * gone; false when something not geardyn's is in it, and then old is
 * renamed to final_path.kept-<pid> (kept there, or at old if that rename
 * fails: the place into kept_path when not NULL). */
bool gd_casedir_remove_replaced(const char *old, const char *final_path, char *kept_path,
                                size_t kept_cap);

/* Removes the temporary folder's geardyn files and the folder. Idempotent. */
void gd_casedir_abort(gd_casedir *cd);

/* Removes, in OUT, the temporaries .<id>.tmp-<pid>-<n> and .<id>.old-<pid>-<n>
 * of processes that no longer exist (kill(pid, 0) fails with ESRCH): only
 * their geardyn files, and the folder when that empties it. An .old- folder
 * whose OUT/<id> is missing is renamed back to OUT/<id> instead (a run
 * killed between the two renames). Returns how many were removed or
 * restored. Never fails: what cannot be removed stays. */
int gd_casedir_sweep(const char *out_dir);

/* Whether the entry `name` of a case folder (or of its animation/ folder
 * when in_animation) is one geardyn writes. */
bool gd_casedir_is_known(const char *name, bool in_animation);

#endif
