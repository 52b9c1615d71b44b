/* gd_sweep_output.c — every [sweep NAME] of a case list run into its folder
 * OUT/<NAME>/ (geardyn/sweep.h; README.md, "Output files", Sweep folders):
 * the directions of all sweeps solved by `jobs` threads (gd_parallel.h),
 * each holding its share of the directions in the lanes of the batched RK4
 * at once (gd_sweep_solve_pool, GD_BATCH_LANES as for a study; one
 * direction a thread, or lanes 1, is the scalar path), then
 * each sweep's files written into its temporary folder and committed whole
 * (gd_casedir.h), in file order.
 *
 * Jumps: where the up and the down branch, at the same swept value, differ
 * in delta p2p by more than GD_SWEEP_JUMP_THRESHOLD of the larger (measure()
 * says why not delta rms); each run of such points, runs one agreeing
 * point apart merged, is one interval [from, to] (its first and last point).
 * Inside it (and one point either side) each branch's jump is the pair of
 * neighbouring points with the largest ratio of delta p2p (README, Output files,
 * jumps.json), at the midpoint of their values; null when that ratio is below
 * 1 + GD_SWEEP_JUMP_THRESHOLD.
 *
 * Resonances: the modes of the base case's model whose mesh strain share is
 * at least GD_SWEEP_MESH_SHARE_MIN, primary f_m = f_i / h (h = 1..4) and
 * parametric f_m = 2 f_i / n (n = 1, 2), kept when the speed is inside the
 * swept range; only for a sweep of operation.pinion_speed_rpm.
 *
 * No wall time goes into a file (byte identity across runs and --jobs).
 */
#include "geardyn/sweep.h"

#include <assert.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "gd_atomic_file.h"
#include "gd_casedir.h"
#include "gd_clock.h"
#include "gd_format.h"
#include "gd_json.h"
#include "gd_output.h"
#include "gd_parallel.h"
#include "gd_rating_output.h"
#include "gd_resonance.h"
#include "gd_sweep_impl.h"
#include "geardyn/modes.h"
#include "geardyn/solve.h"
#include "geardyn/study.h"

#define SPEED_KEY "operation.pinion_speed_rpm"

/* ---- a text buffer ----------------------------------------------------- */

typedef struct {
    char *p;
    size_t n, cap;
    bool failed;
} text;

static void put(text *t, const char *s, size_t len)
{
    if (t->failed)
        return;
    if (t->n + len + 1 > t->cap) {
        size_t cap = t->cap ? t->cap : 1 << 16;
        while (cap < t->n + len + 1)
            cap *= 2;
        char *q = realloc(t->p, cap);
        if (q == NULL) {
            t->failed = true;
            return;
        }
        t->p = q;
        t->cap = cap;
    }
    memcpy(t->p + t->n, s, len);
    t->n += len;
    t->p[t->n] = '\0';
}

static void puts_(text *t, const char *s) { put(t, s, strlen(s)); }

/* ",%.17g" */
static void put_num(text *t, double x)
{
    char buf[40];
    buf[0] = ',';
    size_t len = gd_format_double17(x, buf + 1);
    put(t, buf, len + 1);
}

static void put_head(text *t, const char *dir, size_t index, double speed)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%s,%zu", dir, index);
    puts_(t, buf);
    put_num(t, speed);
}

static gd_status write_text(const char *dir, const char *name, text *t, gd_error *err)
{
    char path[GD_ATOMIC_PATH_MAX];
    if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, name) >= sizeof path)
        return gd_error_set(err, GD_ERR_IO, "'%s/%s': path too long", dir, name);
    if (t->failed)
        return gd_error_set(err, GD_ERR_NOMEM, "'%s': out of memory", path);
    return gd_atomic_file_write_all(path, t->p != NULL ? t->p : "", t->n, err);
}

/* ---- one sweep's results ----------------------------------------------- */

typedef struct {
    const gd_sweep_spec *s;
    size_t n_dirs;
    gd_sweep_direction dirs[2];
    gd_sweep_point *points[2];     /* [points] each, in sweep order */
    double *poincare[2];           /* [2 points record_periods] each */
    gd_status st[2];
    gd_error err[2];
    gd_casedir cd;
    bool begun;
} sweep_run;

