# The solver library, one static target per layer, bottom to top. A layer
# links only the layers below it, and sees only their headers: an upward
# #include does not compile, and an upward call does not link.
# (tests/check_layers.sh checks the same from the sources.)
#
#   base      status, version, clock, JSON writer, atomic files, SHA-256, number formatter,
#             the ordered parallel loop (--jobs)
#   gear      ISO 21771 geometry, contact line, ISO 6336 stiffness, stiffness models
#   case      the case-file reader, its keys, studies, [sensitivity], [sweep NAME],
#             [montecarlo NAME]
#   model     the resolved 6-DOF model, modes, the time grid
#   solve     RK4, the adaptive integrator, the response
#   analysis  summary, spectra, periodicity, resonance, audit, sensitivity
#   io        the files of a case, the pipeline of one case, the study runner, sweeps,
#             Monte Carlo sections
#
# Every layer is compiled position-independent with hidden visibility, so
# the same objects make the shared libgeardyn (only the public API of
# include/geardyn/ exported) and the static archives the tests link.
# (gd_add_layer: the top-level CMakeLists.txt.)

gd_add_layer(base
  SOURCES base/gd_status.c base/gd_clock.c base/gd_atomic_file.c base/gd_json.c
          base/gd_format.c base/gd_sha256.c base/gd_version.c base/gd_text_file.c
          base/gd_parallel.c base/gd_bigbuf.c
  LINKS PkgConfig::CJSON PkgConfig::NETTLE Threads::Threads m)
target_include_directories(geardyn_base PUBLIC ${PROJECT_SOURCE_DIR}/include
                           ${PROJECT_BINARY_DIR}/generated)

gd_add_layer(gear
  SOURCES gear/gd_geometry.c gear/gd_contact_line.c gear/gd_iso6336.c
          gear/gd_stiffness.c gear/gd_stiffness_table.c gear/gd_stiffness_pe.c
          gear/gd_static_te.c
  LINKS geardyn_base PkgConfig::GSL)

gd_add_layer(case
  SOURCES case/gd_case.c case/gd_casekeys.c case/gd_casefile_reader.c
          case/gd_casefile_study.c case/gd_casefile_sensitivity.c
          case/gd_casefile_value.c case/gd_casefile_sweep.c case/gd_casefile_montecarlo.c
          case/gd_casefile_review.c case/gd_casefile_rating.c case/gd_casefile.c
  LINKS geardyn_gear PkgConfig::INIH)

gd_add_layer(model
  SOURCES model/gd_model.c model/gd_excitation.c model/gd_modes.c model/gd_step.c model/gd_model_resolve.c
  LINKS geardyn_case PkgConfig::LAPACKE)

gd_add_layer(solve
  SOURCES solve/gd_response.c solve/gd_ode.c solve/gd_rk4.c solve/gd_rk4_batch.c solve/gd_solve.c
  LINKS geardyn_model PkgConfig::GSL)

gd_add_layer(analysis
  SOURCES analysis/gd_summary.c analysis/gd_spectrum.c analysis/gd_periodicity.c
          analysis/gd_resonance.c analysis/gd_audit.c analysis/gd_audit_sdof.c
          analysis/gd_audit_pe.c analysis/gd_sensitivity.c
          analysis/gd_rating.c analysis/gd_rating_kv.c analysis/gd_rating_iso6336_2.c
          analysis/gd_rating_iso6336_3.c
  LINKS geardyn_solve PkgConfig::FFTW)

gd_add_layer(io
  SOURCES io/gd_output.c io/gd_analysis_output.c io/gd_casedir.c io/gd_casedir_reaper.c io/gd_pipeline.c io/gd_pipeline_shared.c io/gd_study.c
          io/gd_case_size.c io/gd_sweep_size.c
          io/gd_study_derived.c io/gd_sweep.c io/gd_sweep_output.c io/gd_pe_output.c
          io/gd_shard.c io/gd_shard_merge.c
          io/gd_montecarlo.c io/gd_montecarlo_output.c
          io/gd_rating_output.c
  LINKS geardyn_analysis)

# -O3 for the solver library in Release (the renderer and the command line
# stay at -O2): the hot RK4 loop and the %.17g formatter gain from it
# (README "Speed"); -O3 changes no floating-point result (no -ffast-math,
# and C17 mode keeps -ffp-contract=off, so no fused multiply-adds).
foreach(layer base gear case model solve analysis io)
  target_compile_options(geardyn_${layer} PRIVATE $<$<CONFIG:Release>:-O3>)
endforeach()

# The scalar hot loop (solve/gd_rk4.c) without GCC's second instruction
# scheduling pass and with its loops aligned to 32 bytes: the loop is bound
# by the latency of its chain of dependent products and sums, which the
# out-of-order core schedules better from GCC's register-allocated order
# than from the order the pass makes for an in-order model; measured 0.978
# -> 0.995 of the hand-written kernel at -O3 (medians of five interleaved
# runs, README "Speed"). Neither flag changes a floating-point result
# (they move instructions, not operations; test_solve, test_batch,
# test_stream and test_reference check the bits).
# GCC's flags: clang (the fuzz build) has neither pass and refuses them.
set_source_files_properties(solve/gd_rk4.c PROPERTIES
  COMPILE_OPTIONS "$<$<AND:$<CONFIG:Release>,$<C_COMPILER_ID:GNU>>:-fno-schedule-insns2;-falign-loops=32>")

# Every solver layer at once, for the programs that use the whole library
# (the command line, tests, benchmarks).
add_library(geardyn_core INTERFACE)
target_link_libraries(geardyn_core INTERFACE geardyn_io)

# The shared libgeardyn: every layer's archive linked whole into one .so.
# The objects are compiled with hidden visibility, so its dynamic symbol
# table holds exactly the GD_API functions of include/geardyn/ (the test
# libgeardyn_exports checks it); the dependencies stay shared libraries of
# their own, linked PRIVATE (no public header includes theirs).
# Its only "sources" are the public headers: the code is in the archives.
set(GD_LAYERS base gear case model solve analysis io)
add_library(geardyn_shared SHARED ${GD_PUBLIC_HEADERS})
add_library(geardyn::geardyn ALIAS geardyn_shared)
list(TRANSFORM GD_LAYERS PREPEND geardyn_ OUTPUT_VARIABLE gd_layer_targets)
# Each layer also reaches the link as a dependency of the one above it:
# the override makes every occurrence whole-archive, not only the top one.
target_link_libraries(geardyn_shared PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,geardyn_io>")
string(REPLACE ";" "," gd_layer_list "${gd_layer_targets}")
set_target_properties(geardyn_shared PROPERTIES
  OUTPUT_NAME geardyn
  EXPORT_NAME geardyn
  LINKER_LANGUAGE C
  VERSION ${PROJECT_VERSION}
  SOVERSION 0
  LINK_LIBRARY_OVERRIDE "WHOLE_ARCHIVE,${gd_layer_list}")
# Every symbol the layers use must be resolved by the libraries named here.
target_link_options(geardyn_shared PRIVATE -Wl,--no-undefined)
target_include_directories(geardyn_shared PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

install(TARGETS geardyn_shared EXPORT geardynTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
