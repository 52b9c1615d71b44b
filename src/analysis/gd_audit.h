/* gd_audit.h — the numerics audit of one solved case: the
 * checks the report prints, each with a pass mark derived below, and the
 * file DIR/audit.json that carries them.
 *
 * 1. Half step. The case solved again with steps_per_mesh_period and
 *    output_stride doubled (the same row times), and the steady p2p of every
 *    signal compared: rel = |p2p(h/2) - p2p(h)| / den. RK4's global error is
 *    C h^4, so p2p(h) - p2p(h/2) = (1 - 1/16) C h^4: the change is 15/16 of
 *    the base figure's own error (Richardson). Mark: the base figures must
 *    be good to 1e-3 (the report prints three significant figures), so the
 *    change must stay below GD_AUDIT_HALF_STEP_MARK = (15/16) 1e-3.
 * 2. Adaptive. The case solved with the adaptive method (GSL rk8pd at the
 *    model's rtol/atol, default 1e-8/1e-12, rows at the same instants): rel
 *    as above between the two steady p2p. An independent method agreeing to
 *    1e-3 shows the fixed step is not the figure; mark GD_AUDIT_ADAPTIVE_MARK
 *    = 1e-3 (the reference's own error, ~rtol, is far below it).
 *    A case solved with the adaptive method itself is audited the other way
 *    round, so that neither check compares a solve with itself: check 2
 *    solves it with RK4 on the model's grid ("other_method" names it), and
 *    check 1 solves it again adaptively with rtol and atol divided by 16
 *    (the tolerance analogue of halving an order-4 step).
 *    den = max(|p2p(base)|, 1e-6 max(|min|, |max|)): a signal that barely
 *    moves (p2p a millionth of its level) is compared to its level, so that
 *    round-off in a constant does not read as a 100 % change; den = 0 gives
 *    rel = 0 when both are equal, else +Inf. The level of th_p and th_g is
 *    the larger of the two rotations' levels: both carry the rigid-body
 *    position, which is arbitrary (th_g = 0 at the static start), so th_g
 *    at rest has no level of its own and its round-off was its yardstick.
 * 3. Energy balance over the steady window [t_a, t_b] (the case's rows
 *    steady_begin .. rows - 1), from every integration step in it: the case
 *    solved once more with a row at every step of its grid (output_stride
 *    1, streamed; nothing kept), so that audit.json's "rows" is the steps
 *    integrated + 1. The rows at the case's stride are integrated too
 *    coarsely when the response has impacts: the integrands jump or kink
 *    between rows (below), and on examples/rattle.ini, 9 steps a row, the
 *    quadrature's own error read 1.3e-2 where every step reads 3.4e-4.
 *    For RK4 the same solve's rows at the case's stride are the bits of a
 *    solve of the case (the same steps), and give checks 1, 2 and 4 their
 *    base; for the adaptive method, whose steps depend on where the rows
 *    are (every step of dt is reached exactly, which caps its step at dt),
 *    those come from a solve of the case of their own. A caller that
 *    solves an RK4 case anyway may make its solve this one
 *    (gd_audit_early_begin, below; the study does): the audit then does not
 *    solve it again. With the potential V = 1/2 sum k_i q_i^2 + k(t) Phi(delta),
 *    T = 1/2 sum m_i q_i'^2 (vibratory coordinates; the nominal rotation's
 *    power T_p Omega_p - T_g Omega_g is 0 by the torque balance), the
 *    equations of README, The model, give, multiplied by q' and summed,
 *        d(T + V)/dt = P_in - P_diss + k'(t) Phi(delta),
 *        P_in   = T_p th_p' - T_g th_g',
 *        P_diss = sum c_i q_i'^2 + c_m delta'^2  (c_m only in contact when
 *                 damping_in_backlash is false).
 *    With a TE excitation e the mesh terms are of x = delta - e: V holds
 *    k Phi(x), P_diss c_m x'^2, and the excitation adds the power -F_n e'
 *    (counted in W_param); a fluctuating torque adds A sin(W t) th_p'
 *    (counted in W_in, by the same quadrature).
 *    Integrated: W_in + W_param = D + Delta E. Here
 *      W_in    = T_p (th_p(t_b) - th_p(t_a)) - T_g (th_g(t_b) - th_g(t_a)),
 *                exact (P_in is a combination of velocities): no quadrature;
 *      Delta E = E(t_b) - E(t_a), exact from the two rows;
 *      D, W_param: composite trapezoid with Gregory's end corrections
 *                (weights h (3/8, 7/6, 23/24, 1, ..., 1, 23/24, 7/6, 3/8);
 *                two intervals give Simpson, three Simpson's 3/8) over the
 *                steps, h = dt: order 4 for smooth integrands, and with weights
 *                1 in the interior it keeps the trapezoid's spectral
 *                accuracy on a periodic steady state. k' is analytic for
 *                the harmonic model, 0 for iso6336, else a central
 *                difference of k(tau) with dtau = 1e-6 (exact on the
 *                piecewise-linear models away from their breakpoints).
 *    Scale. In a periodic steady state W_in ~ 0 (the relative rotation
 *    R_p th_p - R_g th_g returns) and Delta E ~ 0: the parametric pump
 *    W_param feeds what the dampers take, D. "Input work" is therefore the
 *    energy that flows, the larger of what is supplied and what is taken:
 *        S = max(|W_in| + |W_param|, D + |Delta E|),
 *    floored at GD_AUDIT_ENERGY_FLOOR = 1e-9 of the magnitudes the terms
 *    are computed from, M = max E + |T_p| max|th_p| + |T_g| max|th_g| over
 *    the window: a case at rest (a constant mesh stiffness from the static
 *    start) would otherwise divide round-off by round-off. Its residual is
 *    the rounding of T th (th carries the backlash offset D / R, which
 *    stores no energy) and of E: measured up to 2e-13 M on the paper's pair
 *    at rest (1e-12 of E alone, the former floor, failed it at 1 N m by
 *    0.17), so 1e-9 leaves 4 orders; a working case's flow is far above it
 *    (D ~ 5e-3 M on the paper's pair at 100 N m).
 *        rel_residual = |W_in + W_param - D - Delta E| / S.
 *    Mark GD_AUDIT_ENERGY_MARK = 1e-3: 0.1 % of the energy flow
 *    unaccounted for. What remains in a correct solve is RK4's own energy
 *    error (order 4 in dt) and the quadrature's (order 4 in dt). At an
 *    impact with damping only in contact, c_m x' jumps inside a step: the
 *    trapezoid over that step and RK4's stages across it each miss by
 *    O(dt c_m x'^2), with a sign set by where in the step the impact falls.
 *    Summed over the impacts that is a random walk, whose spread falls as
 *    dt^1 (tests/test_audit.c, test_energy_impacts: the RMS of the
 *    per-period residuals, order 0.94) while one total need not fall from
 *    one step to the next (rattle: 3.4e-4, 3.2e-6, 2.4e-4 at N, 2N, 4N).
 *    The rattle's expected total, 6.4e-3 of a period's D per period over
 *    its 70 periods, is 6.4e-3 / sqrt(70) = 7.6e-4: below the mark, not
 *    by much. Leaving out a term (W_param on a harmonic stiffness) gives ~1.
 *    D and W_param are summed in row order with the trapezoid's and
 *    Gregory's end terms added after the interior, so that a stream of rows
 *    gives the bits the array form gives.
 * 4. Periodicity: gd_periodicity_classify on the base response; passes when
 *    the class is period-n. The streamed audit (gd_audit_case_stream)
 *    classifies the trailing window the case's analysis plan reads (the
 *    last analysis.spectrum_periods mesh periods and the sample after
 *    them, as summary.json's periodicity; all samples when the steady
 *    window is shorter, which is then gd_periodicity_classify bit for bit).
 *
 * Responses that are not periodic. Checks 1 and 2 compare steady p2p, the
 * figures the report prints to three significant figures, and the marks
 * say those figures are good to 1e-3. A chaotic response (rattle's double
 * impacts: check 4 says "not periodic"; gear pairs with backlash go chaotic
 * under such excitation, Kahraman and Singh, J. Sound Vib. 142(1), 1990,
 * 49-75) has no such figure: two solves at h and h/2 leave each other's
 * trajectory after a few Lyapunov times, and a numerical orbit is at best
 * shadowed by some true orbit, not the one from the same start (Hammel,
 * Yorke and Grebogi, J. Complexity 3, 1987, 136-145). What converges with
 * the step is the statistics of the attractor, and the p2p of a finite
 * window is a sample extreme of them with its own sampling spread: on
 * examples/rattle.ini the two halves of one solve's steady window differ
 * by up to 6.5 % in p2p (y_g; five sub-windows by up to 27 %), as much as
 * h against h/2 (6.1 %) or RK4 against rk8pd. Comparing statistics against
 * their spread over sub-windows (batch means) would pass such a case, but
 * it would certify the attractor's statistics, which the report does not
 * print, and not the p2p it does; and its mark (a few standard errors of
 * sub-window batches of a chaotic series) shrinks only as 1/sqrt(window),
 * so a too-coarse step hides in a short window. The audit therefore keeps
 * checks 1 and 2 as they are for every case, and a "not periodic" case
 * fails them, as it fails check 4: the verdict that its p2p figures are
 * not good to 1e-3 at any step is the true one. The energy balance
 * (check 3) must close along whichever trajectory the solve took, and is
 * judged as for any case.
 *
 * Memory. gd_audit_case_stream solves every variant through
 * gd_solve_stream with a sink that keeps running figures only: the steady
 * min and max of every signal (gd_audit_range), the energy balance's sums
 * and its values at the window's ends (from every step), and the
 * periodicity's trailing rows (5 signals at the case's stride, bounded by
 * spectrum_periods, not by t_end).
 *
 * audit.json (timings are not written here, so the file is the same on
 * every run; the report's provenance.json carries them):
 *   {"cases": [{"id": "helix-18", "pass": true,
 *               "half_step": {"signals": {"y_p_m": {"base_p2p": .., "other_p2p": ..,
 *                                                   "rel_change": ..}, ... every column},
 *                             "max_rel_change": 8.2e-7, "worst": "F_z_N",
 *                             "steps_per_mesh_period": [1024, 2048],
 *                             "steps": .., "rejected_steps": 0,     (of the other solve)
 *                             "mark": 9.375e-4, "pass": true},
 *               "adaptive": {the same keys, and "method": "rk8pd" (the other
 *                            method: "rk4" when the case itself is adaptive), "rtol": 1e-8,
 *                            "atol": 1e-12},
 *               "energy": {"t_begin_s": 0.5, "t_end_s": 1.0, "rows": 71681,   (steps + 1)
 *                          "quadrature": "gregory-4",
 *                          "W_in_J": .., "W_param_J": .., "D_J": .., "Delta_E_J": ..,
 *                          "E_begin_J": .., "E_end_J": .., "residual_J": ..,
 *                          "scale_J": .., "rel_residual": .., "mark": 1e-3,
 *                          "pass": true},
 *               "periodicity": {"class": "period-1", "n": 1, "spread": 2e-7,
 *                               "pass": true}}, ...],
 *    "pass_marks": {"half_step": 9.375e-4, "adaptive": 1e-3, "energy": 1e-3,
 *                   "periodicity": "period-n",
 *                   "half_step_basis": "...", ... one sentence each}}
 *   A number that is not finite is written as null; the others read back
 *   to the same double (gd_json.h).
 */
