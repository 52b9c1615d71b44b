# Model and modes.
gd_add_test(test_model)
gd_add_test(test_modes)
# The RK4 step against its stability region.
gd_add_test(test_step)
