/* test_report.c — `geardyn report` end to end on a short paper-like case
 * (examples/paper.ini with t_end 0.2 s, t_steady 0.1 s, both studies kept,
 * the helix study titled "<script>alert(1)</script>"):
 * - index.html and report.css exist; every <img src> and every linked
 *   SVG/PDF/CSV exists;
 * - every table cell that names its source (data-case, data-file, data-key,
 *   data-scale; gdr_report.h) shows the file's number at the printed
 *   precision: |shown - value * scale| <= half a unit of the last printed
 *   digit (plus 1e-12 relative for the decimal round trip);
 * - the hostile title appears only escaped;
 * - `report --from DIR` rewrites index.html identically outside the
 *   volatile block and every figure file byte for byte: the first drawn
 *   from what the study handed over in memory (each case's rows and
 *   spectrum), the second from parsing the folder's files;
 * - claims with closed-form model values get the verdict the stated rule
 *   gives (mean F_z = T_p tan(beta)/R_p: 552 N vs 500 N is +10 %, 755 N vs
 *   800 N is -5.7 %, so "reproduced"; T_m = 60/(300*28) = 7.14 ms against
 *   2.0-2.5 ms at constant speed, flat against falling: "not reproduced");
 * - the printed-sign eigenvalue is negative (the paper's equations are
 *   unstable) and no larger in magnitude than the rigid-support torsion
 *   estimate k_mean cos^2(b) / m_e (supports in series only soften it);
 * - the "Tooth contact" section: the player's two images and
 *   every frame file its embedded data names exist, as many as frames.json
 *   says (24, the report's choice); the embedded t, delta and k equal
 *   frames.json's to the 9 significant digits printed (|a - b| <= 5e-9 |b|,
 *   half a unit of the 9th digit); the first readout shows frame 1's time
 *   to the printed 3 decimals of a millisecond; `report --from` leaves the
 *   frames untouched (frames.json and frame_0000.png byte-identical) and
 *   still shows the player; a folder without animation/ gets a section that
 *   says so, with no player;
 * - the assumptions register splits beta and T_p into given (helix study
 *   beta 10/18/25, torque study T_p 100/200/300) and assumed (torque study
 *   beta 10, helix study T_p 100); Table 2's derived geometry at 18 deg to
 *   fixed decimals; round-off (mean F_y / (T_p/R_p) - 1 ~ 1e-7, the
 *   rigid-body eigenvalue) shown as "≈ 0"; the summary quotes the paper's
 *   8.5 μm and 0.002 rad as printed; no claim without a reason;
 * - bad input: exit 2, one line, nothing written;
 * - a case that fails: the short paper case at 128 steps per mesh
 *   period, solved by the adaptive method, with torque-300's pinion
 *   supports at 1e17 N/m (a mode near 20 MHz: the solver reaches its step
 *   limit; tests/test_cli.c uses the same trick) gives exit 1 and still
 *   a report: provenance.json marks torque-300 "written": false with its
 *   message; index.html names it in the summary (before the first section
 *   after it) and in the cases table with that message; the claims that
 *   need 300 N m say "not evaluated (case torque-300 failed)"; no
 *   torque-300 figure, every other case's figures present and decoding
 *   (cairo) at the size the page gives; the torque trend still drawn from
 *   the two solved cases; the audit and sensitivity leave it out; no
 *   NaN/inf anywhere in index.html; every link exists and every sourced
 *   cell matches its file (the checks above, on this folder); `report
 *   --from` gives exit 1 and the same page.
 */
#define _GNU_SOURCE /* memmem; mkdtemp, strdup */

#include "gd_test.h"

#include <dirent.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h> /* strncasecmp */
#include <sys/stat.h>
#include <sys/wait.h>

#include <cairo.h>
#include <cjson/cJSON.h>

static char work[256];
static char outdir[512];

static bool exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}