static const char *dir_name(gd_sweep_direction d) { return d == GD_SWEEP_UP ? "up" : "down"; }

static gd_status write_sweep_csv(const char *dir, const sweep_run *w, gd_error *err)
{
    text t = {0};
    puts_(&t, "direction,index,pinion_speed_rpm,mesh_frequency_Hz,delta_rms_m,delta_p2p_m,"
              "delta_min_m,F_n_max_N,F_n_min_N,dynamic_factor,contact_loss_time_fraction,"
              "backside_time_fraction,periodicity,delta_order_0.5_m,delta_order_1_m,"
              "delta_order_2_m,delta_order_3_m,settled,swept_value\n");
    for (size_t d = 0; d < w->n_dirs; d++)
        for (size_t k = 0; k < (size_t)w->s->points; k++) {
            const gd_sweep_point *p = &w->points[d][k];
            put_head(&t, dir_name(w->dirs[d]), k, p->pinion_speed_rpm);
            const double v[] = {p->mesh_frequency_Hz, p->delta_rms_m,    p->delta_p2p_m,
                                p->delta_min_m,       p->F_n_max_N,      p->F_n_min_N,
                                p->dynamic_factor,    p->contact_loss_time_fraction,
                                p->backside_time_fraction};
            for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
                put_num(&t, v[i]);
            puts_(&t, ",");
            puts_(&t, p->periodicity);
            /* orders 0.5, 1, 2, 3 are order_m[0], [1], [3], [5] */
            put_num(&t, p->order_m[0]);
            put_num(&t, p->order_m[1]);
            put_num(&t, p->order_m[3]);
            put_num(&t, p->order_m[5]);
            puts_(&t, p->settled ? ",1" : ",0");
            put_num(&t, p->swept_value);
            puts_(&t, "\n");
        }
    gd_status st = write_text(dir, "sweep.csv", &t, err);
    free(t.p);
    return st;
}

/* rating.csv (the file has [rating]): each point rated at its own value of
 * the swept key, K_v,sim = its dynamic_factor, method B's K_v at its
 * speed. */
static gd_status write_rating_csv(const char *dir, const sweep_run *w, gd_error *err)
{
    text t = {0};
    puts_(&t, "direction,index,pinion_speed_rpm,K_v_method_B,K_v_sim,S_H_pinion_B,S_H_gear_B,"
              "S_F_pinion_B,S_F_gear_B,S_H_pinion_sim,S_H_gear_sim,S_F_pinion_sim,"
              "S_F_gear_sim\n");
    gd_status st = GD_OK;
    for (size_t d = 0; d < w->n_dirs && st == GD_OK; d++)
        for (size_t k = 0; k < (size_t)w->s->points && st == GD_OK; k++) {
            const gd_sweep_point *p = &w->points[d][k];
            gd_rating_result r;
            st = gd_rating_output_sweep_point(w->s, p->swept_value, p->dynamic_factor, &r, err);
            if (st != GD_OK)
                break;
            put_head(&t, dir_name(w->dirs[d]), k, p->pinion_speed_rpm);
            const gd_rating_dynamic *b = &r.method_B, *m = &r.simulated;
            const double v[] = {b->K_v,       m->K_v,       b->pinion.S_H, b->gear.S_H,
                                b->pinion.S_F, b->gear.S_F, m->pinion.S_H, m->gear.S_H,
                                m->pinion.S_F, m->gear.S_F};
            for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
                put_num(&t, v[i]);
            puts_(&t, "\n");
        }
    if (st == GD_OK)
        st = write_text(dir, "rating.csv", &t, err);
    free(t.p);
    return st;
}

