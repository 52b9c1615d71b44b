/* gd_rk4_batch_lanes.h — the stepping kernel of the batched RK4 for one
 * lane width and one stage-value mode, included by gd_rk4_batch.c once per
 * pair with GD_BATCH_W (1, 2, 4 or 8) and GD_BATCH_MODE defined; it defines
 * batch_steps_<MODE>_<W>(). The modes:
 *   0  k from the lane's stage table, e = e' = 0, T_p constant (gd_rk4.c's
 *      steps_plain);
 *   1  k, e, e' from the stage table and T_p from the lane's torque table
 *      (a constant torque is a table of one step) (steps_table);
 *   2  as 1, but a lane whose fluctuating torque has a period that is not
 *      a whole number of steps calls gd_model_pinion_torque at each stage
 *      (steps_table_torque).
 * A lane of a lower mode gives the same bits in a higher one (x - 0.0 is x
 * to the bit, and its table holds e = e' = 0 and its constant T_p), so the
 * engine runs every lane in the highest mode any of them needs.
 *
 * Each lane is the hot path of gd_rk4.c (GD_RK4_STEP, GD_RK4_CONTACT) on
 * its own case, written with GCC's vector extensions: the same operations
 * in the same order on W doubles at once, so every lane's state and
 * contact are the scalar path's to the bit (no fused multiply-add: C17
 * mode keeps -ffp-contract=off, and the avx2 clone does not enable FMA).
 * The dead zone, the choice of the mesh damping and the contact time
 * shares (gd_contact_time_add: which side of +-D each end of the step is,
 * the crossing time, the impacts, and whether the step is in the steady
 * window) are masks and selects, not branches, since lanes may be in and
 * out of contact at the same step. The crossing fraction is computed in
 * every lane and discarded where no crossing happened (there x1 - x0 may
 * be 0 and the quotient Inf or NaN, never kept).
 *
 * Deliberately not here: rows, divergence, refilling lanes (gd_rk4_batch.c).
 */
#ifndef GD_BATCH_W
#error "gd_rk4_batch.c defines GD_BATCH_W before including this file"
#endif
#ifndef GD_BATCH_MODE
#error "gd_rk4_batch.c defines GD_BATCH_MODE before including this file"
#endif

#define GD_BATCH_CAT_(a, b) a##b
#define GD_BATCH_CAT(a, b) GD_BATCH_CAT_(a, b)
#define GD_BATCH_CAT3(a, b, c) GD_BATCH_CAT(GD_BATCH_CAT(a, b), GD_BATCH_CAT(_, c))
#define VD GD_BATCH_CAT(vd, GD_BATCH_W)
#define VI GD_BATCH_CAT(vi, GD_BATCH_W)
#define VDU GD_BATCH_CAT(vdu, GD_BATCH_W)
#define VIU GD_BATCH_CAT(viu, GD_BATCH_W)

/* The types once per width (the first mode's inclusion declares them). */
#if GD_BATCH_MODE == 0
typedef double VD __attribute__((vector_size(8 * GD_BATCH_W)));
typedef long long VI __attribute__((vector_size(8 * GD_BATCH_W)));
/* Loads and stores of W lanes through a type of double's alignment (the
 * lane arrays are 64-byte aligned, but nothing here relies on it). Macros,
 * not functions: a vector passed by value to a function compiled without
 * AVX would change the ABI (GCC's -Wpsabi). */
typedef double VDU __attribute__((vector_size(8 * GD_BATCH_W), aligned(8), may_alias));
typedef long long VIU __attribute__((vector_size(8 * GD_BATCH_W), aligned(8), may_alias));
#endif

#define LD(x) ((VD)(*(const VDU *)(x)))
#define ST(x, v) (*(VDU *)(x) = (VDU)(v))
#define LDI(x) ((VI)(*(const VIU *)(x)))
#define STI(x, v) (*(VIU *)(x) = (VIU)(v))

/* x where mask is all ones, else y (the mask is a vector comparison). */
#define SEL(mask, x, y) ((VD)(((VI)(x) & (mask)) | ((VI)(y) & ~(mask))))

/* x - e of a stage: x itself without excitation (mode 0), as steps_plain
 * has it. */
#if GD_BATCH_MODE == 0
#define SUBE(x, e) (x)
#else
#define SUBE(x, e) ((x) - (e))
#endif

/* delta of a stage as GD_RK4_DOT sums it. */
#define BDELTA(x0, x1, x2, x3, x4, x5) GD_MESH_DOT(v0, v1, v2, v3, v4, v5, x0, x1, x2, x3, x4, x5)

