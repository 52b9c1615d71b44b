/* gdr_paper.c — the paper's published numbers (Tables 1-3 and the text's
 * quantitative statements) and the reading notes (README, Where the paper
 * is wrong, and what geardyn does), transcribed once here so that the
 * installed program carries them.
 *
 * Values are the paper's as printed, converted to SI. Where the paper's
 * claim is a derived quantity (a reduction, a linearity), the paper's side
 * is computed from its own printed numbers and the comment says how.
 */
#include "gdr_paper.h"

#include "geardyn/response.h"

const gdr_paper_table1_row gdr_paper_table1[GDR_PAPER_TABLE1_ROWS] = {
    {10.0, 5.2e8, 1.8e8, 0.0025},
    {18.0, 4.9e8, 1.2e8, 0.0023},
    {25.0, 4.7e8, 0.9e8, 0.0020},
};

const gdr_paper_table2_row gdr_paper_table2[GDR_PAPER_TABLE2_ROWS] = {
    {"Number of teeth <var>z</var>", "28", "70"},
    {"Normal module (mm)", "4", "4"},
    {"Normal pressure angle (°)", "20", "20"},
    {"Helix angle <var>β</var> (°)", "Variable (10, 18, 25)", "Variable (10, 18, 25)"},
    {"Face width <var>b</var> (mm)", "70", "65"},
    {"Density (g/cm³)", "7.85", "7.85"},
    {"Equivalent mass <var>m</var> (kg)", "5.98", "34.72"},
    {"Moment of inertia <var>I</var> (kg·m²)", "0.0104", "0.3762"},
    {"Driving speed (rpm)", "300", "—"},
    {"Radial support stiffness (N/m)", "7.6 × 10<sup>8</sup>", "8.8 × 10<sup>8</sup>"},
    {"Axial support stiffness (N/m)", "7.6 × 10<sup>8</sup>", "8.8 × 10<sup>8</sup>"},
    {"Backlash 2<var>D</var> (μm)", "100", ""},
};

const gdr_paper_pair gdr_paper_table2_values = {
    .teeth_p = 28, .teeth_g = 70,
    .normal_module_m = 4e-3, .normal_pressure_angle_deg = 20.0,
    .face_width_p_m = 70e-3, .face_width_g_m = 65e-3,
    .density_kg_per_m3 = 7850.0,
    .mass_p_kg = 5.98, .mass_g_kg = 34.72,
    .inertia_p_kg_m2 = 0.0104, .inertia_g_kg_m2 = 0.3762,
    .speed_rpm = 300.0,
    .support_y_p_N_per_m = 7.6e8, .support_y_g_N_per_m = 8.8e8,
    .support_z_p_N_per_m = 7.6e8, .support_z_g_N_per_m = 8.8e8,
    .backlash_total_m = 100e-6,
};

const gdr_paper_table3_row gdr_paper_table3[GDR_PAPER_TABLE3_ROWS] = {
    {100.0, 8.5e-6, 0.0015, 300.0},
    {200.0, 15.2e-6, 0.0028, 550.0},
    {300.0, 22.0e-6, 0.0040, 800.0},
};

