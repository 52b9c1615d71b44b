/* fuzz_common.c — the fuzz targets' scratch folder and file writer
 * (fuzz_common.h). The folder is removed at normal exit; a crash leaves it.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include "fuzz_common.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char scratch[PATH_MAX];
static char written[8][PATH_MAX];
static size_t n_written;

static void remove_scratch(void)
{
    for (size_t i = 0; i < n_written; i++)
        unlink(written[i]);
    rmdir(scratch);
}

const char *fuzz_scratch_dir(void)
{
    if (scratch[0] != '\0')
        return scratch;
    const char *tmp = getenv("TMPDIR");
    if (tmp == NULL || tmp[0] == '\0')
        tmp = "/tmp";
    if (snprintf(scratch, sizeof scratch, "%s/gd_fuzz_XXXXXX", tmp) >= (int)sizeof scratch ||
        mkdtemp(scratch) == NULL) {
        perror("fuzz: cannot make a scratch folder");
        abort();
    }
    atexit(remove_scratch);
    return scratch;
}

static void remember(const char *path)
{
    for (size_t i = 0; i < n_written; i++)
        if (strcmp(written[i], path) == 0)
            return;
    if (n_written < sizeof written / sizeof written[0])
        snprintf(written[n_written++], PATH_MAX, "%s", path);
}

const char *fuzz_write_file(const char *name, const uint8_t *data, size_t size)
{
    static char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", fuzz_scratch_dir(), name);
    FILE *f = fopen(path, "wb");
    if (f == NULL || (size > 0 && fwrite(data, 1, size, f) != size) || fclose(f) != 0) {
        perror(path);
        abort();
    }
    remember(path);
    return path;
}
