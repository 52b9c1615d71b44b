/* gdr_figures_demo.c — `gdr_figures_demo DIR`: loads the results folder DIR
 * (which must hold case.ini) and draws every figure into DIR/figures,
 * printing the list and the time split. Not a test: a person looks at the
 * figures; `geardyn report` is the product's way to do this.
 */
#include <stdio.h>

#include "gd_clock.h"
#include "gdr_figures.h"
#include "gdr_plot.h"

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: gdr_figures_demo RESULTS_DIR\n");
        return 2;
    }
    gd_error err;
    gd_error_init(&err);
    gdr_results res = {0};
    gdr_figure_list list = {0};
    char figdir[1200];
    snprintf(figdir, sizeof figdir, "%s/figures", argv[1]);
    double t0 = gd_clock_seconds();
    int rc = 0;
    if (gdr_results_load(argv[1], &res, &err) != GD_OK) {
        rc = 1;
        goto done;
    }
    double t1 = gd_clock_seconds();
    if (gdr_figures_draw_all(&res, figdir, &list, &err) != GD_OK) {
        rc = 1;
        goto done;
    }
    double t2 = gd_clock_seconds();
    for (size_t i = 0; i < list.count; ++i)
        printf("%-24s %4d x %4d  %s\n", list.items[i].name, list.items[i].width_px,
               list.items[i].height_px, list.items[i].title);
    printf("load %.3f s, figures %.3f s (draw %.3f s, write %.3f s), %zu figures\n", t1 - t0,
           t2 - t1, list.draw_seconds, list.write_seconds, list.count);
done:
    if (rc != 0)
        fprintf(stderr, "gdr_figures_demo: %s\n", err.message);
    gdr_figure_list_fini(&list);
    gdr_results_fini(&res);
    gdr_plot_release_caches();
    return rc;
}