static gd_status write_orders_csv(const char *dir, const sweep_run *w, gd_error *err)
{
    text t = {0};
    puts_(&t, "direction,index,pinion_speed_rpm");
    for (int m = 1; m <= GD_SWEEP_ORDERS; m++) {
        char buf[32];
        if (m % 2 == 0)
            snprintf(buf, sizeof buf, ",order_%d_m", m / 2);
        else
            snprintf(buf, sizeof buf, ",order_%d.5_m", m / 2);
        puts_(&t, buf);
    }
    puts_(&t, "\n");
    for (size_t d = 0; d < w->n_dirs; d++)
        for (size_t k = 0; k < (size_t)w->s->points; k++) {
            const gd_sweep_point *p = &w->points[d][k];
            put_head(&t, dir_name(w->dirs[d]), k, p->pinion_speed_rpm);
            for (int m = 0; m < GD_SWEEP_ORDERS; m++)
                put_num(&t, p->order_m[m]);
            puts_(&t, "\n");
        }
    gd_status st = write_text(dir, "orders.csv", &t, err);
    free(t.p);
    return st;
}

static gd_status write_poincare_csv(const char *dir, const sweep_run *w, gd_error *err)
{
    text t = {0};
    const size_t P = (size_t)w->s->record_periods;
    puts_(&t, "direction,index,pinion_speed_rpm,period,delta_m,delta_dot_m_per_s\n");
    for (size_t d = 0; d < w->n_dirs; d++)
        for (size_t k = 0; k < (size_t)w->s->points; k++) {
            const gd_sweep_point *p = &w->points[d][k];
            const double *q = w->poincare[d] + 2 * k * P;
            for (size_t j = 0; j < P; j++) {
                put_head(&t, dir_name(w->dirs[d]), k, p->pinion_speed_rpm);
                char buf[32];
                snprintf(buf, sizeof buf, ",%zu", j);
                puts_(&t, buf);
                put_num(&t, q[2 * j]);
                put_num(&t, q[2 * j + 1]);
                puts_(&t, "\n");
            }
        }
    gd_status st = write_text(dir, "poincare.csv", &t, err);
    free(t.p);
    return st;
}

/* The unit of a key from the end of its name ("rpm" of pinion_speed_rpm);
 * "1" for a ratio. */
static const char *key_unit(const char *key)
{
    static const char *const units[] = {"N_s_per_m", "N_per_m2", "N_per_m", "kg_per_m3",
                                        "kg_m2",     "N_m",      "rpm",     "um",
                                        "mm",        "deg",      "kg"};
    const size_t n = strlen(key);
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++) {
        const size_t u = strlen(units[i]);
        if (n > u + 1 && key[n - u - 1] == '_' && strcmp(key + n - u, units[i]) == 0)
            return units[i];
    }
    return "1";
}

/* What up and down are compared by: delta p2p, the range of the vibration.
 * Not delta rms: it is dominated by the static D + F / k_mean (54 um in
 * examples/speed_sweep.ini against 1-14 um of vibration), so branches
 * whose p2p differ by half differ in rms by 1-2 %. */
static double measure(const gd_sweep_point *p) { return p->delta_p2p_m; }

static double jump_in(const gd_sweep_point *pts, size_t n, bool down, size_t lo, size_t hi)
{
    /* pts in sweep order; lo..hi ascending indices (clamped). */
    double best = 1.0, at = NAN;
    for (size_t i = lo; i < hi; i++) {
        const gd_sweep_point *a = &pts[down ? n - 1 - i : i];
        const gd_sweep_point *b = &pts[down ? n - 2 - i : i + 1];
        const double x = measure(a), y = measure(b);
        if (!(x > 0.0 && y > 0.0))
            continue;
        const double r = x > y ? x / y : y / x;
        if (r > best) {
            best = r;
            at = 0.5 * (a->swept_value + b->swept_value);
        }
    }
    return best >= 1.0 + GD_SWEEP_JUMP_THRESHOLD ? at : NAN;
}

