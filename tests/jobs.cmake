# tests/jobs.cmake — parallel cases: the ordered loop of src/base/gd_parallel,
# `geardyn run --jobs` and `geardyn report --jobs` against --jobs 1 (every
# file byte for byte), the study's progress events serialised. About 10 s
# (two reports of a 0.2 s paper case): slow.
gd_add_test(test_jobs SLOW LIBS geardyn_report)
add_dependencies(test_jobs geardyn)
