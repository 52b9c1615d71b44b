# The renderer, one static target per layer, bottom to top; each links the
# layers below it (gd_add_layer, top-level CMakeLists.txt). plot uses the
# solver's base layer (atomic files, JSON, the clock); gears3d and figures
# link the solver library for its public types, and gears3d to solve the
# case it animates; the report reads results folders and re-derives nothing.
#
#   plot      axes, ticks, palette, PNG/SVG/PDF/CSV of a figure (cairo, pango)
#   gears3d   helical gear meshes, OSMesa frames, plane of action, animation
#   figures   a results folder read back, and every figure of the report
#   report    index.html and report.css from a results folder

gd_add_layer(plot
  SOURCES plot/gdr_png.c plot/gdr_png_fast.c plot/gdr_ticks.c plot/gdr_palette.c plot/gdr_plot.c
          plot/gdr_plot_draw.c plot/gdr_plot_map.c
  LINKS geardyn_base PkgConfig::CAIRO PkgConfig::PNG m)

gd_add_layer(gears3d
  SOURCES gears3d/gdr_gear_mesh.c gears3d/gdr_gl_frame.c
          gears3d/gdr_plane_of_action.c gears3d/gdr_animation.c
  LINKS geardyn_plot geardyn_core PkgConfig::OSMESA PkgConfig::CGLM PkgConfig::WEBP)

# The 3D renderer as a run-time module (gears3d/gdr_gl_module.h): the
# command line links no OpenGL and loads geardyn_gl.so with dlopen only to
# draw frames. Beside build/geardyn in the build tree, in
# lib/geardyn/ when installed (cli/gd_cli_gl.c looks in both). Its only
# exported symbol is the entry table (hidden visibility for the rest).
add_library(geardyn_gl MODULE gears3d/gdr_gl_module.c)
target_compile_options(geardyn_gl PRIVATE ${GD_WARNINGS})
target_link_libraries(geardyn_gl PRIVATE geardyn_gears3d)
target_link_options(geardyn_gl PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL)
set_target_properties(geardyn_gl PROPERTIES PREFIX "" OUTPUT_NAME geardyn_gl SUFFIX ".so"
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS geardyn_gl LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/geardyn)

gd_add_layer(figures
  SOURCES figures/gdr_results.c figures/gdr_fig_common.c figures/gdr_fig_stiffness.c
          figures/gdr_fig_history.c figures/gdr_fig_spectra.c figures/gdr_fig_trend.c
          figures/gdr_fig_tornado.c figures/gdr_fig_case.c figures/gdr_fig_te.c
          figures/gdr_figures.c figures/gdr_sweep_results.c figures/gdr_fig_sweep.c
          figures/gdr_rating_results.c figures/gdr_fig_rating.c
          figures/gdr_mc_results.c figures/gdr_fig_montecarlo.c figures/gdr_json_read.c
          figures/gdr_folder_find.c figures/gdr_folder_check.c figures/gdr_number.c
          figures/gdr_response_acc.c figures/gdr_results_memory.c
  LINKS geardyn_plot geardyn_core)

# The report's template and style sheet are compiled in (an installed
# geardyn needs no template folder, and an edited template is never stale):
# report/embed_templates.cmake turns them into a C file at build time.
set(GDR_TEMPLATES_C ${PROJECT_BINARY_DIR}/generated/gdr_templates.c)
add_custom_command(
  OUTPUT ${GDR_TEMPLATES_C}
  COMMAND ${CMAKE_COMMAND}
          -DIN_HTML=${PROJECT_SOURCE_DIR}/templates/report.html
          -DIN_CSS=${PROJECT_SOURCE_DIR}/templates/report.css
          -DOUT=${GDR_TEMPLATES_C}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/report/embed_templates.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/templates/report.html
          ${PROJECT_SOURCE_DIR}/templates/report.css
          ${CMAKE_CURRENT_SOURCE_DIR}/report/embed_templates.cmake
  COMMENT "Embedding the report template and style sheet"
  VERBATIM)

gd_add_layer(report
  SOURCES report/gdr_html.c report/gdr_paper.c report/gdr_report_util.c
          report/gdr_report_claims.c report/gdr_report_tables.c
          report/gdr_report_model.c report/gdr_report_assume.c
          report/gdr_report_sens.c report/gdr_report_animation.c report/gdr_report_sweep.c
          report/gdr_report_rating.c
          report/gdr_report_montecarlo.c
          report/gdr_review.c report/gdr_report_review.c
          report/gdr_report.c report/gdr_report_build.c ${GDR_TEMPLATES_C}
  LINKS geardyn_figures geardyn_plot m)

# The figures and the report as a run-time module (report/
# gdr_report_module.h): the command line links no cairo or pango and loads
# geardyn_report.so with dlopen only in `geardyn report`. Beside
# build/geardyn, in lib/geardyn/ when installed (cli/gd_cli_module.c looks
# in both), as geardyn_gl.so above.
add_library(geardyn_report_module MODULE report/gdr_report_module.c)
target_compile_options(geardyn_report_module PRIVATE ${GD_WARNINGS})
target_link_libraries(geardyn_report_module PRIVATE geardyn_report)
target_link_options(geardyn_report_module PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL)
set_target_properties(geardyn_report_module PROPERTIES PREFIX "" OUTPUT_NAME geardyn_report
                      SUFFIX ".so" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS geardyn_report_module LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/geardyn)

# Demonstrations a person looks at (not tests): a two-panel figure into
# /tmp/plotdemo.{png,svg,pdf,csv}, and every figure of a results folder.
add_executable(gdr_plot_demo plot/gdr_plot_demo.c)
target_compile_options(gdr_plot_demo PRIVATE ${GD_WARNINGS})
target_link_libraries(gdr_plot_demo PRIVATE geardyn_plot)
add_executable(gdr_figures_demo figures/gdr_figures_demo.c)
target_compile_options(gdr_figures_demo PRIVATE ${GD_WARNINGS})
target_link_libraries(gdr_figures_demo PRIVATE geardyn_figures)
