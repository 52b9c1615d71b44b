/* gdr_report_module.h — the figures and the report as a module loaded at
 * run time: the command line links neither cairo nor pango (with
 * harfbuzz, fontconfig, glib, pixman, libpng and the X libraries they
 * bring, some forty shared libraries that every `geardyn run` and
 * `--version` mapped: about 6 ms of a process's start, README "Speed"),
 * and loads geardyn_report.so with dlopen only in `geardyn report`.
 *
 * The module exports one symbol, GDR_REPORT_MODULE_ENTRY, a function
 * returning the table below; the table's size and the sizes of the
 * structures that cross the boundary are checked, so a module from
 * another build is refused rather than misread. The module holds its own
 * copy of the renderer and of the lower layers it reads with (static
 * layers), the same code as the program's; a program that links
 * libgeardyn's render layers calls the functions directly.
 *
 * Deliberately not here: finding the file (cli/gd_cli_module.c), drawing.
 */
#ifndef GDR_REPORT_MODULE_H
#define GDR_REPORT_MODULE_H

#include <stddef.h>

#include "gdr_folder_check.h"
#include "gdr_report.h"

#define GDR_REPORT_MODULE_ENTRY "gdr_report_module_table"
#define GDR_REPORT_MODULE_FILE "geardyn_report.so"

typedef struct gdr_report_module {
    size_t size;   /* sizeof(gdr_report_module) */
    size_t build_options_size, build_outcome_size, observer_size, error_size;
    gd_status (*report_build)(const char *dir, const gdr_build_options *opt,
                              gdr_build_outcome *out, gd_error *err);
    gd_status (*folder_check_parts)(const char *results_dir, gdr_folder_part *bad,
                                    gd_error *err);
    gd_status (*spectrum_scale_parse)(const char *text, gdr_spectrum_scale *out,
                                      gd_error *err);
    gdr_results_memory *(*results_memory_new)(void);
    void (*results_memory_free)(gdr_results_memory *mem);
    void (*results_memory_observer)(gdr_results_memory *mem, gd_study_observer *obs);
} gdr_report_module;

typedef const gdr_report_module *(*gdr_report_module_entry_fn)(void);

#endif
