# tests/figures.cmake — the results-folder loader and the report's figures
# (render/figures). Both make a results folder with the built geardyn.
gd_add_test(test_results LIBS geardyn_figures)
add_dependencies(test_results geardyn)
gd_add_test(test_figures SLOW LIBS geardyn_figures PkgConfig::PNG)
add_dependencies(test_figures geardyn)
# The sweep folder reader and the sweep figures on the hand-made fixture
# tests/data/sweep/run-up; its reference image is tests/reference/
# sweep_dynamic_factor.png (GD_UPDATE_REFERENCES=1 rewrites it).
gd_add_test(test_sweep_figures LIBS geardyn_figures PkgConfig::PNG)
target_compile_definitions(test_sweep_figures PRIVATE
  GDR_ARTEFACT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
# The figures written on 1, 2 and 3 threads: the same bytes; the folder
# read on two threads: the first bad case's error.
gd_add_test(test_figure_threads SLOW LIBS geardyn_figures PkgConfig::CAIRO)
add_dependencies(test_figure_threads geardyn)
# The fast exact number reader (gdr_number.c) against strtod: the same
# bits and end pointer. test_number checks 10^6 random texts (about a
# second); test_number_10M, labelled slow, ten million.
gd_add_test(test_number LIBS geardyn_figures)
add_test(NAME test_number_10M COMMAND test_number 10000000)
set_tests_properties(test_number_10M PROPERTIES LABELS slow
                     ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=STDOUT")
