# tests/shard.cmake — a study in shards (`geardyn run --shard K/N`) merged
# (`geardyn merge`) against the one-process study, byte for byte; the
# merge's refusals and the --shard errors word for word. About 15 s (the
# merged folder's report draws every figure): slow.
gd_add_test(test_shard SLOW)
add_dependencies(test_shard geardyn)
# Built with MPI: mpirun -np 2 and 3 of the same file against the one-process
# study (test_mpirun_equals_one_process).
if(GD_MPI)
  find_program(GD_MPIRUN NAMES mpirun mpiexec REQUIRED)
  target_compile_definitions(test_shard PRIVATE GD_TEST_MPI=1 GD_TEST_MPIRUN="${GD_MPIRUN}")
endif()
# examples/slurm/submit.sh with a stand-in sbatch: three shards, the merge
# and the report (about 10 s): slow.
add_test(NAME slurm_examples COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_slurm_examples.sh
         $<TARGET_FILE:geardyn> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_examples PROPERTIES LABELS slow)
