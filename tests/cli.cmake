gd_add_test(test_cli)
# `geardyn animate` runs OSMesa, whose framebuffer list Mesa never frees
# (tests/lsan.supp): the sanitizer build must not call that ours.
set_tests_properties(test_cli PROPERTIES ENVIRONMENT
  "CMOCKA_MESSAGE_OUTPUT=STDOUT;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# The table of bad inputs (tests/data/bad_inputs.txt): about 150 runs of the
# program, some 3-5 s.
gd_add_test(test_bad_inputs SLOW)
set_tests_properties(test_bad_inputs PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=STDOUT")
# The README's error examples against the files of examples/bad/.
gd_add_test(test_examples_bad)
set_tests_properties(test_examples_bad PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=STDOUT")
# The program links no OpenGL and no cairo (the 3D renderer and the report
# are the dlopen'd geardyn_gl and geardyn_report modules; test_cli's
# animate and report tests check that frames and pages are still drawn).
add_test(NAME cli_no_gl COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_no_gl.sh
         $<TARGET_FILE:geardyn> $<TARGET_FILE:geardyn_gl> $<TARGET_FILE:geardyn_report_module>)
