/* gd_casefile_value.c — one key of a case, set or read as case-file text
 * outside a file (gd_casefile_apply_override, gd_casefile_format_value):
 * the same parsing, ranges and SI conversion as the reader, through
 * gd_casekeys.
 *
 * It does not read files, studies or [sensitivity] (gd_casefile.c and its
 * siblings).
 */
#include "geardyn/casefile.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_casefile_impl.h"
#include "gd_casekeys.h"

gd_status gd_casefile_apply_override(gd_case_spec *spec, const char *section_dot_key,
                                     const char *value, gd_error *err)
{
    assert(spec != NULL && section_dot_key != NULL && value != NULL);
    const char *src = spec->source_path;
    const char *sep = *src ? ": " : "";
    long k = gd_casefile_find_dotted(section_dot_key);
    if (k < 0)
        return gd_error_set(err, GD_ERR_INPUT, "%s%sunknown key '%s' (expected section.key)",
                            src, sep, section_dot_key);
    if (!gd_casekeys_variable((size_t)k))
        return gd_error_set(err, GD_ERR_INPUT, "%s%s%s cannot be changed", src, sep,
                            section_dot_key);
    char dir[GD_PATH_MAX] = "";
    const char *slash = strrchr(src, '/');
    if (slash == src)
        snprintf(dir, sizeof dir, "/");
    else if (slash != NULL)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - src), src);
    /* gd_casekeys_apply's message is "FILE:LINE: key = value: reason";
     * keep the reason and say where it came from ourselves. */
    gd_error local = {0};
    gd_casekey_where w = {"", 0, dir, NULL};
    gd_case_spec copy = *spec;
    gd_status st = gd_casekeys_apply(&copy, (size_t)k, value, &w, &local);
    if (st != GD_OK) {
        const char *why = strstr(local.message, value);
        why = why != NULL ? strstr(why + strlen(value), ": ") : NULL;
        return gd_error_set(err, st, "%s%s%s = %s: %s", src, sep, section_dot_key, value,
                            why != NULL ? why + 2 : local.message);
    }
    *spec = copy;
    return GD_OK;
}

/* The keys that are not plain numbers, and how their value reads. */
static bool format_special(const gd_case_spec *c, const char *name, char *buf, size_t size)
{
    static const char *const proj[] = {"pitch", "line_of_action"};
    static const char *const method[] = {"rk4", "adaptive"};
    static const char *const start[] = {"static", "zero"};
    if (strcmp(name, "case.id") == 0)
        snprintf(buf, size, "%s", c->id);
    else if (strcmp(name, "case.title") == 0)
        snprintf(buf, size, "%s", c->title);
    else if (strcmp(name, "pair.projection") == 0)
        snprintf(buf, size, "%s", proj[c->projection == GD_PROJECTION_LINE_OF_ACTION]);
    else if (strcmp(name, "pinion.teeth") == 0)
        snprintf(buf, size, "%d", c->teeth.pinion.teeth);
    else if (strcmp(name, "gear.teeth") == 0)
        snprintf(buf, size, "%d", c->teeth.gear.teeth);
    else if (strcmp(name, "stiffness.model") == 0)
        snprintf(buf, size, "%s", gd_stiffness_model_name(c->stiffness.model));
    else if (strcmp(name, "stiffness.table_file") == 0)
        snprintf(buf, size, "%s", c->stiffness.table_path);
    else if (strcmp(name, "excitation.te_source") == 0) {
        static const char *const te[] = {"none", "static_te", "harmonic", "table"};
        snprintf(buf, size, "%s", te[c->te_source]);
    } else if (strcmp(name, "excitation.te_table") == 0)
        snprintf(buf, size, "%s", c->te_table_path);
    else if (strcmp(name, "excitation.te_amplitude_um") == 0 ||
             strcmp(name, "excitation.te_phase_deg") == 0) {
        /* The list as numbers in the file's unit, comma separated. */
        const bool amp = name[14] == 'a';
        const int n = amp ? c->te_orders : c->te_phases;
        const double *v = amp ? c->te_amplitude_m : c->te_phase_rad;
        const double unit = amp ? 1e-6 : 3.14159265358979323846 / 180.0;
        size_t used = 0;
        buf[0] = '\0';
        for (int i = 0; i < n && used < size; i++) {
            int w = snprintf(buf + used, size - used, "%s%.15g", i ? ", " : "", v[i] / unit);
            if (w < 0)
                break;
            used += (size_t)w;
        }
    } else if (strcmp(name, "rating.material") == 0)
        snprintf(buf, size, "%s",
                 c->rating.material == GD_RATING_NITRIDED ? "nitrided" : "case_hardened");
    else if (strcmp(name, "rating.quality") == 0)
        snprintf(buf, size, "%s", c->rating.quality == GD_RATING_ML   ? "ML"
                                  : c->rating.quality == GD_RATING_MQ ? "MQ"
                                                                      : "ME");
    else if (strcmp(name, "rating.accuracy_grade") == 0)
        snprintf(buf, size, "%d", c->rating.accuracy_grade);
    else if (strcmp(name, "stiffness.slices") == 0)
        snprintf(buf, size, "%d", c->stiffness.slices);
    else if (strcmp(name, "pinion.tip_relief_shape") == 0 ||
             strcmp(name, "gear.tip_relief_shape") == 0) {
        const gd_pe_body *b = name[0] == 'p' ? &c->stiffness.pe.pinion : &c->stiffness.pe.gear;
        snprintf(buf, size, "%s", b->tip_relief_shape == GD_RELIEF_PARABOLIC ? "parabolic"
                                                                             : "linear");
    } else if (strcmp(name, "damping.in_backlash") == 0)
        snprintf(buf, size, "%s", c->damping_in_backlash ? "true" : "false");
    else if (strcmp(name, "solver.write_response") == 0)
        snprintf(buf, size, "%s", c->omit_response ? "false" : "true");
    else if (strcmp(name, "solver.method") == 0)
        snprintf(buf, size, "%s", method[c->method == GD_METHOD_ADAPTIVE]);
    else if (strcmp(name, "solver.start") == 0)
        snprintf(buf, size, "%s", start[c->start == GD_START_ZERO]);
    else if (strcmp(name, "solver.steps_per_mesh_period") == 0 ||
             strcmp(name, "solver.output_stride") == 0) {
        const int n = name[7] == 's' ? c->steps_per_mesh_period : c->output_stride;
        if (n == 0)
            snprintf(buf, size, "auto");
        else
            snprintf(buf, size, "%d", n);
    } else
        return false;
    return true;
}

