/* gd_casedir_reaper.h — replaced case folders removed on a thread of their
 * own (README, Output files, "How a case folder is replaced").
 *
 * Why: removing a replaced folder's files waits on the disk where the file
 * system is mounted with online discard (ext4's `discard`, as on the
 * machines the README's figures are from): each unlink that frees blocks
 * waits for their discard to complete, about 0.3 ms a file. A run that
 * rewrites a 20-case study spent 20-30 ms of its 270-340 ms waiting so,
 * on the path of the next case (README, Speed, "Overwriting"). A thread
 * that waits costs no CPU.
 *
 * Between gd_casedir_reaper_begin and gd_casedir_reaper_end (nested
 * pairs count), gd_casedir_commit hands the old folder to the reaper
 * instead of removing it itself; gd_casedir_reaper_end returns once every
 * folder handed over is gone, so a library call that begins and ends
 * around its cases leaves the results folder as the synchronous removal
 * would. Without a pair (or if the thread cannot be started, or its queue
 * is full) the committing thread removes the folder as before.
 *
 * What the reaper removes is what gd_casedir_commit would: the old
 * folder's geardyn files, checked after it was renamed aside (foreign
 * entries there are reported by the commit and the folder kept). Should
 * a foreign entry appear in the hidden old folder after that check, the
 * reaper keeps the folder as <id>.kept-<pid> as the commit would, without
 * a report.
 *
 * While a reaper runs, the folders in its queue are also the source of
 * spares (gd_atomic_file.h): a block writer opening response.csv,
 * spectrum.csv or samples.csv takes the file of that name out of the
 * folder queued last that still has it, if gd_atomic_file_adopt finds
 * nobody could see it change, and writes over it; the thread then
 * deletes the rest of that folder.
 *
 * Deliberately not here: fsync, more than one thread of its own (the
 * waits are the disk's; threads that would otherwise wait help instead,
 * gd_casedir_reaper_help).
 */
#ifndef GD_CASEDIR_REAPER_H
#define GD_CASEDIR_REAPER_H

#include <stdbool.h>

void gd_casedir_reaper_begin(void);
void gd_casedir_reaper_end(void);

/* Whether a reaper runs now (a begin without its end, and its thread
 * started): gd_casedir_reaper_take may take a folder. */
bool gd_casedir_reaper_running(void);

/* Removes the oldest folder queued for the reaper on the calling thread,
 * so that a thread with nothing else to do shortens the queue; false when
 * the queue was empty. */
bool gd_casedir_reaper_help(void);

/* Whether the reaper took old (a replaced folder, renamed aside) to
 * remove, keeping it as final_path.kept-<pid> if that fails; false: no
 * reaper runs or its queue is full, and the caller removes old itself.
 * The strings are copied. */
bool gd_casedir_reaper_take(const char *old, const char *final_path);

#endif
