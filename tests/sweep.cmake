# tests/sweep.cmake — speed sweeps with continuation (geardyn/sweep.h): the
# [sweep NAME] errors word for word, continuation bit for bit, a linear
# pair whose branches agree and peak at the mesh mode, the paper's pair
# with backlash whose branches jump, byte-identical across runs and jobs.
# A few seconds of solving: slow.
gd_add_test(test_sweep SLOW)
add_dependencies(test_sweep geardyn)
# Sweep directions in the lanes of the batched RK4: the pool's points and
# every sweep file the same bits as the scalar path, at several lane
# widths and jobs. Several seconds of solving: slow.
gd_add_test(test_sweep_batch SLOW)
# What a sweep and a Monte Carlo section are estimated to cost before they
# run (src/io/gd_sweep_size.h) against the steps and bytes of a small one
# run (under a second of solving).
gd_add_test(test_sweep_size)