static cJSON *jumps_json(const sweep_run *w, const gd_model *base, gd_error *err, gd_status *st)
{
    const gd_sweep_spec *s = w->s;
    cJSON *o = cJSON_CreateObject();
    bool ok = gd_json_add(o, "sweep", cJSON_CreateString(s->name)) &&
              gd_json_add(o, "key", cJSON_CreateString(s->key)) &&
              gd_json_add(o, "unit", cJSON_CreateString(key_unit(s->key))) &&
              gd_json_add(o, "measure", cJSON_CreateString("delta_p2p_m")) &&
              gd_json_add_number(o, "threshold_relative", GD_SWEEP_JUMP_THRESHOLD);
    cJSON *jumps = cJSON_CreateArray();
    ok = ok && gd_json_add(o, "jumps", jumps);
    const size_t n = (size_t)s->points;
    if (ok && w->n_dirs == 2) {
        const gd_sweep_point *up = w->points[0], *dn = w->points[1];
        bool *differs = calloc(n, sizeof *differs);
        double *rel = calloc(n, sizeof *rel);
        ok = differs != NULL && rel != NULL;
        for (size_t j = 0; ok && j < n; j++) {
            const double a = measure(&up[j]), b = measure(&dn[n - 1 - j]);
            rel[j] = fabs(a - b) / fmax(fabs(a), fabs(b));
            differs[j] = rel[j] > GD_SWEEP_JUMP_THRESHOLD;
        }
        size_t i = 0;
        while (ok && i < n) {
            if (!differs[i]) {
                i++;
                continue;
            }
            /* the run from i, across gaps of one agreeing point */
            size_t last = i;
            for (size_t j = i + 1; j < n && j <= last + 2; j++)
                if (differs[j])
                    last = j;
            double d = 0.0;
            for (size_t j = i; j <= last; j++)
                d = fmax(d, rel[j]);
            const size_t lo = i > 0 ? i - 1 : 0, hi = last + 1 < n ? last + 1 : n - 1;
            cJSON *jmp = cJSON_CreateObject();
            ok = gd_json_append(jumps, jmp) &&
                 gd_json_add_number(jmp, "from", up[i].swept_value) &&
                 gd_json_add_number(jmp, "to", up[last].swept_value) &&
                 gd_json_add_number(jmp, "jump_up", jump_in(up, n, false, lo, hi)) &&
                 gd_json_add_number(jmp, "jump_down", jump_in(dn, n, true, lo, hi)) &&
                 gd_json_add_number(jmp, "max_relative_difference", d);
            i = last + 1;
        }
        free(differs);
        free(rel);
    }
    cJSON *res = cJSON_CreateArray();
    ok = ok && gd_json_add(o, "resonances", res);
    if (ok && strcmp(s->key, SPEED_KEY) == 0) {
        gd_modes modes;
        gd_resonance r;
        *st = gd_modes_compute(base, &modes, err);
        if (*st == GD_OK)
            *st = gd_resonance_compute(base, &modes, &r, err);
        if (*st != GD_OK) {
            cJSON_Delete(o);
            return NULL;
        }
        const int z = base->pinion.teeth;
        for (int i = 0; ok && i < GD_DOF; i++) {
            const gd_mode_energy *e = &r.mode[i];
            if (e->rigid || !(e->strain_mesh >= GD_SWEEP_MESH_SHARE_MIN))
                continue;
            for (int kind = 0; kind < 2; kind++)
                for (int h = 1; ok && h <= (kind == 0 ? 4 : 2); h++) {
                    const double rpm = kind == 0 ? gd_resonance_speed_rpm(e->frequency_Hz, h, z)
                                                 : gd_resonance_speed_rpm(2.0 * e->frequency_Hz,
                                                                          h, z);
                    if (!(rpm >= s->from && rpm <= s->to))
                        continue;
                    cJSON *x = cJSON_CreateObject();
                    ok = gd_json_append(res, x) && gd_json_add_number(x, "mode", i) &&
                         gd_json_add_number(x, "natural_frequency_Hz", e->frequency_Hz) &&
                         gd_json_add(x, "kind",
                                     cJSON_CreateString(kind == 0 ? "primary" : "parametric")) &&
                         gd_json_add_number(x, kind == 0 ? "harmonic" : "n", h) &&
                         gd_json_add_number(x, "mesh_strain_share", e->strain_mesh) &&
                         gd_json_add_number(x, "pinion_speed_rpm", rpm);
                }
        }
    }
    return gd_json_finish(o, ok);
}

