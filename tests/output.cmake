# Summary statistics and the three contract files.
gd_add_test(test_summary)
gd_add_test(test_output)
# The streamed solve, the running summary and the bounded analysis window.
gd_add_test(test_stream)