/* F_n = k f(x) + c x' with f the dead zone (x - clamp) and c the contact
 * or gap damping, as gd_rk4.c's mesh_force. */
#define BFORCE(K, dl, dd, out)                                                     \
    do {                                                                           \
        const VD dl_ = (dl), dd_ = (dd);                                           \
        const VI above_ = dl_ > d, below_ = dl_ < nd;                              \
        VD cl_ = SEL(above_, d, dl_);                                              \
        cl_ = SEL(cl_ < nd, nd, cl_);                                              \
        const VD c_ = SEL(above_ | below_, cc, cg);                                \
        out = (K) * (dl_ - cl_) + c_ * dd_;                                        \
    } while (0)

#define BACCEL(K, E, ED, TP, Q0, Q1, Q2, Q3, Q4, Q5, U0, U1, U2, U3, U4, U5, A0, A1, A2, A3, \
               A4, A5)                                                             \
    do {                                                                           \
        VD fn_;                                                                    \
        BFORCE(K, SUBE(BDELTA(Q0, Q1, Q2, Q3, Q4, Q5), E),                         \
               SUBE(BDELTA(U0, U1, U2, U3, U4, U5), ED), fn_);                     \
        A0 = GD_MESH_SUPPORTED_FORCE(fn_, v0, cpy, U0, kpy, Q0) * imp;             \
        A1 = GD_MESH_SUPPORTED_FORCE(fn_, v1, cpz, U1, kpz, Q1) * imp;             \
        A2 = ((TP) - fn_ * v2) * iip;                                              \
        A3 = GD_MESH_SUPPORTED_FORCE(fn_, v3, cgy, U3, kgy, Q3) * img;             \
        A4 = GD_MESH_SUPPORTED_FORCE(fn_, v4, cgz, U4, kgz, Q4) * img;             \
        A5 = (mtg - fn_ * v5) * iig;                                               \
    } while (0)

/* gd_contact_time_below(A, x0, x1, h) lane by lane into OUT. */
#define BBELOW(A, X0, X1, OUT)                                                     \
    do {                                                                           \
        const VI b0_ = (X0) < (A), b1_ = (X1) < (A);                               \
        const VD s_ = ((A) - (X0)) / ((X1) - (X0));                                \
        const VD cross_ = SEL(b0_, s_ * h, (1.0 - s_) * h);                        \
        const VD same_ = SEL(b0_, h, zero);                                        \
        OUT = SEL(b0_ == b1_, same_, cross_);                                      \
    } while (0)

/* One stage (GD_RK4_STAGE lane by lane): positions q + C w, velocities
 * u + C f, and the stage's accelerations at them into f, the velocities
 * into w. */
#define BSTAGE(C, K, E, ED, T)                                                     \
    do {                                                                           \
        const VD p0_ = q0 + (C) * w0, p1_ = q1 + (C) * w1, p2_ = q2 + (C) * w2;    \
        const VD p3_ = q3 + (C) * w3, p4_ = q4 + (C) * w4, p5_ = q5 + (C) * w5;    \
        w0 = u0 + (C) * f0, w1 = u1 + (C) * f1, w2 = u2 + (C) * f2;                \
        w3 = u3 + (C) * f3, w4 = u4 + (C) * f4, w5 = u5 + (C) * f5;                \
        BACCEL(K, E, ED, T, p0_, p1_, p2_, p3_, p4_, p5_, w0, w1, w2, w3, w4, w5,  \
               f0, f1, f2, f3, f4, f5);                                            \
    } while (0)

