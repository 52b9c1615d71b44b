/* gd_cli_module.c — finds and opens a run-time module of the renderer
 * (geardyn_gl.so: render/gears3d/gdr_gl_module.h; geardyn_report.so:
 * render/report/gdr_report_module.h) and returns its entry function, so
 * that only the commands that draw map cairo, pango, OSMesa and libLLVM
 * (README "Speed" gives the cost).
 *
 * Where it looks, first found wins: beside the running program
 * (build/<file> next to build/geardyn), then where `cmake --install` puts
 * it relative to the program (install_rel, e.g. ../lib/geardyn/<file>),
 * then the build tree's own file (build_path: for the build's other
 * programs, such as the failure-injection geardyn_faulty in build/tests/).
 *
 * Deliberately not here: unloading (a module stays mapped until exit;
 * OSMesa does not survive dlclose cleanly, and exit frees it anyway), and
 * the tables' checks (gd_cli_gl.c, gd_cli_report_module.c).
 */
#define _XOPEN_SOURCE 700 /* readlink */

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "gd_cli.h"

static void *open_module(const char *file, const char *install_rel, const char *build_path,
                         char *tried, size_t cap)
{
    char exe[4096];
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    char path[4096 + 256];
    void *h = NULL;
    tried[0] = '\0';
    if (n > 0) {
        exe[n] = '\0';
        char *slash = strrchr(exe, '/');
        if (slash != NULL)
            slash[1] = '\0';
        snprintf(path, sizeof path, "%s%s", exe, file);
        if (access(path, R_OK) == 0 && (h = dlopen(path, RTLD_NOW | RTLD_LOCAL)) != NULL)
            return h;
        snprintf(tried, cap, "%s", path);
        snprintf(path, sizeof path, "%s%s", exe, install_rel);
        if (access(path, R_OK) == 0 && (h = dlopen(path, RTLD_NOW | RTLD_LOCAL)) != NULL)
            return h;
    }
    if (access(build_path, R_OK) == 0 && (h = dlopen(build_path, RTLD_NOW | RTLD_LOCAL)) != NULL)
        return h;
    const char *why = dlerror();
    if (why != NULL && tried[0] != '\0')
        snprintf(tried + strlen(tried), cap - strlen(tried), " (%s)", why);
    return NULL;
}

void *gd_cli_module_entry(const char *what, const char *file, const char *install_rel,
                          const char *build_path, const char *entry, void **handle,
                          gd_error *err)
{
    char tried[4096 + 512];
    void *h = open_module(file, install_rel, build_path, tried, sizeof tried);
    if (h == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s module %s not found or not loadable: %s", what,
                            file, tried),
               NULL;
    void *sym = dlsym(h, entry);
    if (sym == NULL) {
        dlclose(h);
        return gd_error_set(err, GD_ERR_IO, "%s module %s is not this build's", what, file),
               NULL;
    }
    *handle = h;
    return sym;
}
