# Integrators (gd_ode, gd_rk4) and gd_solve. test_solve runs in ~0.3 s at
# -O2 (the paper's case three times with both methods), so it is not "slow".
gd_add_test(test_ode)
gd_add_test(test_solve)
# Transmission-error excitation, load states, contact time shares, impacts
# (~1 s at -O2: the SDOF check at five frequency ratios).
gd_add_test(test_excitation)
# The batched RK4 against the scalar hot path, bit for bit (about a second).
gd_add_test(test_batch)
# The fed batched RK4: chains of cases, each started from the last one's
# end state, against the same chains on the scalar path, bit for bit.
gd_add_test(test_batch_fed)
