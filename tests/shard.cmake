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
