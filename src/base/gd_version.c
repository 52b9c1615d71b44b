/* gd_version.c — the version of the library a program runs with, for a
 * program to compare with GD_VERSION, the version of the headers it was
 * compiled against (they differ when libgeardyn.so is replaced under it).
 *
 * Only the string: no parsing, no compatibility rule (the soname says
 * which versions are compatible).
 */
#include "geardyn/version.h"

const char *gd_version(void)
{
    return GD_VERSION;
}