static cJSON *summary_json(const sweep_run *w)
{
    const gd_sweep_spec *s = w->s;
    const size_t n = (size_t)s->points;
    cJSON *o = cJSON_CreateObject();
    cJSON *dirs = cJSON_CreateArray();
    bool ok = gd_json_add(o, "sweep", cJSON_CreateString(s->name)) &&
              gd_json_add(o, "key", cJSON_CreateString(s->key)) &&
              gd_json_add(o, "unit", cJSON_CreateString(key_unit(s->key))) &&
              gd_json_add_number(o, "points", (double)n) && gd_json_add(o, "directions", dirs);
    int settle_max = 0;
    size_t not_settled = 0;
    const gd_sweep_point *best = NULL;
    size_t best_d = 0;
    for (size_t d = 0; ok && d < w->n_dirs; d++) {
        ok = gd_json_append(dirs, cJSON_CreateString(dir_name(w->dirs[d])));
        for (size_t k = 0; k < n; k++) {
            const gd_sweep_point *p = &w->points[d][k];
            if (p->settle_periods > settle_max)
                settle_max = p->settle_periods;
            not_settled += !p->settled;
            if (best == NULL || p->dynamic_factor > best->dynamic_factor) {
                best = p;
                best_d = d;
            }
        }
    }
    /* settle_periods: the most any point used (auto varies with the speed). */
    ok = ok && gd_json_add_number(o, "settle_periods", settle_max) &&
         gd_json_add(o, "settle_periods_auto", cJSON_CreateBool(s->settle_periods < 0)) &&
         gd_json_add_number(o, "record_periods", s->record_periods);
    cJSON *df = cJSON_CreateObject();
    ok = ok && gd_json_add(o, "dynamic_factor_max", df) && best != NULL &&
         gd_json_add_number(df, "value", best->dynamic_factor) &&
         gd_json_add_number(df, "pinion_speed_rpm", best->pinion_speed_rpm) &&
         gd_json_add_number(df, "swept_value", best->swept_value) &&
         gd_json_add(df, "direction", cJSON_CreateString(dir_name(w->dirs[best_d])));
    cJSON *fl = cJSON_CreateObject();
    ok = ok && gd_json_add(o, "first_contact_loss", fl);
    for (size_t d = 0; ok && d < w->n_dirs; d++) {
        double at = NAN;
        for (size_t k = 0; k < n && isnan(at); k++)
            if (w->points[d][k].contact_loss_time_fraction > 0.0)
                at = w->points[d][k].pinion_speed_rpm;
        ok = gd_json_add_number(fl, dir_name(w->dirs[d]), at);
    }
    ok = ok && gd_json_add_number(o, "not_settled_points", (double)not_settled);
    return gd_json_finish(o, ok);
}

static gd_status write_sweep_files(const sweep_run *w, const char *dir, gd_error *err)
{
    gd_model base;
    gd_status st = gd_model_resolve(&w->s->base, &base, err);
    if (st != GD_OK)
        return st;
    char path[GD_ATOMIC_PATH_MAX];
    if ((size_t)snprintf(path, sizeof path, "%s/params.json", dir) >= sizeof path)
        st = gd_error_set(err, GD_ERR_IO, "'%s': path too long", dir);
    if (st == GD_OK)
        st = gd_output_write_params(path, &base, err);
    if (st == GD_OK)
        st = write_sweep_csv(dir, w, err);
    if (st == GD_OK && w->s->base.rating.enabled)
        st = write_rating_csv(dir, w, err);
    if (st == GD_OK)
        st = write_orders_csv(dir, w, err);
    if (st == GD_OK)
        st = write_poincare_csv(dir, w, err);
    if (st == GD_OK) {
        cJSON *j = jumps_json(w, &base, err, &st);
        if (st == GD_OK)
            st = gd_json_write_file_in(dir, "jumps.json", j, err);
    }
    if (st == GD_OK)
        st = gd_json_write_file_in(dir, "summary.json", summary_json(w), err);
    gd_model_fini(&base);
    return st;
}

/* ---- the parallel run -------------------------------------------------- */

typedef struct {
    sweep_run *run;
    size_t d;
} branch_item;

typedef struct run_ctx run_ctx;

typedef struct {
    run_ctx *c;
    const branch_item *it;
} point_ctx;

struct run_ctx {
    sweep_run *runs;
    branch_item *items;
    gd_sweep_branch_job *jobs;     /* [items], the directions for the threads */
    point_ctx *pctx;               /* [items], their progress callbacks' context */
    gd_sweep_pool pool;
    int hold, lanes;               /* directions each thread holds; the lane width */
    gd_sweep_progress_fn progress;
    void *user;
    pthread_mutex_t lock;
    size_t done, total;
    double t0;
};