#ifndef GD_AUDIT_H
#define GD_AUDIT_H

#include <stdbool.h>
#include <stddef.h>

#include <cjson/cJSON.h>

#include "geardyn/model.h"
#include "gd_periodicity.h"
#include "geardyn/response.h"
#include "geardyn/solve.h"
#include "geardyn/status.h"

#define GD_AUDIT_HALF_STEP_MARK (15.0 / 16.0 * 1e-3)
#define GD_AUDIT_ADAPTIVE_MARK 1e-3
#define GD_AUDIT_ENERGY_MARK 1e-3
/* A signal whose p2p is below this fraction of its level is compared to the level. */
#define GD_AUDIT_LEVEL_FLOOR 1e-6
/* The energy scale's floor, a fraction of the balance's magnitudes. */
#define GD_AUDIT_ENERGY_FLOOR 1e-9

/* Model check: the SDOF reduction against its closed form
 * (gd_audit_sdof.c). Its mark: the amplitudes to 1e-6. */
#define GD_AUDIT_SDOF_MARK 1e-6
typedef struct {
    double r, zeta;                 /* the frequency ratio solved, the mesh damping ratio */
    unsigned long steps;
    double computed[3];             /* |x - x_s| m, |delta - delta_s| m, F_dyn N */
    double closed_form[3];
    double rel_error[3];
    double max_rel_error;
    bool pass;
} gd_audit_sdof;

