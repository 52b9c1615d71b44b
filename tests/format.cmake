# The %.17g formatter (gd_format.c). test_format checks 10^6 random values
# besides the sweeps (about a second); test_format_10M, labelled slow, the
# ten million the issue asks for.
gd_add_test(test_format)
add_test(NAME test_format_10M COMMAND test_format 10000000)
set_tests_properties(test_format_10M PROPERTIES LABELS slow
                     ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=STDOUT")
# The JSON numbers' shortest of %.15g..%.17g (gd_format_double_shortest)
# against snprintf and strtod.
gd_add_test(test_format_shortest)
# The huge-page working buffers (gd_bigbuf.c): bytes kept apart, spans cut
# into pieces and reused, huge pages where the kernel gives them.
gd_add_test(test_bigbuf)