/* Whether text, applied to a copy of spec as key k's value, is accepted and
 * gives back the value v (in the file's unit). */
static bool reads_back(const gd_case_spec *spec, size_t k, const char *text, double v)
{
    gd_case_spec copy = *spec;
    gd_error local = {0};
    gd_casekey_where w = {"", 0, "", NULL};
    return gd_casekeys_apply(&copy, k, text, &w, &local) == GD_OK &&
           gd_casekeys_file_value(&copy, k) == v;
}

gd_status gd_casefile_format_value(const gd_case_spec *spec, const char *section_dot_key,
                                   char *buf, size_t size, gd_error *err)
{
    assert(spec != NULL && section_dot_key != NULL && buf != NULL && size > 0);
    buf[0] = '\0';
    long k = gd_casefile_find_dotted(section_dot_key);
    if (k < 0)
        return gd_error_set(err, GD_ERR_INPUT, "unknown key '%s' (expected section.key)",
                            section_dot_key);
    if (format_special(spec, section_dot_key, buf, size))
        return GD_OK;
    const double v = gd_casekeys_file_value(spec, (size_t)k);
    /* 0 (mass, inertia) and < 0 (dampers) mean "derive it" (gd_case.h). */
    const char *key = strchr(section_dot_key, '.') + 1;
    const bool derive_if_zero = strcmp(key, "mass_kg") == 0 || strcmp(key, "inertia_kg_m2") == 0;
    const bool derive_if_negative = strncmp(key, "support_damping_", 16) == 0 ||
                                    strcmp(key, "mesh_N_s_per_m") == 0;
    if ((derive_if_zero && v == 0.0) || (derive_if_negative && v < 0.0)) {
        snprintf(buf, size, "derived");
        return GD_OK;
    }
    const char *word = gd_casekeys_word((size_t)k);   /* rating.K_Hbeta = estimate */
    if (word != NULL && v == 0.0) {
        snprintf(buf, size, "%s", word);
        return GD_OK;
    }
    /* %.15g, so that 0.05 reads as 0.05; more digits only when that text
     * does not read back to v, as where it rounds a value just inside an
     * open end of the key's range onto the end (44.99999999999999 deg in
     * [0, 45) is not "45", which the key refuses). */
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(buf, size, "%.*g", digits, v);
        if (digits == 17 || reads_back(spec, (size_t)k, buf, v))
            break;
    }
    return GD_OK;
}

bool gd_casefile_parse_number(const char *s, double *out)
{
    if (*s == '\0' || strpbrk(s, "xXnNiI") != NULL)
        return false;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (*end != '\0' || errno == ERANGE || !isfinite(v))
        return false;
    *out = v;
    return true;
}
