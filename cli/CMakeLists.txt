# The command line, on top of everything: main and the dispatch
# (geardyn.c), the options and the case loading the subcommands share
# (gd_cli_options.c, gd_cli_cases.c), and one file per subcommand.
add_executable(geardyn
  geardyn.c
  gd_cli_options.c
  gd_cli_cases.c
  gd_cli_run.c gd_cli_sweeps.c gd_cli_montecarlo.c
  gd_cli_modes.c
  gd_cli_animate.c
  gd_cli_report.c gd_cli_report_anim.c
  gd_cli_module.c gd_cli_gl.c gd_cli_report_module.c
  gd_cli_shard.c
)
target_compile_options(geardyn PRIVATE ${GD_WARNINGS})
# No OpenGL, no cairo: the 3D renderer is the module geardyn_gl, loaded by
# gd_cli_gl.c when frames are drawn, and the figures and the report the
# module geardyn_report, loaded by gd_cli_report_module.c in `report`; only
# their headers are used here.
target_link_libraries(geardyn PRIVATE geardyn_core ${CMAKE_DL_LIBS})
target_include_directories(geardyn PRIVATE
  $<TARGET_PROPERTY:geardyn_gears3d,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:geardyn_report,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:geardyn_figures,INTERFACE_INCLUDE_DIRECTORIES>)
file(RELATIVE_PATH GD_GL_MODULE_INSTALL_REL /prefix/${CMAKE_INSTALL_BINDIR}
     /prefix/${CMAKE_INSTALL_LIBDIR}/geardyn/geardyn_gl.so)
file(RELATIVE_PATH GD_REPORT_MODULE_INSTALL_REL /prefix/${CMAKE_INSTALL_BINDIR}
     /prefix/${CMAKE_INSTALL_LIBDIR}/geardyn/geardyn_report.so)
target_compile_definitions(geardyn PRIVATE
  GD_GL_MODULE_INSTALL_REL="${GD_GL_MODULE_INSTALL_REL}"
  GD_GL_MODULE_BUILD="$<TARGET_FILE:geardyn_gl>"
  GD_REPORT_MODULE_INSTALL_REL="${GD_REPORT_MODULE_INSTALL_REL}"
  GD_REPORT_MODULE_BUILD="$<TARGET_FILE:geardyn_report_module>")
add_dependencies(geardyn geardyn_gl geardyn_report_module)
# -DGD_MPI=ON: `mpirun -np N geardyn run` spreads the study over the ranks
# (gd_cli_mpi.c); the default build needs no MPI.
if(GD_MPI)
  pkg_check_modules(MPI REQUIRED IMPORTED_TARGET ompi-c)
  target_sources(geardyn PRIVATE gd_cli_mpi.c)
  target_compile_definitions(geardyn PRIVATE GD_MPI=1)
  target_link_libraries(geardyn PRIVATE PkgConfig::MPI Threads::Threads)
endif()
# build/geardyn, where the README's Quick start runs it.
set_target_properties(geardyn PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS geardyn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