const gdr_paper_note gdr_paper_notes[GDR_PAPER_NOTES] = {
    {1, "Signs of the rotational equations",
     "Printed: <var>I<sub>p</sub></var> θ̈<sub>p</sub> = <var>F<sub>y</sub></var> "
     "<var>R<sub>p</sub></var> − <var>T<sub>p</sub></var>, <var>I<sub>g</sub></var> "
     "θ̈<sub>g</sub> = −<var>F<sub>y</sub></var> <var>R<sub>g</sub></var> + "
     "<var>T<sub>g</sub></var>. With δ growing with <var>R<sub>p</sub></var> θ<sub>p</sub> this "
     "gives the torsional motion a negative stiffness: it is unstable. The energy-consistent "
     "form, used here, is <var>I<sub>p</sub></var> θ̈<sub>p</sub> = <var>T<sub>p</sub></var> − "
     "<var>R<sub>p</sub></var> <var>F<sub>y</sub></var>, <var>I<sub>g</sub></var> "
     "θ̈<sub>g</sub> = <var>R<sub>g</sub></var> <var>F<sub>y</sub></var> − "
     "<var>T<sub>g</sub></var>."},
    {2, "The simplified contact-line formula",
     "<var>L</var> = <var>b</var> (1 + ε<sub>α</sub> cos 2πγ) goes negative for ε<sub>α</sub> "
     "&gt; 1 (minimum 1 − ε<sub>α</sub> = −0.69, −0.60, −0.49 for this pair). It cannot be used "
     "literally; Table 1's form <var>k</var> = <var>k</var><sub>mean</sub> + "
     "<var>k</var><sub>amp</sub> cos(2π<var>t</var>/<var>T<sub>m</sub></var>) is what the study "
     "actually uses."},
    {3, "Meshing period",
     "<var>T<sub>m</sub></var> = 60 / (<var>n</var> <var>z<sub>p</sub></var>) = 7.143 ms at "
     "300 rpm for every helix angle. Table 1 lists 2.5 / 2.3 / 2.0 ms, which would need "
     "857–1071 rpm, and the mesh period does not depend on the helix angle."},
    {4, "Stiffness fluctuation",
     "The text says the variations at 25° are about 30 % smaller than at 10°; Table 1's "
     "amplitudes (1.8 → 0.9 × 10<sup>8</sup> N/m) are 50 % smaller, the relative fluctuation "
     "(35 % → 19 %) 45 % smaller."},
    {5, "Masses and inertias",
     "Table 2's masses and inertias are solid discs of the pitch diameter and the face width at "
     "β = 18° (5.985 / 34.736 kg, 0.01038 / 0.3763 kg m²). The paper keeps them fixed while "
     "varying β; derived-from-geometry is the other option."},
    {6, "Axial force",
     "The static mean is <var>F<sub>z</sub></var> = <var>T<sub>p</sub></var> tan β / "
     "<var>R<sub>p</sub></var>: 552 N at 18° and 755 N at 25° for <var>T<sub>p</sub></var> = "
     "100 N m, which matches the text's 500 N and 800 N if the helix study ran at 100 N m (the "
     "paper does not say). Table 3's <var>F<sub>z</sub></var> (300 / 550 / 800 N at 100 / 200 / "
     "300 N m) is not proportional to torque, as the mean must be; 300 N at 100 N m fits β = 10° "
     "(310 N). The helix angle of the torque study is not stated."},
    {7, "Not given",
     "Damping (mesh and supports), time step, simulated time, transient handling, the torque of "
     "the helix study, the helix angle of the torque study, and how “amplitude” is measured. "
     "Each is an assumption of the reproduction."},
    {8, "Projection",
     "δ uses the pitch radius and β; a rigorous projection onto the line of action uses the base "
     "radius and the base helix angle β<sub>b</sub>. The “radial support stiffness” serves as the "
     "stiffness along <var>y</var>."},
};

const gdr_paper_note *gdr_paper_note_get(int number)
{
    for (int i = 0; i < GDR_PAPER_NOTES; i++)
        if (gdr_paper_notes[i].number == number)
            return &gdr_paper_notes[i];
    return NULL;
}

/* Quasi-static reasons shared by several claims: the mesh frequency
 * (140 Hz at 300 rpm) lies far below the lowest mesh-coupled mode (about
 * 760 Hz), and the pair never loses contact, so the dynamic part of every
 * displacement is the static deflection modulated by k(t). */
#define QUASI_STATIC                                                                              \
    "At 300 rpm the mesh frequency lies far below the lowest mesh-coupled natural frequency "   \
    "(Modes), and the teeth never separate, so the response is the static deflection "          \
    "modulated by <var>k</var>(<var>t</var>): its vibratory part is nanometres, not micrometres. " \
    "Damping matters only near a resonance, and Table 1's single-harmonic stiffness drives the "  \
    "pair's resonances only weakly at this speed (Modes; the sensitivity table shows how little "  \
    "the assumed damping moves the amplitudes)."

