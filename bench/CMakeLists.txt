# Benchmarks: programs that print figures, never run as tests.

# The hot RK4 loop and the whole examples/paper.ini run, split by stage;
# the command rows, judged only when /proc/stat shows the machine free
# (gd_bench_idle.c).
add_executable(gd_bench gd_bench.c gd_bench_batch.c gd_bench_idle.c)
target_compile_options(gd_bench PRIVATE ${GD_WARNINGS})
target_link_libraries(gd_bench PRIVATE geardyn_core Threads::Threads)
target_compile_definitions(gd_bench PRIVATE GD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GD_GEARDYN_EXE="$<TARGET_FILE:geardyn>"
  GD_BENCH_SPAWN_EXE="$<TARGET_FILE:gd_bench_spawn>")
add_dependencies(gd_bench geardyn gd_bench_spawn)

# What gd_bench runs each command through: a process that is small when it
# forks, so that the command's peak RSS is its own (Linux keeps the peak
# across exec, and a fork starts with its parent's pages).
add_executable(gd_bench_spawn gd_bench_spawn.c)
target_compile_options(gd_bench_spawn PRIVATE ${GD_WARNINGS})

# The batched RK4's rows alone (gd_bench_batch.c): case-steps/s per core
# at 1/2/4/8 lanes against the scalar path, and a 20-case study batched
# and not.
add_executable(gd_bench_batch gd_bench_batch.c)
target_compile_options(gd_bench_batch PRIVATE ${GD_WARNINGS})
target_link_libraries(gd_bench_batch PRIVATE geardyn_core)
target_compile_definitions(gd_bench_batch PRIVATE GD_BENCH_BATCH_MAIN
  GD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Frames per second at 800x600 and the wall time of a 48-frame animation
# of the paper's case.
add_executable(gdr_bench_frames gdr_bench_frames.c)
target_include_directories(gdr_bench_frames PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(gdr_bench_frames PRIVATE ${GD_WARNINGS})
target_link_libraries(gdr_bench_frames PRIVATE geardyn_gears3d)

# Wall time of the whole paper report (six cases, all figures), split into
# solve, analysis, drawing and writing: runs `geardyn report` and reads its
# final time line.
add_executable(gdr_bench_report gdr_bench_report.c)
target_compile_options(gdr_bench_report PRIVATE ${GD_WARNINGS})
target_compile_definitions(gdr_bench_report PRIVATE
  GD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GD_GEARDYN_EXE="$<TARGET_FILE:geardyn>")
add_dependencies(gdr_bench_report geardyn)
target_link_libraries(gdr_bench_report PRIVATE geardyn_report)

# Peak resident memory of `geardyn run` on the paper's base case for
# t_end = 1, 10, 100, 1000 s (each in a child process; ru_maxrss).
add_executable(gd_bench_rss gd_bench_rss.c)
target_compile_options(gd_bench_rss PRIVATE ${GD_WARNINGS})
target_compile_definitions(gd_bench_rss PRIVATE
  GD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GD_GEARDYN_EXE="$<TARGET_FILE:geardyn>")
add_dependencies(gd_bench_rss geardyn)

# Sweep points per second of examples/speed_sweep.ini's sweep: one
# direction on one core, and both directions with their files at jobs 1, 2.
add_executable(gd_bench_sweep gd_bench_sweep.c)
target_compile_options(gd_bench_sweep PRIVATE ${GD_WARNINGS})
target_link_libraries(gd_bench_sweep PRIVATE geardyn_core)
target_compile_definitions(gd_bench_sweep PRIVATE GD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The hand-written reference kernel of the pair model (gd_ref_kernel.c),
# twice: at -O2 and at -O3 whatever the build type says, so that gd_bench
# compares the hot loop with both in one sitting.
foreach(level 2 3)
  add_library(gd_ref_kernel_o${level} OBJECT gd_ref_kernel.c)
  target_compile_options(gd_ref_kernel_o${level} PRIVATE ${GD_WARNINGS} -O${level})
  target_compile_definitions(gd_ref_kernel_o${level} PRIVATE GD_REF_NAME=gd_ref_kernel_o${level})
  target_sources(gd_bench PRIVATE $<TARGET_OBJECTS:gd_ref_kernel_o${level}>)
endforeach()
