# tests/layers.cmake — the layout from the sources: no file includes a
# header of a higher layer (tests/layers.txt lists them bottom to top), and
# the check itself fails on a fake tree with each kind of violation.
find_program(GD_SH sh REQUIRED)
add_test(NAME test_layers
         COMMAND ${GD_SH} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh ${PROJECT_SOURCE_DIR})
add_test(NAME test_layers_selftest
         COMMAND ${GD_SH} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_selftest.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh)
