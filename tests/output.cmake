# Summary statistics and the three contract files.
gd_add_test(test_summary)
gd_add_test(test_output)
# The streamed solve, the running summary and the bounded analysis window.
gd_add_test(test_stream)
# Case folders committed whole: failures, stale files, temporaries of dead
# runs, a folder in a file's place, a full disk (root: a 1000 kB tmpfs).
gd_add_test(test_commit)
# Replaced folders' files written over instead of deleted: the checks of
# gd_atomic_file_adopt, block writers over spares, a rerun's bytes.
gd_add_test(test_spares)
add_dependencies(test_spares geardyn)
