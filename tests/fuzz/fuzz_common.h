/* fuzz_common.h — what both libFuzzer targets share: a private scratch
 * folder made once per process, and writing the fuzzer's bytes into a file
 * in it (the readers under test take a path, not a buffer).
 *
 * It does not clean up after a crash: the scratch folder is left in TMPDIR
 * (or /tmp), and libFuzzer's artifact is the input to keep, not this copy.
 */
#ifndef GD_FUZZ_COMMON_H
#define GD_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

/* The scratch folder, made on first call (aborts if it cannot be). */
const char *fuzz_scratch_dir(void);

/* Writes size bytes to <scratch>/<name> (truncating) and returns that path
 * in a static buffer; aborts on an I/O error, which is the machine's fault,
 * not the input's. */
const char *fuzz_write_file(const char *name, const uint8_t *data, size_t size);

#endif