static void on_point(size_t k, void *user)
{
    point_ctx *p = user;
    run_ctx *c = p->c;
    const sweep_run *w = p->it->run;
    pthread_mutex_lock(&c->lock);
    c->done++;
    if (c->progress != NULL) {
        const gd_sweep_point *pt = &w->points[p->it->d][k];
        gd_sweep_event ev = {GD_SWEEP_POINT, w->s->name, dir_name(w->dirs[p->it->d]), k,
                             (size_t)w->s->points, pt->swept_value, pt->pinion_speed_rpm,
                             c->done, c->total, gd_clock_seconds() - c->t0, NULL};
        c->progress(&ev, c->user);
    }
    pthread_mutex_unlock(&c->lock);
}

/* One thread's work: directions from the pool until it is empty. */
static void work(size_t i, int worker, void *ctx)
{
    (void)i;
    (void)worker;
    run_ctx *c = ctx;
    gd_sweep_solve_pool(&c->pool, c->hold, c->lanes);
}

/* The lane width for hold directions: the narrowest that holds them. */
static int lanes_for(int hold) { return hold <= 1 ? 1 : hold <= 2 ? 2 : hold <= 4 ? 4 : 8; }

static void tell(run_ctx *c, gd_sweep_event_kind kind, const gd_sweep_spec *s, const char *msg)
{
    if (c->progress == NULL)
        return;
    gd_sweep_event ev = {kind, s->name, NULL, 0, (size_t)s->points, 0.0, 0.0, c->done,
                         c->total, gd_clock_seconds() - c->t0, msg};
    c->progress(&ev, c->user);
}

