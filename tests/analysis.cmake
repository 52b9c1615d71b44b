# Frequency-domain analysis: spectra, periodicity, resonance map,
# and the files they write. test_analysis_output integrates the paper's pair
# (three 1 s runs, about 0.1 s in all at -O2), so it needs no "slow" label.
gd_add_test(test_spectrum)
gd_add_test(test_periodicity)
gd_add_test(test_resonance LIBS PkgConfig::LAPACKE)
gd_add_test(test_analysis_output)
