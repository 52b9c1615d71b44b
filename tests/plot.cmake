# tests/plot.cmake — the plot layer (render/plot).
gd_add_test(test_ticks LIBS geardyn_plot)
gd_add_test(test_plot LIBS geardyn_plot)
# Colour maps, styled reference lines and stacked line labels.
gd_add_test(test_plot_map LIBS geardyn_plot)
# The hand-written encoder of opaque PNGs (gdr_png_fast.c): round trips
# through libpng and zlib, bytes, sizes, errors.
gd_add_test(test_png_fast LIBS geardyn_plot)