static int run(const char *args, char *err_text, size_t size)
{
    char cmd[4096], errpath[600];
    snprintf(errpath, sizeof errpath, "%s/stderr.txt", work);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s >/dev/null 2>'%s'", work, GD_GEARDYN_EXE, args, errpath);
    int st = system(cmd);
    char *e = gd_test_read_file(errpath, NULL);
    snprintf(err_text, size, "%s", e ? e : "");
    free(e);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_report.XXXXXX");
    if (mkdtemp(work) == NULL)
        return -1;
    char *ini = gd_test_read_file(GD_SOURCE_DIR "/examples/paper.ini", NULL);
    if (ini == NULL)
        return -1;
    gd_test_replace(&ini, "t_end_s = 1.0", "t_end_s = 0.2");
    gd_test_replace(&ini, "t_steady_s = 0.5", "t_steady_s = 0.1");
    gd_test_replace(&ini, "title = Helix-angle study (Table 1, Figure 2)", "title = <script>alert(1)</script>");
    char path[600];
    snprintf(path, sizeof path, "%s/short.ini", work);
    FILE *f = fopen(path, "wb");
    fputs(ini, f);
    fclose(f);
    free(ini);
    snprintf(outdir, sizeof outdir, "%s/rep", work);
    char err[8192];
    int st = run("report short.ini --out rep", err, sizeof err);
    if (st != 0) {
        fprintf(stderr, "geardyn report failed (%d): %s\n", st, err);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    return gd_test_remove_dir(work);
}

static char *index_html(void)
{
    char path[700];
    snprintf(path, sizeof path, "%s/index.html", outdir);
    char *html = gd_test_read_file(path, NULL);
    assert_non_null(html);
    return html;
}

static void test_files_exist(void **state)
{
    (void)state;
    char path[700];
    const char *names[] = {"index.html", "report.css", "case.ini", "provenance.json", "audit.json",
                           "sensitivity.json"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", outdir, names[i]);
        if (!exists(path))
            fail_msg("missing %s", path);
    }
    /* case.ini is a byte copy of the input */
    char a[700];
    snprintf(a, sizeof a, "%s/short.ini", work);
    snprintf(path, sizeof path, "%s/case.ini", outdir);
    gd_test_assert_same_file(a, path);
}

/* Every src="..." and href="figures/..." of the page exists. */
static void test_links_exist(void **state)
{
    (void)state;
    char *html = index_html();
    int imgs = 0, links = 0;
    const char *keys[] = {"<img src=\"", "href=\"figures/"};
    for (int k = 0; k < 2; k++) {
        for (const char *p = strstr(html, keys[k]); p; p = strstr(p + 1, keys[k])) {
            const char *s = p + strlen(keys[k]) - (k == 1 ? strlen("figures/") : 0);
            const char *e = strchr(s, '"');
            assert_non_null(e);
            char rel[512], path[1200];
            snprintf(rel, sizeof rel, "%.*s", (int)(e - s), s);
            snprintf(path, sizeof path, "%s/%s", outdir, rel);
            if (!exists(path))
                fail_msg("the page links to %s, which does not exist", rel);
            if (k == 0)
                imgs++;
            else
                links++;
        }
    }
    /* the paper case has stiffness, helix, torque, spectra, modes and per-case figures */
    assert_true(imgs >= 10);
    assert_true(links >= 4 * imgs);
    free(html);
}

/* ---- numbers in cells against the files */

static const cJSON *walk(const cJSON *root, const char *key, double *value)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", key);
    const cJSON *o = root;
    char *save = NULL;
    for (char *part = strtok_r(buf, ".", &save); part; part = strtok_r(NULL, ".", &save)) {
        if (cJSON_IsArray(o)) {
            o = cJSON_GetArrayItem(o, atoi(part));
        } else if (strcmp(part, "amp") == 0 && cJSON_GetObjectItem(o, "p2p")) {
            *value = 0.5 * cJSON_GetObjectItem(o, "p2p")->valuedouble;
            return o;
        } else if (strcmp(part, "absmax") == 0 && cJSON_GetObjectItem(o, "min")) {
            *value = fmax(fabs(cJSON_GetObjectItem(o, "min")->valuedouble),
                          fabs(cJSON_GetObjectItem(o, "max")->valuedouble));
            return o;
        } else {
            o = cJSON_GetObjectItemCaseSensitive(o, part);
        }
        if (o == NULL)
            return NULL;
    }
    if (!cJSON_IsNumber(o))
        return NULL;
    *value = o->valuedouble;
    return o;
}

#define TIMES10 "\xc3\x97&#8202;10<sup>" /* U+00D7 and a hair space before the power */

/* The cell's text as a number, and half a unit of its last digit. */
static double parse_cell(const char *text, double *half_ulp)
{
    char s[256];
    size_t k = 0;
    for (const char *p = text; *p && k < sizeof s - 1;) {
        if (strncmp(p, "\xe2\x88\x92", 3) == 0) { s[k++] = '-'; p += 3; }
        else if (strncmp(p, "&#8202;", 7) == 0) p += 7;
        else if (strncmp(p, TIMES10, strlen(TIMES10)) == 0) { s[k++] = 'e'; p += strlen(TIMES10); }
        else if (strncmp(p, "</sup>", 6) == 0) p += 6;
        else s[k++] = *p++;
    }
    s[k] = '\0';
    char *end;
    double v = strtod(s, &end);
    assert_true(end != s);
    const char *dot = strchr(s, '.');
    const char *e = strchr(s, 'e');
    int decimals = 0;
    if (dot)
        decimals = (int)((e ? e : s + strlen(s)) - dot - 1);
    int ex = e ? atoi(e + 1) : 0;
    *half_ulp = 0.5 * pow(10.0, ex - decimals);
    return v;
}

