# tests/montecarlo.cmake — Monte Carlo tolerance studies (geardyn/montecarlo.h):
# the [montecarlo NAME] errors word for word, the sampling bit for bit (the
# first draws, Latin hypercube strata, moments of 1e5 draws), an SDOF pair
# whose dynamic factor has a closed form in the drawn mesh damping, and the
# byte identity of the files across read-back and jobs. A few hundred
# samples solved: slow.
gd_add_test(test_montecarlo SLOW)
add_dependencies(test_montecarlo geardyn)
