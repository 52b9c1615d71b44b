# tests/fault.cmake — failure injection (GD_FAULT_INJECTION=ON; README,
# "Tests"): geardyn_faulty is geardyn linked with -Wl,--wrap for each
# allocation and I/O function our objects call, the wrappers of
# tests/fault/gd_fault.c failing the N-th one; test_faults runs it for
# every N (tests/fault/test_faults.c says what each run must leave).
get_target_property(GD_CLI_SOURCES geardyn SOURCES)
get_target_property(GD_CLI_DIR geardyn SOURCE_DIR)
list(TRANSFORM GD_CLI_SOURCES PREPEND ${GD_CLI_DIR}/)
add_executable(geardyn_faulty ${GD_CLI_SOURCES} fault/gd_fault.c)
target_include_directories(geardyn_faulty PRIVATE ${GD_CLI_DIR}
  $<TARGET_PROPERTY:geardyn_gears3d,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:geardyn_report,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:geardyn_figures,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(geardyn_faulty PRIVATE ${GD_WARNINGS})
# As geardyn: the 3D renderer and the report are the modules geardyn_gl
# and geardyn_report, loaded at run time (cli/gd_cli_module.c); their
# calls are not wrapped (test_faults runs `run`, which loads neither).
get_target_property(GD_CLI_DEFINITIONS geardyn COMPILE_DEFINITIONS)
target_compile_definitions(geardyn_faulty PRIVATE ${GD_CLI_DEFINITIONS})
target_link_libraries(geardyn_faulty PRIVATE geardyn_core ${CMAKE_DL_LIBS} PkgConfig::CJSON)
add_dependencies(geardyn_faulty geardyn_gl geardyn_report_module)
set(GD_FAULT_WRAPPED malloc calloc realloc posix_memalign strdup
    fopen fdopen open fwrite fputs fputc fprintf fflush fclose rename mkdir write)
list(TRANSFORM GD_FAULT_WRAPPED PREPEND "-Wl,--wrap=")
target_link_options(geardyn_faulty PRIVATE ${GD_FAULT_WRAPPED})

add_executable(test_faults fault/test_faults.c)
target_compile_options(test_faults PRIVATE ${GD_WARNINGS})
target_link_libraries(test_faults PRIVATE gd_testutil)
target_compile_definitions(test_faults PRIVATE GD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           GD_FAULTY_EXE="$<TARGET_FILE:geardyn_faulty>")
# Each runs geardyn_faulty a few hundred times (about 0.1 s a run, 0.35 s
# under ASan), hence the label slow: the first call of every distinct stack
# and every 499th allocation (each N into a fresh OUT or one of an earlier
# run, in turn), every 97th I/O call into both. Every N into both OUTs
# (5461 allocations, 469 I/O calls: an hour under ASan) only with
# -DGD_FAULT_FULL=ON.
add_test(NAME fault_alloc COMMAND test_faults alloc 499 alternate)
add_test(NAME fault_io COMMAND test_faults io 97)
set_tests_properties(fault_alloc fault_io PROPERTIES LABELS slow)
option(GD_FAULT_FULL "Also register fault_alloc_all and fault_io_all (every N)" OFF)
if(GD_FAULT_FULL)
  add_test(NAME fault_alloc_all COMMAND test_faults alloc 1)
  add_test(NAME fault_io_all COMMAND test_faults io 1)
  set_tests_properties(fault_alloc_all fault_io_all PROPERTIES LABELS slow)
endif()
