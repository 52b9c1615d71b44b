/* gdr_report_module.c — the entry of the run-time report module
 * (gdr_report_module.h): a table of the functions `geardyn report` calls,
 * with the sizes it checks. Nothing else is exported from the module
 * (hidden visibility everywhere else).
 */
#include "gdr_report_module.h"

#include "gdr_figures.h"
#include "gdr_results.h"

static const gdr_report_module table = {
    sizeof(gdr_report_module), sizeof(gdr_build_options), sizeof(gdr_build_outcome),
    sizeof(gd_study_observer), sizeof(gd_error),
    gdr_report_build, gdr_folder_check_parts, gdr_spectrum_scale_parse,
    gdr_results_memory_new, gdr_results_memory_free, gdr_results_memory_observer,
};

__attribute__((visibility("default"))) const gdr_report_module *gdr_report_module_table(void);

const gdr_report_module *gdr_report_module_table(void)
{
    return &table;
}