static void test_cells_match_files(void **state)
{
    (void)state;
    char *html = index_html();
    int cells = 0;
    const char *tag = "data-case=\"";
    for (const char *p = strstr(html, tag); p; p = strstr(p + 1, tag)) {
        char id[128], file[32], key[256], scale_s[64];
        if (sscanf(p, "data-case=\"%127[^\"]\" data-file=\"%31[^\"]\" data-key=\"%255[^\"]\" data-scale=\"%63[^\"]\"",
                   id, file, key, scale_s) != 4)
            fail_msg("malformed cell at: %.120s", p);
        const char *gt = strchr(p, '>');
        const char *lt = strstr(gt, "</td>");
        char text[256];
        snprintf(text, sizeof text, "%.*s", (int)(lt - gt - 1), gt + 1);
        char path[1200];
        snprintf(path, sizeof path, "%s/%s/%s.json", outdir, id, file);
        char *json = gd_test_read_file(path, NULL);
        if (json == NULL)
            fail_msg("cell names %s, which cannot be read", path);
        cJSON *root = cJSON_Parse(json);
        assert_non_null(root);
        double v = NAN;
        if (walk(root, key, &v) == NULL)
            fail_msg("%s: no number at %s", path, key);
        double half_ulp, shown = parse_cell(text, &half_ulp);
        double want = v * strtod(scale_s, NULL);
        if (!(fabs(shown - want) <= half_ulp + 1e-12 * fabs(want)))
            fail_msg("%s %s %s: the cell shows '%s' = %.17g, the file gives %.17g (x %s = %.17g)", id,
                     file, key, text, shown, v, scale_s, want);
        cJSON_Delete(root);
        free(json);
        cells++;
    }
    printf("%d table cells checked against their files\n", cells);
    /* six cases, each in several tables: far more than a hundred cells */
    if (cells < 100)
        fail_msg("only %d cells carry a source", cells);
    free(html);
}

static void test_title_escaped(void **state)
{
    (void)state;
    char *html = index_html();
    assert_non_null(strstr(html, "&lt;script&gt;alert(1)&lt;/script&gt;"));
    assert_null(strstr(html, "<script>alert(1)"));
    assert_null(strstr(html, "alert(1)</script>"));
    free(html);
}

static const char *claim_verdict(const char *html, const char *id, char *out, size_t size)
{
    char key[128];
    snprintf(key, sizeof key, "data-claim=\"%s\" data-verdict=\"", id);
    const char *p = strstr(html, key);
    assert_non_null(p);
    p += strlen(key);
    snprintf(out, size, "%.*s", (int)(strchr(p, '"') - p), p);
    return out;
}

static void test_claims(void **state)
{
    (void)state;
    char *html = index_html();
    char v[64];
    assert_string_equal(claim_verdict(html, "fz-mean-helix", v, sizeof v), "reproduced");
    assert_string_equal(claim_verdict(html, "tm-table1", v, sizeof v), "not reproduced");
    /* proportional to torque while in contact: 1, 1, 1 against 1, 0.997, 1 */
    assert_string_equal(claim_verdict(html, "yp-linear", v, sizeof v), "reproduced");
    /* nanometres against micrometres: rising with torque as the paper's,
     * but off by more than 10x, which reproduces nothing (the rule) */
    assert_string_equal(claim_verdict(html, "yp-amp-torque", v, sizeof v), "not reproduced");
    const char *yp = strstr(html, "data-claim=\"yp-amp-torque\"");
    const char *yp_end = strstr(yp, "</tbody>");
    const char *why = strstr(yp, "Off by more than 10× at a point: not reproduced whatever the trend.");
    assert_true(why != NULL && why < yp_end);
    /* each claim names its one measure */
    assert_non_null(strstr(yp, "measure: amplitude (half peak-to-peak), paper and model"));
    /* the summary quotes the paper's values as it prints them */
    assert_non_null(strstr(html, "the paper gives 8.5 μm, the model "));
    assert_non_null(strstr(html, "the paper gives 0.002 rad, the model "));
    free(html);
}

/* The row of the register that starts with name: its origin tag and value. */
static void register_row(const char *html, const char *name, const char *origin,
                         const char *value)
{
    char key[256];
    snprintf(key, sizeof key, "<td>%s<br><code>", name);
    const char *p = strstr(html, key);
    if (p == NULL)
        fail_msg("no register row '%s'", name);
    const char *end = strstr(p, "</tr>");
    char want[256];
    snprintf(want, sizeof want, "<span class=\"tag %s\">%s</span></td><td class=\"num\">%s</td>",
             origin, origin, value);
    /* values are joined by "; " and each one kept whole: compare the text */
    char cell[512];
    const char *v0 = strstr(p, "<td class=\"num\">");
    assert_true(v0 != NULL && v0 < end);
    v0 += strlen("<td class=\"num\">");
    size_t k = 0;
    for (const char *q = v0; *q && strncmp(q, "</td>", 5) != 0 && k < sizeof cell - 1;) {
        if (strncmp(q, "<span class=\"nw\">", 17) == 0)
            q += 17;
        else if (strncmp(q, "</span>", 7) == 0)
            q += 7;
        else
            cell[k++] = *q++;
    }
    cell[k] = '\0';
    if (strcmp(cell, value) != 0)
        fail_msg("register row '%s' shows '%s', not '%s'", name, cell, value);
    snprintf(want, sizeof want, "<span class=\"tag %s\">%s</span></td><td class=\"num\">", origin,
             origin);
    const char *q = strstr(p, want);
    if (q == NULL || q > end)
        fail_msg("register row '%s' is not %s with %s: %.300s", name, origin, value, p);
}

