# tests/reference.cmake — reference images: three figures of the plot layer,
# the spectra and trend figures of the report and one OSMesa frame against the PNGs in tests/reference/ (tolerances in
# test_reference.c). On failure the rendered image and a diff land in
# tests/reference_out/ of the build folder. Refresh the references with
#   GD_UPDATE_REFERENCES=1 ctest --test-dir build -R test_reference
gd_add_test(test_reference LIBS geardyn_gears3d geardyn_figures geardyn_plot PkgConfig::PNG)
target_compile_definitions(test_reference PRIVATE
  GDR_ARTEFACT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
# OSMesa's framebuffer list is never freed (tests/lsan.supp).
set_tests_properties(test_reference PROPERTIES ENVIRONMENT
  "CMOCKA_MESSAGE_OUTPUT=STDOUT;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