const gdr_paper_claim gdr_paper_claims[GDR_PAPER_CLAIMS] = {
    {"k-fluct-reduction",
     "“at β = 25°, the variations are reduced by approximately 30%” (relative to β = 10°)",
     "Influence of helix angle, paragraph 1", GDR_MEASURE_K_REDUCTION, -1, "%", 100.0,
     GDR_STUDY_HELIX, 1, {10.0, 25.0, 0.0}, {0.30, 0.0, 0.0}, +1, {4, 0},
     "The model takes Table 1's amplitudes, which fall by 50 %, not 30 %: the paper's text and "
     "its table disagree."},
    {"k-fluct-helix",
     "“increased helix angles reduce stiffness fluctuations” (Table 1: relative fluctuation "
     "<var>k</var><sub>amp</sub>/<var>k</var><sub>mean</sub> = 0.346, 0.245, 0.191)",
     "Time-varying mesh stiffness, after Table 1", GDR_MEASURE_CL_REL_FLUCT, -1, "", 1.0,
     GDR_STUDY_HELIX, 3, {10.0, 18.0, 25.0},
     {1.8 / 5.2, 1.2 / 4.9, 0.9 / 4.7}, 0, {2, 0},
     "Checked against the exact contact-line length of the pair's geometry (an independent "
     "model, not the Table 1 input): its fluctuation depends on the fractional parts of "
     "ε<sub>α</sub> and ε<sub>β</sub>, not monotonically on β."},
    {"z-peak-helix",
     "“For β = 10°, the peak axial displacement is around 5 μm, but for β = 25°, it rises to "
     "15 μm.”",
     "Influence of helix angle, paragraph 2", GDR_MEASURE_PEAK, GD_SIG_Z_P, "μm", 1e6,
     GDR_STUDY_HELIX, 2, {10.0, 25.0, 0.0}, {5e-6, 15e-6, 0.0}, 0, {7, 0},
     "The peak is the static axial deflection <var>F<sub>z</sub></var>/<var>k<sub>pz</sub></var> "
     "(0.4–1.0 μm with 7.6 × 10<sup>8</sup> N/m); 5–15 μm would need supports 12–15× "
     "softer or a larger load. " QUASI_STATIC},
    {"theta-amp-helix",
     "“the amplitude decreases as the helix angle increases, from 0.002 rad at β = 10° to 0.001 "
     "rad at β = 25°”",
     "Influence of helix angle, paragraph 2", GDR_MEASURE_AMP, GD_SIG_TH_P, "rad", 1.0,
     GDR_STUDY_HELIX, 2, {10.0, 25.0, 0.0}, {0.002, 0.001, 0.0}, 0, {7, 1},
     "0.002 rad of vibratory rotation at <var>R<sub>p</sub></var> ≈ 57 mm is 114 μm of mesh "
     "deflection, more than the whole 100 μm backlash, while the mean mesh force deflects the "
     "mesh by about 3.4 μm. The paper's figure is closer to the static twist (peak |θ<sub>p</sub>| "
     "≈ 1.0 × 10<sup>−3</sup> rad, which contains the 50 μm half backlash) than to a vibration "
     "amplitude. " QUASI_STATIC},
    {"fz-mean-helix",
     "“For β = 18°, <var>F<sub>z</sub></var> averages 500 N, while for β = 25°, it reaches "
     "800 N.”",
     "Influence of helix angle, paragraph 3", GDR_MEASURE_MEAN, GD_SIG_F_Z, "N", 1.0,
     GDR_STUDY_HELIX, 2, {18.0, 25.0, 0.0}, {500.0, 800.0, 0.0}, 0, {6, 0},
     "The mean is the static <var>T<sub>p</sub></var> tan β / <var>R<sub>p</sub></var>; it "
     "matches because the helix study's torque (not stated) was assumed to be 100 N m, the value "
     "that fits these two numbers. A consistency check, not an independent confirmation."},
    {"tm-table1",
     "Table 1: meshing period <var>T<sub>m</sub></var> = 2.5, 2.3, 2.0 ms at β = 10°, 18°, 25°",
     "Table 1", GDR_MEASURE_MESH_PERIOD, -1, "ms", 1e3, GDR_STUDY_HELIX, 3,
     {10.0, 18.0, 25.0}, {0.0025, 0.0023, 0.0020}, 0, {3, 0},
     "<var>T<sub>m</sub></var> = 60/(<var>n</var> <var>z<sub>p</sub></var>) follows from the "
     "speed and the tooth count alone; Table 1's values would need 857–1071 rpm."},
    {"yp-amp-torque",
     "Table 3: tangential displacement amplitude <var>y<sub>p</sub></var> = 8.5, 15.2, 22.0 μm "
     "at 100, 200, 300 N m",
     "Table 3", GDR_MEASURE_AMP, GD_SIG_Y_P, "μm", 1e6, GDR_STUDY_TORQUE, 3,
     {100.0, 200.0, 300.0}, {8.5e-6, 15.2e-6, 22.0e-6}, 0, {7, 0},
     "Even the static deflection <var>F<sub>y</sub></var>/<var>k<sub>py</sub></var> is only "
     "2.3 μm per 100 N m with 7.6 × 10<sup>8</sup> N/m (see peak |<var>y<sub>p</sub></var>| in "
     "the torque study). " QUASI_STATIC},
    {"theta-amp-torque",
     "Table 3: torsional displacement amplitude θ<sub>p</sub> = 0.0015, 0.0028, 0.0040 rad at "
     "100, 200, 300 N m",
     "Table 3", GDR_MEASURE_AMP, GD_SIG_TH_P, "rad", 1.0, GDR_STUDY_TORQUE, 3,
     {100.0, 200.0, 300.0}, {0.0015, 0.0028, 0.0040}, 0, {7, 1},
     "As for the helix study: the values are of the order of the static twist, not of a "
     "vibration. " QUASI_STATIC},
    {"fz-torque",
     "Table 3: axial force <var>F<sub>z</sub></var> = 300, 550, 800 N at 100, 200, 300 N m",
     "Table 3", GDR_MEASURE_MEAN, GD_SIG_F_Z, "N", 1.0, GDR_STUDY_TORQUE, 3,
     {100.0, 200.0, 300.0}, {300.0, 550.0, 800.0}, 0, {6, 0},
     "The mean axial force is proportional to torque (310, 620, 930 N at β = 10°); Table 3's "
     "values are not, so no single helix angle fits all three. The torque study's angle (not "
     "stated) was assumed to be 10° because it fits the 300 N at 100 N m, so that point's "
     "agreement is not an independent confirmation."},
    {"fy-static",
     "“<var>F<sub>y</sub></var> ≈ <var>T<sub>p</sub></var>/<var>R<sub>p</sub></var> + Δ<var>F</var>” "
     "(ratio of the mean <var>F<sub>y</sub></var> to <var>T<sub>p</sub></var>/<var>R<sub>p</sub></var>)",
     "Effects of operating conditions, after Table 3", GDR_MEASURE_FY_OVER_STATIC, -1, "", 1.0,
     GDR_STUDY_TORQUE, 3, {100.0, 200.0, 300.0}, {1.0, 1.0, 1.0}, 0, {0, 0},
     "In the steady state the pinion's angular acceleration averages to zero, so the mean "
     "<var>F<sub>y</sub></var> balances <var>T<sub>p</sub></var>/<var>R<sub>p</sub></var> "
     "whatever the dynamics: this checks the static balance, not the dynamic part "
     "Δ<var>F</var> (the <var>F<sub>y</sub></var> amplitudes of the torque study)."},
    {"yp-linear",
     "“the tangential displacement <var>y<sub>p</sub></var> … increases linearly with torque” "
     "(amplitude over the straight line through the 100 and 300 N m points; Table 3 gives 1, "
     "0.997, 1)",
     "Effects of operating conditions, paragraph 1", GDR_MEASURE_LINEARITY, GD_SIG_Y_P, "", 1.0,
     GDR_STUDY_TORQUE, 3, {100.0, 200.0, 300.0}, {1.0, 15.2 / 15.25, 1.0}, 0, {0, 0},
     "While the teeth stay in contact the model is linear in the load, so the amplitude is "
     "proportional to torque."},
};
