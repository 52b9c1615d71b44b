# tests/plot.cmake — the plot layer (render/plot).
gd_add_test(test_ticks LIBS geardyn_plot)
gd_add_test(test_plot LIBS geardyn_plot)
