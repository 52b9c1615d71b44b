# Model and modes.
gd_add_test(test_model)
gd_add_test(test_modes)
