# tests/gears3d.cmake — animated tooth contact: gear meshes,
# OSMesa frames, plane of action.
gd_add_test(test_gear_mesh LIBS geardyn_gears3d)
gd_add_test(test_plane_of_action LIBS geardyn_gears3d)
gd_add_test(test_gl_frame LIBS geardyn_gears3d)
set_tests_properties(test_gl_frame PROPERTIES ENVIRONMENT
  "CMOCKA_MESSAGE_OUTPUT=STDOUT;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/gears3d_lsan.supp")