/* The paper states β only for the helix study and T_p only for the
 * torque study (Note 6): each is given in one study and assumed in the
 * other, and the register says which (it once called both "given" / both
 * "assumed" and pointed "see below" at a row that did not exist). */
static void test_register_origins(void **state)
{
    (void)state;
    char *html = index_html();
    register_row(html, "Helix angle β (°), helix study", "given", "10; 18; 25");
    register_row(html, "Helix angle β (°), torque study", "assumed", "10");
    register_row(html, "Driving torque <var>T<sub>p</sub></var> (N&#8239;m), torque study", "given",
                 "100; 200; 300");
    register_row(html, "Driving torque <var>T<sub>p</sub></var> (N&#8239;m), helix study", "assumed",
                 "100");
    register_row(html, "Mass <var>m<sub>p</sub></var> / <var>m<sub>g</sub></var> (kg)", "given",
                 "5.98 / 34.72");
    register_row(html, "Mesh damping ratio ζ<sub>m</sub>", "assumed", "0.05");
    assert_null(strstr(html, "see below"));
    /* Table 2's derived geometry at 18 deg to fixed decimals:
     * beta_b 16.881 deg, eps_alpha 1.6028, eps_beta 1.5984 (b = 65 mm),
     * R_p / R_g 58.882 / 147.205 mm; Table 1's 0.9e8 as printed. */
    assert_non_null(strstr(html, "<td class=\"num\">16.881</td><td class=\"num\">1.6028</td>"
                                 "<td class=\"num\">1.5984</td>"));
    assert_non_null(strstr(html, "58.882 / 147.205"));
    assert_non_null(strstr(html, "<td class=\"num\">0.9</td>"));
    /* The sensitivity table's base row is in the header's units: y_p
     * amplitude in μm (nanometres here, not "3.10e-9" without a unit). */
    assert_non_null(strstr(html, "<th class=\"num\"><var>y<sub>p</sub></var> amplitude (μm)</th>"));
    assert_non_null(strstr(html, "<th class=\"num\"><var>F<sub>z</sub></var> mean (N)</th>"));
    free(html);
}

/* Round-off is not shown as a number: mean F_y / (T_p/R_p) differs from 1
 * by ~1e-7 ("≈ 0", not "-9.3e-6 %"); the corrected system's rigid-body
 * eigenvalue is zero to round-off; no claim goes without a reason. */
static void test_round_off_shown_as_zero(void **state)
{
    (void)state;
    char *html = index_html();
    const char *c = strstr(html, "data-claim=\"fy-static\"");
    assert_non_null(c);
    const char *end = strstr(c, "</tbody>");
    int approx = 0;
    for (const char *p = strstr(c, "\">≈&#8239;0</td>"); p && p < end; p = strstr(p + 1, "\">≈&#8239;0</td>"))
        approx++;
    assert_int_equal(approx, 3);
    const char *r = strstr(c, "<tr class=\"reason\"><td></td><td colspan=\"6\">");
    assert_true(r != NULL && r < end);
    assert_true(r[strlen("<tr class=\"reason\"><td></td><td colspan=\"6\">")] != '<');
    int zeros = 0;
    for (const char *p = strstr(html, "data-lambda0=\""); p; p = strstr(p + 1, "data-lambda0=\"")) {
        double l0 = strtod(p + strlen("data-lambda0=\""), NULL);
        /* next eigenvalue ~2.3e7 s^-2; dsygv's round-off ~1e-15 of it */
        assert_true(fabs(l0) < 1e-5);
        zeros++;
    }
    assert_int_equal(zeros, 3);
    assert_null(strstr(html, "<tr class=\"reason\"><td></td><td colspan=\"6\"></td>"));
    free(html);
}

static void test_printed_sign_eigenvalue(void **state)
{
    (void)state;
    char *html = index_html();
    const char *p = strstr(html, "data-printed-lambda=\"");
    assert_non_null(p);
    double lam = strtod(p + strlen("data-printed-lambda=\""), NULL);
    /* first row: beta = 10 deg, k_mean 5.2e8, Table 2 inertias, pitch radii */
    const double b = 10.0 * 3.14159265358979323846 / 180.0;
    const double rp = 28 * 4e-3 / (2 * cos(b)), rg = 70 * 4e-3 / (2 * cos(b));
    const double me = 0.0104 * 0.3762 / (0.0104 * rg * rg + 0.3762 * rp * rp);
    const double bound = 5.2e8 * cos(b) * cos(b) / me;
    assert_true(lam < 0.0);
    if (!(-lam <= bound))
        fail_msg("printed-sign lambda %.6e is beyond the rigid-support estimate -%.6e", lam, bound);
    free(html);
}

/* index.html outside the volatile block. */
static char *stable_part(const char *html)
{
    const char *a = strstr(html, "<!-- geardyn:volatile-begin -->");
    const char *b = strstr(html, "<!-- geardyn:volatile-end -->");
    assert_non_null(a);
    assert_non_null(b);
    assert_null(strstr(b + 1, "<!-- geardyn:volatile-begin -->"));
    size_t n1 = (size_t)(a - html), n2 = strlen(b);
    char *s = malloc(n1 + n2 + 1);
    memcpy(s, html, n1);
    memcpy(s + n1, b, n2 + 1);
    return s;
}

