# tests/gears3d.cmake — animated tooth contact: gear meshes,
# OSMesa frames, plane of action.
# Over 3 s each on 2 cores (test_gear_mesh ~6 s, test_gl_frame ~3-4 s,
# test_anim_frame_cost ~2-4 s under load):
# labelled slow, so that `ctest -LE slow` stays under 20 s.
gd_add_test(test_gear_mesh SLOW LIBS geardyn_gears3d)
gd_add_test(test_plane_of_action LIBS geardyn_gears3d)
gd_add_test(test_gl_frame SLOW LIBS geardyn_gears3d)
set_tests_properties(test_gl_frame PROPERTIES ENVIRONMENT
  "CMOCKA_MESSAGE_OUTPUT=STDOUT;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# The animation's encoder thread: the same bytes as encoding inline, and
# a frame it cannot write fails the animation.
gd_add_test(test_anim_encoder LIBS geardyn_gears3d)
set_tests_properties(test_anim_encoder PROPERTIES ENVIRONMENT
  "CMOCKA_MESSAGE_OUTPUT=STDOUT;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# The cheaper 3D frames keep their look: the overview's lighter mesh
# against the default one, the same bytes twice.
gd_add_test(test_anim_frame_cost SLOW LIBS geardyn_gears3d)
set_tests_properties(test_anim_frame_cost PROPERTIES ENVIRONMENT
  "CMOCKA_MESSAGE_OUTPUT=STDOUT;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
