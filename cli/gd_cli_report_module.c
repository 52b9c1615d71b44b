/* gd_cli_report_module.c — loads the figures-and-report module
 * (render/report/gdr_report_module.h) when `geardyn report` starts, so
 * that `run`, `modes`, `animate` and `--version` map no cairo or pango
 * (README "Speed" gives the cost). gd_cli_module.c finds the file; a
 * module whose table sizes differ from this program's is refused.
 */
#include <dlfcn.h>
#include <string.h>

#include "gd_cli.h"
#include "gdr_report_module.h"

static const gdr_report_module *loaded;

const gdr_report_module *gd_cli_report_module(gd_error *err)
{
    if (loaded != NULL)
        return loaded;
    void *h = NULL;
    void *sym = gd_cli_module_entry("report", GDR_REPORT_MODULE_FILE,
                                    GD_REPORT_MODULE_INSTALL_REL, GD_REPORT_MODULE_BUILD,
                                    GDR_REPORT_MODULE_ENTRY, &h, err);
    if (sym == NULL)
        return NULL;
    gdr_report_module_entry_fn entry;
    /* POSIX: a function pointer converts from dlsym's void * this way. */
    memcpy(&entry, &sym, sizeof entry);
    const gdr_report_module *t = entry();
    if (t == NULL || t->size != sizeof *t || t->build_options_size != sizeof(gdr_build_options)
        || t->build_outcome_size != sizeof(gdr_build_outcome)
        || t->observer_size != sizeof(gd_study_observer) || t->error_size != sizeof(gd_error)) {
        dlclose(h);
        return gd_error_set(err, GD_ERR_IO, "report module %s is not this build's",
                            GDR_REPORT_MODULE_FILE),
               NULL;
    }
    loaded = t;
    return t;
}