typedef struct {
    char name[256];
    char *data;
    size_t len;
} file_copy;

static size_t read_figures(file_copy *out, size_t max)
{
    char figdir[700];
    snprintf(figdir, sizeof figdir, "%s/figures", outdir);
    DIR *d = opendir(figdir);
    assert_non_null(d);
    size_t n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL && n < max) {
        if (e->d_name[0] == '.')
            continue;
        char path[sizeof figdir + sizeof out[n].name + 2];
        snprintf(out[n].name, sizeof out[n].name, "%s", e->d_name);
        snprintf(path, sizeof path, "%s/%s", figdir, e->d_name);
        out[n].data = gd_test_read_file(path, &out[n].len);
        assert_non_null(out[n].data);
        n++;
    }
    closedir(d);
    return n;
}

/* Copies b's "/CreationDate (D:...)" value into a if both have one at the
 * same place and they differ there; returns whether it did. */
static bool mask_pdf_date(char *a, const char *b, size_t len)
{
    const char key[] = "/CreationDate (D:";
    char *p = memmem(a, len, key, sizeof key - 1);
    if (p == NULL)
        return false;
    size_t off = (size_t)(p - a) + sizeof key - 1;
    size_t n = 0;
    while (off + n < len && a[off + n] != ')')
        n++;
    if (memcmp(a + off, b + off, n) == 0)
        return false;
    memcpy(a + off, b + off, n);
    return true;
}


/* ---- the tooth-contact section */

/* The text of <script type="application/json" id="anim-data">, parsed. */
static cJSON *anim_data(const char *html)
{
    const char *key = "<script type=\"application/json\" id=\"anim-data\">";
    const char *p = strstr(html, key);
    if (p == NULL)
        return NULL;
    p += strlen(key);
    const char *e = strstr(p, "</script>");
    assert_non_null(e);
    return cJSON_ParseWithLength(p, (size_t)(e - p));
}

static cJSON *frames_json(void)
{
    char path[700];
    snprintf(path, sizeof path, "%s/animation/frames.json", outdir);
    char *text = gd_test_read_file(path, NULL);
    if (text == NULL)
        fail_msg("%s missing", path);
    cJSON *root = cJSON_Parse(text);
    free(text);
    assert_non_null(root);
    return root;
}

static void check_files_named(const cJSON *list, int n)
{
    assert_int_equal(cJSON_GetArraySize(list), n);
    const cJSON *v;
    cJSON_ArrayForEach(v, list)
    {
        assert_true(cJSON_IsString(v));
        char path[1200];
        snprintf(path, sizeof path, "%s/%s", outdir, v->valuestring);
        if (!exists(path))
            fail_msg("the player names %s, which does not exist", v->valuestring);
    }
}

static void test_animation_section(void **state)
{
    (void)state;
    char *html = index_html();
    assert_non_null(strstr(html, "<section id=\"animation\">\n<h2>Tooth contact</h2>"));
    assert_non_null(strstr(html, "<a href=\"#animation\">Tooth contact</a>"));
    assert_non_null(strstr(html, "<img id=\"anim-3d\" src=\"animation/frame_0000.png\""));
    assert_non_null(strstr(html, "<img id=\"anim-poa\" src=\"animation/poa_0000.png\""));
    assert_non_null(strstr(html, "href=\"animation/contact.webp\">animated WebP for slides</a>"));
    char path[700];
    snprintf(path, sizeof path, "%s/animation/contact.webp", outdir);
    assert_true(exists(path));
    cJSON *fj = frames_json();
    cJSON *emb = anim_data(html);
    assert_non_null(emb);
    int n = (int)cJSON_GetObjectItem(fj, "frames")->valuedouble;
    /* the report's choice: 24 frames over one mesh period (gd_cli_report.c) */
    assert_int_equal(n, 24);
    assert_string_equal(cJSON_GetObjectItem(fj, "case")->valuestring, "helix-18");
    check_files_named(cJSON_GetObjectItem(emb, "frames"), n);
    check_files_named(cJSON_GetObjectItem(emb, "poa"), n);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(emb, "readout")), n);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(emb, "cx")), n);
    const char *keys[] = {"t_s", "delta_m", "k_N_per_m"};
    for (int k = 0; k < 3; k++) {
        const cJSON *a = cJSON_GetObjectItem(emb, keys[k]), *b = cJSON_GetObjectItem(fj, keys[k]);
        assert_int_equal(cJSON_GetArraySize(a), n);
        assert_int_equal(cJSON_GetArraySize(b), n);
        for (int i = 0; i < n; i++) {
            double x = cJSON_GetArrayItem(a, i)->valuedouble, y = cJSON_GetArrayItem(b, i)->valuedouble;
            /* %.9g: half a unit of the 9th significant digit is <= 5e-9 |y| */
            if (!(fabs(x - y) <= 5e-9 * fabs(y)))
                fail_msg("%s[%d]: the page embeds %.17g, frames.json has %.17g", keys[k], i, x, y);
        }
    }
    /* the frames are one mesh period apart in total: t_i = t_0 + i T_m / n */
    double tm = cJSON_GetObjectItem(fj, "mesh_period_s")->valuedouble;
    const cJSON *t = cJSON_GetObjectItem(emb, "t_s");
    double t0 = cJSON_GetArrayItem(t, 0)->valuedouble, t1 = cJSON_GetArrayItem(t, n - 1)->valuedouble;
    assert_true(fabs((t1 - t0) - tm * (n - 1) / n) <= 1e-8 * t0);
    /* the static readout is frame 1's, its time to 3 decimals of a ms */
    char want[128];
    snprintf(want, sizeof want, "<b>frame 1</b> of %d · <var>t</var> = %.3f ms", n, t0 * 1e3);
    const char *ro = strstr(html, "<p class=\"readout\" id=\"anim-readout\" aria-live=\"polite\">");
    assert_non_null(ro);
    assert_non_null(strstr(ro, want));
    assert_null(strstr(html, "id=\"anim-missing\""));
    cJSON_Delete(emb);
    cJSON_Delete(fj);
    free(html);
}

