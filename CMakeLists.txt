cmake_minimum_required(VERSION 3.18)
project(geardyn VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O2 everywhere in Release: the RK4 speed target is stated at -O2.
set(CMAKE_C_FLAGS_RELEASE "-O2")

option(GD_WERROR "Treat warnings as errors" OFF)
option(GD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(GD_WARNINGS -Wall -Wextra -Wshadow -Wundef -Wconversion
    -Wstrict-prototypes -Wmissing-prototypes)
if(GD_WERROR)
  list(APPEND GD_WARNINGS -Werror)
endif()
if(GD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (tests/fuzz): clang only. Every object gets the
# fuzzer's coverage hooks and ASan+UBSan; only the fuzz targets link
# libFuzzer's main. -Werror stays off unless GD_WERROR asks for it.
option(GD_FUZZ "Build the libFuzzer targets of tests/fuzz (configure with CC=clang)" OFF)
if(GD_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GD_FUZZ needs clang (CC=clang), not ${CMAKE_C_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
# The renderer's.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-pdf pangocairo)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
# fontconfig directly only for FcFini (gdr_plot_release_caches); pango and
# cairo already depend on it.
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(CGLM REQUIRED IMPORTED_TARGET cglm)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebpmux libwebp)

# PIC and hidden visibility everywhere: the layers' objects also make the
# shared libgeardyn, which exports only what include/geardyn/ declares.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_C_VISIBILITY_PRESET hidden)

# The version string is the one place geardyn's version is defined.
configure_file(include/geardyn/version.h.in
               ${CMAKE_BINARY_DIR}/generated/geardyn/version.h @ONLY)

# The layers, bottom to top (each folder's CMakeLists.txt lists them).
add_subdirectory(src)      # the solver library
add_subdirectory(render)   # figures, 3D frames, the report
add_subdirectory(cli)      # the command line
add_subdirectory(bench)    # programs that print speed figures

enable_testing()
add_subdirectory(tests)
if(GD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
