# One cmocka test program per module, registered with CTest. Slow
# end-to-end tests carry the label "slow" so that `ctest -LE slow` stays fast.
add_library(gd_testutil STATIC gd_test.c)
target_include_directories(gd_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gd_testutil PRIVATE ${GD_WARNINGS})
target_link_libraries(gd_testutil PUBLIC PkgConfig::CMOCKA m)

function(gd_add_test name)
  cmake_parse_arguments(T "SLOW" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE ${GD_WARNINGS})
  target_link_libraries(${name} PRIVATE gd_testutil geardyn_core ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    GD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GD_GEARDYN_EXE="$<TARGET_FILE:geardyn>")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=STDOUT")
  if(T_SLOW)
    set_tests_properties(${name} PROPERTIES LABELS slow)
  endif()
endfunction()

gd_add_test(test_status)
include(layers.cmake)      # the include direction of the layers
# Each group of modules registers its tests in its own fragment.
include(geometry.cmake)    # geometry, stiffness
include(casefile.cmake)    # case files
include(model.cmake)       # model, modes
include(solver.cmake)      # integrators, solve
include(output.cmake)      # summary, output files
include(format.cmake)      # the %.17g formatter
include(analysis.cmake)    # spectra, periodicity, resonance
include(audit.cmake)       # numerics audit, sensitivity, SHA-256
include(plot.cmake)        # render: plot layer
include(figures.cmake)     # render: results folder, the report's figures
include(gears3d.cmake)     # render: 3D frames, plane of action
include(cli.cmake)         # the command-line program end to end
include(report.cmake)      # render: the HTML report, `geardyn report`
include(hygiene.cmake)     # the sources: comments cite nothing a clone lacks
include(reference.cmake)   # render: figures and a 3D frame against reference PNGs
include(library.cmake)     # public headers, libgeardyn.so exports, install
include(kill.cmake)        # geardyn run killed with SIGKILL: folders whole or absent
include(jobs.cmake)       # --jobs: parallel cases, the same bytes as one thread
include(sweep.cmake)      # speed sweeps with continuation
include(shard.cmake)      # shards of a study and their merge; MPI when GD_MPI
include(montecarlo.cmake) # Monte Carlo tolerance studies
include(rating.cmake)     # ISO 6336-2/-3 rating
if(GD_FAULT_INJECTION)
  include(fault.cmake)     # geardyn under injected allocation and I/O failures
endif()
