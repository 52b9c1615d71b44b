# tests/figures.cmake — the results-folder loader and the report's figures
# (render/figures). Both make a results folder with the built geardyn.
gd_add_test(test_results LIBS geardyn_figures)
add_dependencies(test_results geardyn)
gd_add_test(test_figures SLOW LIBS geardyn_figures PkgConfig::PNG)
add_dependencies(test_figures geardyn)
