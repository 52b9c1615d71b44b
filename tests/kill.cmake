# tests/kill.cmake — `geardyn run` killed with SIGKILL at each committed
# case folder: every folder whole or absent, only the dead run's temporaries
# left, and a second run cleans them (tests/test_kill.c).
gd_add_test(test_kill SLOW)   # ~12 s: twelve runs of six 1 s cases
