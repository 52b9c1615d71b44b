# tests/shard.cmake — a study in shards (`geardyn run --shard K/N`) merged
# (`geardyn merge`) against the one-process study, byte for byte; the
# merge's refusals and the --shard errors word for word. About 15 s (the
# merged folder's report draws every figure): slow.
gd_add_test(test_shard SLOW)
add_dependencies(test_shard geardyn)