/* s_i + 2 x_i into s_i, i = 0..5 (GD_RK4_ADD2). */
#define BADD2(s, x)                                                                \
    (s##0 = s##0 + 2.0 * x##0, s##1 = s##1 + 2.0 * x##1, s##2 = s##2 + 2.0 * x##2, \
     s##3 = s##3 + 2.0 * x##3, s##4 = s##4 + 2.0 * x##4, s##5 = s##5 + 2.0 * x##5)

/* n steps of every lane of b (the first GD_BATCH_W lanes). */
#if GD_BATCH_W > 1 && defined(GD_BATCH_CLONES)
__attribute__((target_clones("avx2", "default")))
#endif
static void GD_BATCH_CAT3(batch_steps_, GD_BATCH_MODE, GD_BATCH_W)(batch_lanes *b, size_t n)
{
    const VD v0 = LD(b->p[P_V0]), v1 = LD(b->p[P_V1]), v2 = LD(b->p[P_V2]);
    const VD v3 = LD(b->p[P_V3]), v4 = LD(b->p[P_V4]), v5 = LD(b->p[P_V5]);
    const VD d = LD(b->p[P_D]), nd = LD(b->p[P_ND]);
    const VD cg = LD(b->p[P_CGAP]), cc = LD(b->p[P_CCONTACT]);
    const VD kpy = LD(b->p[P_KPY]), kpz = LD(b->p[P_KPZ]);
    const VD kgy = LD(b->p[P_KGY]), kgz = LD(b->p[P_KGZ]);
    const VD cpy = LD(b->p[P_CPY]), cpz = LD(b->p[P_CPZ]);
    const VD cgy = LD(b->p[P_CGY]), cgz = LD(b->p[P_CGZ]);
    const VD imp = LD(b->p[P_IMP]), img = LD(b->p[P_IMG]);
    const VD iip = LD(b->p[P_IIP]), iig = LD(b->p[P_IIG]);
    const VD mtg = LD(b->p[P_MTG]);
    const VD h = LD(b->p[P_H]), h2 = LD(b->p[P_H2]), h6 = LD(b->p[P_H6]);
    const VD zero = h - h;              /* +0.0 in every lane (h is finite) */
#if GD_BATCH_MODE == 0
    const VD tp = LD(b->p[P_TP]);
#endif
    VD q0 = LD(b->y[0]), q1 = LD(b->y[1]), q2 = LD(b->y[2]);
    VD q3 = LD(b->y[3]), q4 = LD(b->y[4]), q5 = LD(b->y[5]);
    VD u0 = LD(b->y[6]), u1 = LD(b->y[7]), u2 = LD(b->y[8]);
    VD u3 = LD(b->y[9]), u4 = LD(b->y[10]), u5 = LD(b->y[11]);
    VD x = LD(b->x), cwin = LD(b->c_window), cgap = LD(b->c_gap), cback = LD(b->c_back);
    VI ndrive = LDI(b->c_drive), nback = LDI(b->c_backimp);
    VI ns = LDI(b->n), s0 = LDI(b->s0);
    const VI one = ns - ns + 1;
    size_t phase[GD_BATCH_W];
    for (int l = 0; l < GD_BATCH_W; l++)
        phase[l] = b->phase[l];
#if GD_BATCH_MODE >= 1
    size_t tphase[GD_BATCH_W];
    for (int l = 0; l < GD_BATCH_W; l++)
        tphase[l] = b->tphase[l];
#endif
    for (size_t s = 0; s < n; s++) {
        VD ka, kb, kc;
#if GD_BATCH_MODE >= 1
        VD ea, eb, ec, eda, edb, edc, ta, tb, tc;
#endif
        for (int l = 0; l < GD_BATCH_W; l++) {
            const double *kk = b->table[l] + 2 * phase[l];
            ka[l] = kk[0];
            kb[l] = kk[1];
            kc[l] = kk[2];
#if GD_BATCH_MODE >= 1
            const double *ee = kk + b->toff[l], *ed = ee + b->toff[l];
            ea[l] = ee[0];
            eb[l] = ee[1];
            ec[l] = ee[2];
            eda[l] = ed[0];
            edb[l] = ed[1];
            edc[l] = ed[2];
#if GD_BATCH_MODE == 2
            if (b->tq[l] == NULL) {     /* T_p at every stage, as steps_table_torque */
                const double t = (double)ns[l] * h[l];
                ta[l] = gd_model_pinion_torque(b->model[l], t);
                tb[l] = gd_model_pinion_torque(b->model[l], t + 0.5 * h[l]);
                tc[l] = gd_model_pinion_torque(b->model[l], t + h[l]);
            } else
#endif
            {
                const double *t3 = b->tq[l] + 2 * tphase[l];
                ta[l] = t3[0];
                tb[l] = t3[1];
                tc[l] = t3[2];
                tphase[l] = tphase[l] + 1 == b->tperiod[l] ? 0 : tphase[l] + 1;
            }
#endif
            phase[l] = phase[l] + 1 == b->period[l] ? 0 : phase[l] + 1;
        }
#if GD_BATCH_MODE == 0
#define EA zero
#define EB zero
#define EC zero
#define EDA zero
#define EDB zero
#define EDC zero
#define TA tp
#define TB tp
#define TC tp
#else
#define EA ea
#define EB eb
#define EC ec
#define EDA eda
#define EDB edb
#define EDC edc
#define TA ta
#define TB tb
#define TC tc
#endif
        /* The stages as GD_RK4_STEP forms them (BSTAGE, BADD2): the
         * update's sums sq = ((u + 2 w_b) + 2 w_c) + w_d and sa = ((a + 2 b)
         * + 2 c) + e built as their terms appear, so that a stage's values
         * die with the next stage (gd_rk4.c says why). w: the stage's
         * velocities, f: its accelerations. */
        VD sq0, sq1, sq2, sq3, sq4, sq5, sa0, sa1, sa2, sa3, sa4, sa5;
        VD w0 = u0, w1 = u1, w2 = u2, w3 = u3, w4 = u4, w5 = u5;
        VD f0, f1, f2, f3, f4, f5;
        BACCEL(ka, EA, EDA, TA, q0, q1, q2, q3, q4, q5, u0, u1, u2, u3, u4, u5,
               f0, f1, f2, f3, f4, f5);
        sa0 = f0, sa1 = f1, sa2 = f2, sa3 = f3, sa4 = f4, sa5 = f5;
        BSTAGE(h2, kb, EB, EDB, TB);                 /* at q + h/2 u, u + h/2 a */
        sq0 = u0 + 2.0 * w0, sq1 = u1 + 2.0 * w1, sq2 = u2 + 2.0 * w2;
        sq3 = u3 + 2.0 * w3, sq4 = u4 + 2.0 * w4, sq5 = u5 + 2.0 * w5;
        BADD2(sa, f);
        BSTAGE(h2, kb, EB, EDB, TB);
        BADD2(sq, w);
        BADD2(sa, f);
        BSTAGE(h, kc, EC, EDC, TC);
        q0 += h6 * (sq0 + w0), q1 += h6 * (sq1 + w1), q2 += h6 * (sq2 + w2);
        q3 += h6 * (sq3 + w3), q4 += h6 * (sq4 + w4), q5 += h6 * (sq5 + w5);
        u0 += h6 * (sa0 + f0), u1 += h6 * (sa1 + f1), u2 += h6 * (sa2 + f2);
        u3 += h6 * (sa3 + f3), u4 += h6 * (sa4 + f4), u5 += h6 * (sa5 + f5);
        /* The contact of the step (GD_RK4_CONTACT): x1 = (0.0 + v . q) - e
         * at the step's end, added only from the lane's steady step s0 on. */
        {
            const VD x1 = SUBE(zero + BDELTA(q0, q1, q2, q3, q4, q5), EC);
            const VI on = ns >= s0;
            VD below_back, below_drive;
            BBELOW(nd, x, x1, below_back);
            BBELOW(d, x, x1, below_drive);
            cwin = SEL(on, cwin + h, cwin);
            cback = SEL(on, cback + below_back, cback);
            cgap = SEL(on, cgap + (below_drive - below_back), cgap);
            ndrive -= on & (x <= d) & (x1 > d);       /* a true mask is -1 */
            nback -= on & (x >= nd) & (x1 < nd);
            x = x1;
            ns += one;
        }
#undef EA
#undef EB
#undef EC
#undef EDA
#undef EDB
#undef EDC
#undef TA
#undef TB
#undef TC
    }
    ST(b->y[0], q0), ST(b->y[1], q1), ST(b->y[2], q2);
    ST(b->y[3], q3), ST(b->y[4], q4), ST(b->y[5], q5);
    ST(b->y[6], u0), ST(b->y[7], u1), ST(b->y[8], u2);
    ST(b->y[9], u3), ST(b->y[10], u4), ST(b->y[11], u5);
    ST(b->x, x), ST(b->c_window, cwin), ST(b->c_gap, cgap), ST(b->c_back, cback);
    STI(b->c_drive, ndrive), STI(b->c_backimp, nback), STI(b->n, ns);
    for (int l = 0; l < GD_BATCH_W; l++)
        b->phase[l] = phase[l];
#if GD_BATCH_MODE >= 1
    for (int l = 0; l < GD_BATCH_W; l++)
        b->tphase[l] = tphase[l];
#endif
}

#undef LD
#undef ST
#undef LDI
#undef STI
#undef BACCEL
#undef BFORCE
#undef BDELTA
#undef BBELOW
#undef BSTAGE
#undef BADD2
#undef SUBE
#undef SEL
#undef VDU
#undef VIU
#undef VD
#undef VI
#undef GD_BATCH_CAT3
#undef GD_BATCH_CAT
#undef GD_BATCH_CAT_