/* Solves the SDOF check case (one small solve, no user input) into *out. */
gd_status gd_audit_sdof_check(gd_audit_sdof *out, gd_error *err);
/* audit.json's "model_checks" entry of it; NULL when out of memory. */
cJSON *gd_audit_sdof_json(const gd_audit_sdof *c);

/* Model checks of a potential_energy case (gd_audit_pe.c documents them):
 * the mean k against ISO 6336-1's c_gamma_alpha b inside a band, and the
 * face-width slicing N against 2N. */
#define GD_AUDIT_PE_ISO_LO 0.7
#define GD_AUDIT_PE_ISO_HI 1.3
#define GD_AUDIT_PE_SLICE_MEAN_MARK 1e-4
#define GD_AUDIT_PE_SLICE_MAX_MARK 5e-3
typedef struct {
    bool present;                   /* false: not potential_energy, no checks */
    double mean_N_per_m;
    double load_per_width_N_per_m;  /* (T_p / r_p) / b, of ISO's low-load correction */
    double iso_N_per_m;             /* as resolved: with the low-load correction */
    double iso_no_low_load_N_per_m; /* without it */
    double ratio;                   /* mean / iso_no_low_load: the checked one */
    double ratio_low_load;          /* mean / iso_N_per_m */
    bool iso_pass;
    int slices[2];                  /* N, 2N */
    double mean_N_per_m_at[2], max_N_per_m_at[2];
    double rel_mean, rel_max;       /* relative to the mean at N */
    bool slice_pass;
} gd_audit_pe;

