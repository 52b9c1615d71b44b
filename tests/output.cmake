# Summary statistics and the three contract files.
gd_add_test(test_summary)
gd_add_test(test_output)
