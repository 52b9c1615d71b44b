# libFuzzer targets (clang only), added by the top-level CMakeLists.txt when
# GD_FUZZ is ON; the top level also builds every library object with
# -fsanitize=fuzzer-no-link,address,undefined. Each target links libFuzzer's
# main. .ci/fuzz builds and runs them; README.md's testing section says how
# to by hand.
function(gd_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.c fuzz_common.c)
  target_compile_options(${name} PRIVATE ${GD_WARNINGS} -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
endfunction()

gd_add_fuzzer(fuzz_casefile LIBS geardyn_solve)
gd_add_fuzzer(fuzz_stiffness_table LIBS geardyn_model)

# The fuzzers, built together: cmake --build build-fuzz --target fuzzers
add_custom_target(fuzzers DEPENDS fuzz_casefile fuzz_stiffness_table)