/* Both checks for the case of m (one more stiffness resolve); *out zeroed
 * and GD_OK when m is not potential_energy. */
gd_status gd_audit_pe_check(const gd_model *m, gd_audit_pe *out, gd_error *err);
/* Their "model_checks" entries; NULL when out of memory. */
cJSON *gd_audit_pe_iso_json(const char *case_id, const gd_audit_pe *c);
cJSON *gd_audit_pe_slices_json(const char *case_id, const gd_audit_pe *c);

/* One solve compared to the base, signal by signal. */
typedef struct {
    double base_p2p[GD_SIGNAL_COUNT], other_p2p[GD_SIGNAL_COUNT];
    double rel_change[GD_SIGNAL_COUNT];
    double max_rel_change;
    gd_signal worst;                 /* where max_rel_change is */
    int steps_per_mesh_period[2];    /* base, other (the adaptive: the base's row grid) */
    unsigned long steps, rejected_steps;   /* of the other solve */
    double mark;
    bool pass;
    double seconds;                  /* wall time of the other solve and the comparison */
} gd_audit_compare;

typedef struct {
    double t_begin_s, t_end_s;
    size_t rows;
    double w_in_J, w_param_J, dissipated_J, delta_e_J;
    double e_begin_J, e_end_J;
    double residual_J;               /* W_in + W_param - D - Delta E */
    double scale_J, rel_residual;
    bool parametric_included;        /* false only when asked (the tests' wrong balance) */
    bool pass;
    double seconds;
} gd_audit_energy;

typedef struct {
    char id[GD_CASE_ID_MAX];
    gd_audit_compare half_step, adaptive;
    gd_method other_method;          /* what check 2 solved with: adaptive, or RK4 for an adaptive case */
    double adaptive_rtol, adaptive_atol;
    gd_audit_energy energy;
    gd_periodicity periodicity;
    bool periodicity_pass;
    gd_audit_pe pe;                  /* model checks of a potential_energy case (not in pass) */
    bool pass;                       /* all four */
    double seconds;                  /* the whole gd_audit_case */
    size_t held_rows;                /* gd_audit_case_stream: rows kept (the periodicity's) */
    size_t held_bytes;               /* and the bytes it allocated for them */
} gd_audit_result;

/* The steady min and max of every signal, added row by row. */
typedef struct {
    double lo[GD_SIGNAL_COUNT], hi[GD_SIGNAL_COUNT];
} gd_audit_range;

/* Empty (lo +Inf, hi -Inf); then one steady row at a time, in row order. */
void gd_audit_range_init(gd_audit_range *g);
void gd_audit_range_add(gd_audit_range *g, const double *signal);

/* Relative change of b against a as the header defines it; level = the
 * larger |min|, |max| of the base signal. */
double gd_audit_rel_change(double a, double b, double level);

/* Compares the steady p2p of every signal of two responses on the same row
 * grid (fills the p2p, rel_change, max_rel_change, worst; pass against mark). */
void gd_audit_compare_responses(const gd_response *base, const gd_response *other, double mark,
                                gd_audit_compare *out);
/* The same from the two steady ranges (the bits of the function above). */
void gd_audit_compare_ranges(const gd_audit_range *base, const gd_audit_range *other,
                             double mark, gd_audit_compare *out);