static void test_from_without_animation(void **state)
{
    (void)state;
    char a[700], b[700], err[8192];
    snprintf(a, sizeof a, "%s/animation", outdir);
    snprintf(b, sizeof b, "%s/animation.away", outdir);
    assert_int_equal(rename(a, b), 0);
    int st = run("report --from rep", err, sizeof err);
    char *html = index_html();
    assert_int_equal(rename(b, a), 0);
    assert_int_equal(st, 0);
    const char *sec = strstr(html, "<section id=\"animation\">\n<h2>Tooth contact</h2>");
    assert_non_null(sec);
    const char *miss = strstr(html, "<p class=\"missing\" id=\"anim-missing\">No tooth-contact animation");
    assert_non_null(miss);
    assert_true(miss > sec);
    assert_null(anim_data(html));
    assert_null(strstr(html, "id=\"anim-player\""));
    free(html);
    /* and back with the folder: the player again */
    assert_int_equal(run("report --from rep", err, sizeof err), 0);
    html = index_html();
    assert_non_null(strstr(html, "id=\"anim-player\""));
    free(html);
}

static void test_from_reproduces(void **state)
{
    int pdf_dates_masked = 0;
    (void)state;
    enum { MAXF = 1024 };
    static file_copy before[MAXF];
    char *html0 = index_html();
    size_t n = read_figures(before, MAXF);
    char fpath[700], ppath[700];
    snprintf(fpath, sizeof fpath, "%s/animation/frames.json", outdir);
    snprintf(ppath, sizeof ppath, "%s/animation/frame_0000.png", outdir);
    size_t flen0, plen0;
    char *fj0 = gd_test_read_file(fpath, &flen0), *png0 = gd_test_read_file(ppath, &plen0);
    assert_non_null(fj0);
    assert_non_null(png0);
    struct stat pst0;
    assert_int_equal(stat(ppath, &pst0), 0);
    assert_true(n >= 40);
    char err[8192];
    assert_int_equal(run("report --from rep", err, sizeof err), 0);
    char *html1 = index_html();
    char *s0 = stable_part(html0), *s1 = stable_part(html1);
    assert_string_equal(s0, s1);
    /* the animation is shown from the frames already there, not rendered again */
    assert_non_null(strstr(html1, "id=\"anim-player\""));
    size_t flen1, plen1;
    char *fj1 = gd_test_read_file(fpath, &flen1), *png1 = gd_test_read_file(ppath, &plen1);
    assert_int_equal(flen0, flen1);
    assert_memory_equal(fj0, fj1, flen0);
    assert_int_equal(plen0, plen1);
    assert_memory_equal(png0, png1, plen0);
    struct stat pst1;
    assert_int_equal(stat(ppath, &pst1), 0);
    assert_true(pst0.st_mtim.tv_sec == pst1.st_mtim.tv_sec && pst0.st_mtim.tv_nsec == pst1.st_mtim.tv_nsec);
    free(fj0);
    free(fj1);
    free(png0);
    free(png1);
    for (size_t i = 0; i < n; i++) {
        char path[sizeof outdir + sizeof before[i].name + 16];
        snprintf(path, sizeof path, "%.511s/figures/%.255s", outdir, before[i].name);
        size_t len;
        char *now = gd_test_read_file(path, &len);
        assert_non_null(now);
        /* cairo stamps each PDF with the time it was written unless the
         * plot layer sets CAIRO_PDF_METADATA_CREATE_DATE (gdr_plot.c does
         * not yet; reported): the date alone is masked, and said. */
        if (len == before[i].len && mask_pdf_date(now, before[i].data, len))
            pdf_dates_masked++;
        if (len != before[i].len || memcmp(now, before[i].data, len) != 0)
            fail_msg("figures/%s changed on `report --from`", before[i].name);
        free(now);
        free(before[i].data);
    }
    if (pdf_dates_masked > 0)
        printf("note: %d PDF figures differ only in their /CreationDate (masked)\n", pdf_dates_masked);
    free(s0);
    free(s1);
    free(html0);
    free(html1);
}

