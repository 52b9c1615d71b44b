# tests/jobs.cmake — parallel cases: the ordered loop of src/base/gd_parallel,
# `geardyn run --jobs` and `geardyn report --jobs` against --jobs 1 (every
# file byte for byte), the study's progress events serialised. About 10 s
# (two reports of a 0.2 s paper case): slow.
gd_add_test(test_jobs SLOW LIBS geardyn_report)
add_dependencies(test_jobs geardyn)
# The study batched in SIMD lanes (batch_lanes, GD_BATCH_LANES) writes the
# scalar path's bytes: three studies of eight short cases (about 5 s): slow.
gd_add_test(test_study_batch SLOW)
add_dependencies(test_study_batch geardyn)
# The benchmark's test of a free machine for its --jobs row
# (bench/gd_bench_idle.c: /proc/stat less the runs' own CPU time).
gd_add_test(test_bench_idle)
target_sources(test_bench_idle PRIVATE ${PROJECT_SOURCE_DIR}/bench/gd_bench_idle.c)
target_include_directories(test_bench_idle PRIVATE ${PROJECT_SOURCE_DIR}/bench)
# A tapped case solve (gd_pipeline_run_group_tapped: the study's fused
# audit energy solve) writes the untapped group's bytes, and a diverging
# case's message.
gd_add_test(test_pipeline_tap)
# The shared list of a run's cases (src/io/gd_pipeline_shared.c): its
# stealing rule on shares made by hand, and seven cases on 1, 2 and 3
# threads writing the bytes of each alone.
gd_add_test(test_pipeline_shared)