/* The composite trapezoid with Gregory's order-4 end corrections over
 * f[0..n-1] (n >= 1 samples, spacing h): n = 1 gives 0, n = 2 the
 * trapezoid, n = 3 Simpson, n = 4 Simpson's 3/8. Exact for cubics when n >= 3. */
double gd_audit_quadrature(const double *f, size_t n, double h);

/* The energy balance over r's steady window; r must hold velocities
 * (gd_solve_ex with store_velocity), else GD_ERR_INPUT. include_parametric
 * = false leaves W_param out of the residual: a deliberately wrong balance
 * for the tests, which must then fail the mark on a varying stiffness. */
gd_status gd_audit_energy_balance(const gd_model *m, const gd_response *r,
                                  bool include_parametric, gd_audit_energy *out, gd_error *err);

/* The four checks for the case of m. base is its normal solve (gd_solve);
 * if it holds velocities at every step (output_stride 1) the energy
 * balance uses them, else it solves the case once more at every step.
 * Two or three extra solves (streamed), no files. */
gd_status gd_audit_case(const gd_model *m, const gd_response *base, gd_audit_result *out,
                        gd_error *err);

/* The four checks without a response: the case solved at every step (the
 * energy balance; its rows at the case's stride the base's ranges and the
 * periodicity's rows, for RK4; the adaptive method solves those apart),
 * half step and the other method, all streamed, in memory that does not
 * depend on t_end (out->held_rows, held_bytes say what it kept). The same
 * figures as gd_audit_case on a solve of m, except the periodicity of a
 * steady window longer than the analysis window (header, check 4). */
gd_status gd_audit_case_stream(const gd_model *m, gd_audit_result *out, gd_error *err);

/* gd_audit_case_stream of models[0 .. count-1] (count <= 8) on this
 * thread, with the RK4 solves of the cases the batched RK4 takes (the
 * energy balance's solve and the half step's) solved together in `lanes`
 * lanes (gd_solve_batch; 0 the default, 1 none): the same results to the
 * bit, the same errors. Case i's status in st[i], its result in out[i],
 * its error in err[i]. Returns GD_OK. */
gd_status gd_audit_cases_stream(const gd_model *const *models, size_t count, int lanes,
                                gd_audit_result *out, gd_status *st, gd_error *err);

/* ---- The energy solve fused into the caller's solve of the case. ----
 * For RK4 the energy balance's solve (a row at every step) is, at m's
 * stride, a solve of m (header, check 3): a caller that solves m anyway
 * (the study's case solve, src/io) can solve gd_audit_early_model(a)
 * instead, hand every row to gd_audit_early_row and every stride-th row,
 * renumbered, to its own sink; the audit then starts after its energy
 * solve, whose sums and kept rows a holds. The figures are the bits of
 * gd_audit_cases_stream (the same rows in the same order). */
typedef struct gd_audit_early gd_audit_early;

/* The audit of m set up to take its every-step rows from the caller's
 * solve, or NULL: m is not one the batched RK4 takes (the adaptive method,
 * a step changed by hand), its set-up failed (the audit meets that again
 * and reports it), or out of memory. Owned: gd_audit_early_free. m must
 * outlive it. */
gd_audit_early *gd_audit_early_begin(const gd_model *m);
/* What to solve: m with a row at every step (shares m's tables). */
const gd_model *gd_audit_early_model(const gd_audit_early *a);
/* The sink of that solve's rows (gd_row_sink_fn; ctx is the gd_audit_early). */
gd_status gd_audit_early_row(const gd_row *row, void *ctx, gd_error *err);
/* The memory a holds until it is audited (its periodicity rows). */
size_t gd_audit_early_held_bytes(const gd_audit_early *a);
void gd_audit_early_free(gd_audit_early *a);

/* gd_audit_cases_stream with early[i] (early NULL, or early[i] NULL: none)
 * the set-up of case i whose every-step solve went wholly and without
 * error through its sink: that case is not solved at every step again.
 * The same results to the bit. early[i] is emptied of its rows, not freed. */
gd_status gd_audit_cases_stream_early(const gd_model *const *models,
                                      gd_audit_early *const *early, size_t count, int lanes,
                                      gd_audit_result *out, gd_status *st, gd_error *err);

/* audit.json as a cJSON tree (caller owns: cJSON_Delete), NULL when out of
 * memory; and the file DIR/audit.json written atomically. */
cJSON *gd_audit_json(const gd_audit_result *results, size_t n);
gd_status gd_audit_write_json(const char *dir, const gd_audit_result *results, size_t n,
                              gd_error *err);

#endif