static void test_bad_input(void **state)
{
    (void)state;
    char path[600];
    snprintf(path, sizeof path, "%s/bad.ini", work);
    FILE *f = fopen(path, "wb");
    fputs("[case]\nid = bad\n[pair]\nhelix_angle_deg = 95\n", f);
    fclose(f);
    char err[8192];
    assert_int_equal(run("report bad.ini --out badout", err, sizeof err), 2);
    int lines = 0;
    for (const char *p = err; *p; p++)
        lines += *p == '\n';
    assert_int_equal(lines, 1);
    snprintf(path, sizeof path, "%s/badout", work);
    assert_false(exists(path));
    /* and the two forms exclude each other */
    assert_int_equal(run("report short.ini --from rep", err, sizeof err), 2);
}

/* Whether text holds "nan" or "inf" as a word (case-insensitive): a
 * printed non-finite number, not "resonance" or "info". */
static const char *nonfinite_word(const char *text)
{
    for (const char *p = text; *p; p++) {
        static const char *const words[2] = {"nan", "inf"};
        for (int w = 0; w < 2; w++) {
            if (strncasecmp(p, words[w], 3) != 0)
                continue;
            bool before = p > text && ((p[-1] | 32) >= 'a' && (p[-1] | 32) <= 'z');
            bool after = (p[3] | 32) >= 'a' && (p[3] | 32) <= 'z';
            if (!before && !after)
                return p;
        }
    }
    return NULL;
}

/* figures/<name>.png decodes and has the size the page gives it. */
static void png_decodes(const char *dir, const char *html, const char *name)
{
    char path[900], tag[256];
    snprintf(path, sizeof path, "%s/figures/%s.png", dir, name);
    cairo_surface_t *sf = cairo_image_surface_create_from_png(path);
    if (cairo_surface_status(sf) != CAIRO_STATUS_SUCCESS)
        fail_msg("%s does not decode: %s", path,
                 cairo_status_to_string(cairo_surface_status(sf)));
    snprintf(tag, sizeof tag, "<img src=\"figures/%s.png\" width=\"%d\" height=\"%d\"", name,
             cairo_image_surface_get_width(sf), cairo_image_surface_get_height(sf));
    if (strstr(html, tag) == NULL)
        fail_msg("the page does not show %s at its decoded size (%s)", name, tag);
    cairo_surface_destroy(sf);
}