gd_status gd_sweep_run_all(const gd_case_list *list, int jobs, const char *out_dir,
                           gd_sweep_progress_fn progress, void *user, gd_sweep_outcome *out,
                           gd_error *err)
{
    assert(list != NULL && out_dir != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    const size_t ns = list->n_sweeps;
    out->sweeps = ns;
    if (ns == 0)
        return GD_OK;
    /* GD_BATCH_LANES as the study reads it (gd_study_options_default). */
    gd_study_options so;
    gd_study_options_default(&so);
    const int lanes = so.batch_lanes == 0 ? GD_BATCH_LANES_DEFAULT : so.batch_lanes;
    if (lanes != 1 && lanes != 2 && lanes != 4 && lanes != 8) {
        out->failed = ns;
        return gd_error_set(err, GD_ERR_INPUT, "GD_BATCH_LANES=%s: not 0, 1, 2, 4 or 8: "
                            "nothing solved", getenv("GD_BATCH_LANES"));
    }
    run_ctx c = {0};
    c.progress = progress;
    c.user = user;
    c.t0 = gd_clock_seconds();
    pthread_mutex_init(&c.lock, NULL);
    c.runs = calloc(ns, sizeof *c.runs);
    c.items = calloc(2 * ns, sizeof *c.items);
    c.jobs = calloc(2 * ns, sizeof *c.jobs);
    c.pctx = calloc(2 * ns, sizeof *c.pctx);
    gd_status first = GD_OK;
    gd_error first_err;
    gd_error_init(&first_err);
    size_t n_items = 0;
    if (c.runs == NULL || c.items == NULL || c.jobs == NULL || c.pctx == NULL) {
        free(c.runs);
        free(c.items);
        free(c.jobs);
        free(c.pctx);
        pthread_mutex_destroy(&c.lock);
        out->failed = ns;
        return gd_error_set(err, GD_ERR_NOMEM, "sweeps: out of memory: nothing solved");
    }
    for (size_t i = 0; i < ns; i++) {
        sweep_run *w = &c.runs[i];
        w->s = &list->sweeps[i];
        if (w->s->direction & GD_SWEEP_UP)
            w->dirs[w->n_dirs++] = GD_SWEEP_UP;
        if (w->s->direction & GD_SWEEP_DOWN)
            w->dirs[w->n_dirs++] = GD_SWEEP_DOWN;
        const size_t n = (size_t)w->s->points, P = (size_t)w->s->record_periods;
        gd_status st = GD_OK;
        gd_error e;
        gd_error_init(&e);
        for (size_t d = 0; d < w->n_dirs && st == GD_OK; d++) {
            w->points[d] = calloc(n, sizeof *w->points[d]);
            w->poincare[d] = calloc(2 * n * P, sizeof *w->poincare[d]);
            if (w->points[d] == NULL || w->poincare[d] == NULL)
                st = gd_error_set(&e, GD_ERR_NOMEM, "sweep '%s': out of memory", w->s->name);
        }
        if (st == GD_OK)
            st = gd_casedir_begin(&w->cd, out_dir, w->s->name, &e);
        w->begun = st == GD_OK;
        w->st[0] = w->st[1] = st;
        if (st != GD_OK) {
            w->err[0] = e;
            continue;
        }
        for (size_t d = 0; d < w->n_dirs; d++) {
            c.items[n_items++] = (branch_item){w, d};
            c.total += n;
        }
    }
    /* The directions of all sweeps shared by the threads, each holding its
     * share of them (at most the lane width) in the lanes at once. */
    for (size_t i = 0; i < n_items; i++) {
        const branch_item *it = &c.items[i];
        sweep_run *w = it->run;
        c.pctx[i] = (point_ctx){&c, it};
        c.jobs[i] = (gd_sweep_branch_job){w->s, w->dirs[it->d], w->points[it->d],
                                          w->poincare[it->d], w->cd.tmp_path, on_point,
                                          &c.pctx[i], GD_OK, {0}};
    }
    const size_t threads = jobs > 1 ? ((size_t)jobs < n_items ? (size_t)jobs : n_items) : 1;
    const size_t share = n_items > 0 ? (n_items + threads - 1) / threads : 0;
    c.hold = lanes == 1 ? 1 : share < (size_t)lanes ? (int)share : lanes;
    c.lanes = lanes_for(c.hold);
    c.pool.jobs = c.jobs;
    c.pool.count = n_items;
    c.pool.next = 0;
    pthread_mutex_init(&c.pool.lock, NULL);
    const gd_parallel_loop loop = {NULL, work, NULL, &c};
    gd_error perr;
    gd_error_init(&perr);
    if (n_items > 0 && gd_parallel_run(threads, jobs, &loop, &perr) != GD_OK)
        for (size_t i = 0; i < ns; i++) {
            c.runs[i].st[0] = perr.status;
            c.runs[i].err[0] = perr;
        }
    else
        for (size_t i = 0; i < n_items; i++) {
            sweep_run *w = c.items[i].run;
            w->st[c.items[i].d] = c.jobs[i].status;
            w->err[c.items[i].d] = c.jobs[i].err;
        }
    pthread_mutex_destroy(&c.pool.lock);
    for (size_t i = 0; i < ns; i++) {
        sweep_run *w = &c.runs[i];
        gd_status st = GD_OK;
        gd_error e;
        gd_error_init(&e);
        for (size_t d = 0; d < 2 && st == GD_OK; d++)
            if (w->st[d] != GD_OK) {
                st = w->st[d];
                e = w->err[d];
            }
        if (st == GD_OK)
            st = write_sweep_files(w, w->cd.tmp_path, &e);
        if (st == GD_OK)
            st = gd_casedir_commit(&w->cd, &e);
        else if (w->begun)
            gd_casedir_abort(&w->cd);
        if (st == GD_OK) {
            out->points += w->n_dirs * (size_t)w->s->points;
            tell(&c, GD_SWEEP_WROTE, w->s, NULL);
        } else {
            out->failed++;
            tell(&c, GD_SWEEP_FAILED, w->s, e.message);
            if (first == GD_OK) {
                first = st;
                first_err = e;
            }
        }
        for (size_t d = 0; d < 2; d++) {
            free(w->points[d]);
            free(w->poincare[d]);
        }
    }
    out->wall_s = gd_clock_seconds() - c.t0;
    free(c.runs);
    free(c.items);
    free(c.jobs);
    free(c.pctx);
    pthread_mutex_destroy(&c.lock);
    if (first != GD_OK && err != NULL)
        *err = first_err;
    return first;
}
