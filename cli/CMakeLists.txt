# The command line, on top of everything: main and the dispatch
# (geardyn.c), the options and the case loading the subcommands share
# (gd_cli_options.c, gd_cli_cases.c), and one file per subcommand.
add_executable(geardyn
  geardyn.c
  gd_cli_options.c
  gd_cli_cases.c
  gd_cli_run.c
  gd_cli_modes.c
  gd_cli_animate.c
  gd_cli_report.c gd_cli_report_anim.c
)
target_compile_options(geardyn PRIVATE ${GD_WARNINGS})
target_link_libraries(geardyn PRIVATE geardyn_core geardyn_gears3d geardyn_report)
# build/geardyn, where the README's Quick start runs it.
set_target_properties(geardyn PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS geardyn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