static void test_failed_case(void **state)
{
    char *ini = gd_test_read_file(GD_SOURCE_DIR "/examples/paper.ini", NULL);
    assert_non_null(ini);
    gd_test_replace(&ini, "t_end_s = 1.0", "t_end_s = 0.2");
    gd_test_replace(&ini, "t_steady_s = 0.5", "t_steady_s = 0.1");
    gd_test_replace(&ini, "steps_per_mesh_period = auto", "steps_per_mesh_period = 128");
    /* RK4 refuses that step for 1e17 N/m up front (exit 2); the adaptive
     * method takes it and fails in the solver, which is what this tests. */
    gd_test_replace(&ini, "method = rk4", "method = adaptive");
    gd_test_replace(&ini, "ids = torque-100, torque-200, torque-300",
            "ids = torque-100, torque-200, torque-300\n"
            "pinion.support_stiffness_y_N_per_m = 7.6e8, 7.6e8, 1e17");
    char path[900];
    snprintf(path, sizeof path, "%s/fail.ini", work);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(ini, f);
    fclose(f);
    free(ini);
    char err[8192];
    assert_int_equal(run("report fail.ini --out failrep", err, sizeof err), 1);
    assert_non_null(strstr(err, "torque-300"));

    char saved[sizeof outdir];
    snprintf(saved, sizeof saved, "%s", outdir);
    snprintf(outdir, sizeof outdir, "%s/failrep", work);

    /* provenance.json: the mark and the message */
    snprintf(path, sizeof path, "%s/provenance.json", outdir);
    char *pj = gd_test_read_file(path, NULL);
    assert_non_null(pj);
    cJSON *prov = cJSON_Parse(pj);
    free(pj);
    assert_non_null(prov);
    const char *msg = NULL;
    int written = 0, not_written = 0;
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItem(prov, "cases"))
    {
        const char *id = cJSON_GetStringValue(cJSON_GetObjectItem(c, "id"));
        bool w = cJSON_IsTrue(cJSON_GetObjectItem(c, "written"));
        written += w;
        not_written += !w;
        if (strcmp(id, "torque-300") == 0) {
            assert_false(w);
            msg = cJSON_GetStringValue(cJSON_GetObjectItem(c, "error"));
        } else {
            assert_null(cJSON_GetObjectItem(c, "error"));
        }
    }
    assert_int_equal(written, 5);
    assert_int_equal(not_written, 1);
    assert_non_null(msg);
    assert_non_null(strstr(msg, "t = ")); /* the divergence names its time */
    /* the message has nothing to escape, so the page shows it verbatim */
    assert_null(strpbrk(msg, "&<>\""));

    char *html = index_html();
    const char *bad = nonfinite_word(html);
    if (bad != NULL)
        fail_msg("index.html prints a non-finite number: \"%.40s\"", bad > html + 20 ? bad - 20 : bad);
    /* the summary says it first: before the model section */
    const char *summary = strstr(html, "<section id=\"summary\">");
    const char *model = strstr(html, "<section id=\"model\">");
    assert_non_null(summary);
    assert_non_null(model);
    const char *note = strstr(summary, "1 of 6 cases failed");
    assert_non_null(note);
    assert_true(note < model);
    const char *named = strstr(summary, "data-failed-case=\"torque-300\"");
    assert_non_null(named);
    assert_true(named < model);
    const char *said = strstr(named, msg);
    assert_non_null(said);
    assert_true(said < model);
    /* the cases table: torque-300's row says failed, with the message */
    const char *row = strstr(summary, "<span class=\"caseid\">torque-300</span></th>");
    assert_non_null(row);
    const char *row_end = strstr(row, "</tr>");
    const char *cell = strstr(row, "<strong>failed</strong>: ");
    assert_non_null(cell);
    assert_true(cell < row_end);
    assert_true(strstr(cell, msg) == cell + strlen("<strong>failed</strong>: "));
    /* claims that need 300 N m: not evaluated, naming the case */
    const char *claims = strstr(html, "<section id=\"claims\">");
    assert_non_null(claims);
    int not_eval = 0;
    for (const char *p = strstr(claims, "not evaluated (case <span class=\"caseid\">torque-300</span> failed)");
         p; p = strstr(p + 1, "not evaluated (case <span class=\"caseid\">torque-300</span> failed)"))
        not_eval++;
    assert_true(not_eval >= 2); /* the verdict cell and the reason of each such claim */
    assert_non_null(strstr(claims, "data-claim=\"yp-amp-torque\" data-verdict=\"not computed\""));
    /* claims of the helix study are still evaluated */
    assert_non_null(strstr(claims, "data-claim=\"fz-mean-helix\" data-verdict=\"reproduced\""));
    /* the audit leaves it out: five cases audited */
    snprintf(path, sizeof path, "%s/audit.json", outdir);
    char *aj = gd_test_read_file(path, NULL);
    assert_non_null(aj);
    cJSON *audit = cJSON_Parse(aj);
    free(aj);
    assert_non_null(audit);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(audit, "cases")), 5);
    cJSON_Delete(audit);
    const char *audit_sec = strstr(html, "<section id=\"audit\">");
    assert_non_null(audit_sec);
    assert_non_null(strstr(audit_sec, "left out of the audit"));

    /* figures: none of torque-300, all of the others, decoding */
    snprintf(path, sizeof path, "%s/figures/torque-300_delta.png", outdir);
    assert_false(exists(path));
    assert_null(strstr(html, "figures/torque-300"));
    static const char *const ids[5] = {"helix-10", "helix-18", "helix-25", "torque-100",
                                       "torque-200"};
    static const char *const kinds[3] = {"delta", "phase", "campbell"};
    char name[128];
    for (int i = 0; i < 5; i++)
        for (int k = 0; k < 3; k++) {
            /* the torque cases share helix-10's modes: its Campbell
             * diagram is theirs (drawn once) */
            if (k == 2 && i >= 3)
                continue;
            snprintf(name, sizeof name, "%s_%s", ids[i], kinds[k]);
            png_decodes(outdir, html, name);
        }
    png_decodes(outdir, html, "stiffness");
    png_decodes(outdir, html, "helix_trend");
    png_decodes(outdir, html, "torque_trend"); /* two points left: still a line */
    /* the torque trend's data: the two solved torques only */
    snprintf(path, sizeof path, "%s/figures/torque_trend.csv", outdir);
    char *csv = gd_test_read_file(path, NULL);
    assert_non_null(csv);
    assert_null(nonfinite_word(csv));
    free(csv);

    /* every link exists and every sourced cell matches its file */
    test_links_exist(state);
    test_cells_match_files(state);

    /* --from: the same page, and exit 1 again */
    assert_int_equal(run("report --from failrep", err, sizeof err), 1);
    char *html1 = index_html();
    char *s0 = stable_part(html), *s1 = stable_part(html1);
    assert_string_equal(s0, s1);
    free(s0);
    free(s1);
    free(html1);
    free(html);
    cJSON_Delete(prov);
    snprintf(outdir, sizeof outdir, "%s", saved);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_files_exist),
        cmocka_unit_test(test_links_exist),
        cmocka_unit_test(test_cells_match_files),
        cmocka_unit_test(test_title_escaped),
        cmocka_unit_test(test_claims),
        cmocka_unit_test(test_printed_sign_eigenvalue),
        cmocka_unit_test(test_register_origins),
        cmocka_unit_test(test_round_off_shown_as_zero),
        cmocka_unit_test(test_animation_section),
        cmocka_unit_test(test_from_reproduces),
        cmocka_unit_test(test_from_without_animation),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_failed_case),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
