# tests/report.cmake — `geardyn report` and the HTML report.
# test_report runs the built geardyn on a shortened paper case; the
# browser test opens the report in headless Chromium (slow) and keeps a
# screenshot in this build folder: tests/report_screenshot.png.
# test_report takes ~13 s: slow.
gd_add_test(test_report SLOW LIBS geardyn_report)
add_dependencies(test_report geardyn)
gd_add_test(test_report_browser SLOW LIBS geardyn_report)
add_dependencies(test_report_browser geardyn)
target_compile_definitions(test_report_browser PRIVATE
  GDR_ARTEFACT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
# The study runner (library) and a results folder that stands alone.
gd_add_test(test_study SLOW LIBS geardyn_report)
add_dependencies(test_study geardyn)
# The sweep chapter on the hand-made sweep folder tests/data/sweep/run-up.
gd_add_test(test_report_sweep LIBS geardyn_report)
# The design review: badges at the limits, review.csv bytes, the case-file
# sections [review], [reproduces], [report], twins solved once (~9 s with the
# report it runs: slow).
gd_add_test(test_review SLOW LIBS geardyn_report)
add_dependencies(test_review geardyn)
# The load-capacity chapter, the rating's design-review columns, the
# [review] safety minimums and the sweep's safety-factor figures on the
# hand-made tests/data/rating (with the sweep fixture).
gd_add_test(test_report_rating LIBS geardyn_report)
# The tolerance-study chapter and its figures on a Monte Carlo folder the
# test writes (samples.csv of 200 rows, a hand-written statistics.json).
gd_add_test(test_report_montecarlo LIBS geardyn_report)
# The same folder beside a shortened one-case report, through
# `geardyn report --from` (two reports: slow).
gd_add_test(test_report_montecarlo_cli SLOW)
add_dependencies(test_report_montecarlo_cli geardyn)
# The report drawn from what the study handed its observer in this process
# (gdr_results_memory) against the files' build: the same bytes, with the
# CSV files moved away; gaps in what was told fall back to the files (three
# short studies: slow).
gd_add_test(test_report_memory SLOW LIBS geardyn_report)
# `geardyn report --from` on a folder whose sweep, tolerance-study or
# rating files are not as written: exit 2, the one line, nothing written
# (a report and ten refusals: slow).
gd_add_test(test_report_from_parts SLOW)
add_dependencies(test_report_from_parts geardyn)
