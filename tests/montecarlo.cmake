# tests/montecarlo.cmake — Monte Carlo tolerance studies (geardyn/montecarlo.h):
# the [montecarlo NAME] errors word for word, the sampling bit for bit (the
# first draws, Latin hypercube strata, moments of 1e5 draws), an SDOF pair
# whose dynamic factor has a closed form in the drawn mesh damping, and the
# byte identity of the files across read-back and jobs. A few hundred
# samples solved: slow.
gd_add_test(test_montecarlo SLOW)
add_dependencies(test_montecarlo geardyn)
# The samples in the lanes of the batched RK4 (gd_mc_solve_block): rows,
# folders and progress the same bytes as the scalar path at lanes 0, 2, 8
# and jobs 1, 2, failed samples inside the blocks, the adaptive method on
# the scalar path, GD_BATCH_LANES=3 refused. About 150 samples: slow.
gd_add_test(test_montecarlo_batch SLOW)
add_dependencies(test_montecarlo_batch geardyn)
