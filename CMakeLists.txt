# 3.24: $<LINK_LIBRARY:WHOLE_ARCHIVE> for the shared libgeardyn.
cmake_minimum_required(VERSION 3.24)
project(geardyn VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O2 in Release; the solver library's layers at -O3 (src/CMakeLists.txt):
# README "Speed" gives the measurement. Never -march=native or
# -ffast-math: the results must be the same bits on every x86-64.
set(CMAKE_C_FLAGS_RELEASE "-O2")

option(GD_WERROR "Treat warnings as errors" OFF)
option(GD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(GD_WARNINGS -Wall -Wextra -Wshadow -Wundef -Wconversion
    -Wstrict-prototypes -Wmissing-prototypes)
if(GD_WERROR)
  list(APPEND GD_WARNINGS -Werror)
endif()
# GD_SANITIZE_FLAGS: also what a program compiled by hand against this
# build's libgeardyn.so needs (tests/library.cmake).
set(GD_SANITIZE_FLAGS "")
if(GD_SANITIZE)
  set(GD_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=all)
  add_compile_options(${GD_SANITIZE_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()
# The failure-injection tests (tests/fault.cmake): an instrumented
# geardyn_faulty and the tests that fail its N-th allocation or I/O call.
option(GD_MPI "Build geardyn with MPI (Open MPI, pkg-config ompi-c): mpirun -np N geardyn run" OFF)
option(GD_FAULT_INJECTION "Build geardyn_faulty and the failure-injection tests" OFF)
string(REPLACE ";" " " GD_SANITIZE_FLAGS_STRING "${GD_SANITIZE_FLAGS}")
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
# POSIX threads: the parallel cases of --jobs (src/base/gd_parallel.c).
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)   # SHA-256 of the input file
# The renderer's.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-pdf pangocairo)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng zlib)   # zlib: gdr_png_fast.c's checksums
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(CGLM REQUIRED IMPORTED_TARGET cglm)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebpmux libwebp)

# PIC and hidden visibility everywhere: the layers' objects also make the
# shared libgeardyn, which exports only what include/geardyn/ declares.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_C_VISIBILITY_PRESET hidden)

include(GNUInstallDirs)

# The public API: what libgeardyn exports and `cmake --install` installs
# (README.md, "Using geardyn as a library"); everything else is internal.
file(GLOB GD_PUBLIC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/geardyn/*.h)
list(APPEND GD_PUBLIC_HEADERS ${PROJECT_BINARY_DIR}/generated/geardyn/version.h)

# The version string is the one place geardyn's version is defined.
configure_file(include/geardyn/version.h.in
               ${CMAKE_BINARY_DIR}/generated/geardyn/version.h @ONLY)

# One layer: the static target geardyn_NAME from the folder NAME beside the
# calling CMakeLists.txt, whose headers it exports to the layers that link
# it (LINKS: the layers below it and the packages it uses).
function(gd_add_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;LINKS" ${ARGN})
  add_library(geardyn_${name} STATIC ${L_SOURCES})
  target_include_directories(geardyn_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${name})
  target_compile_options(geardyn_${name} PRIVATE ${GD_WARNINGS})
  target_link_libraries(geardyn_${name} PUBLIC ${L_LINKS})
endfunction()

# The layers, bottom to top (each folder's CMakeLists.txt lists them).
add_subdirectory(src)      # the solver library
add_subdirectory(render)   # figures, 3D frames, the report
add_subdirectory(cli)      # the command line
add_subdirectory(bench)    # programs that print speed figures

# Installed: bin/geardyn (cli/CMakeLists.txt), lib/libgeardyn.so*, the
# public headers, geardyn.pc and the CMake package geardyn::geardyn.
install(FILES ${GD_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/geardyn)
file(RELATIVE_PATH GD_PC_PREFIX_FROM_PCDIR
     /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" GD_PC_PREFIX_FROM_PCDIR "${GD_PC_PREFIX_FROM_PCDIR}")
configure_file(cmake/geardyn.pc.in ${PROJECT_BINARY_DIR}/geardyn.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/geardyn.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

include(CMakePackageConfigHelpers)
set(GD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/geardyn)
install(EXPORT geardynTargets NAMESPACE geardyn:: DESTINATION ${GD_CMAKE_DIR})
configure_package_config_file(cmake/geardynConfig.cmake.in
  ${PROJECT_BINARY_DIR}/geardynConfig.cmake INSTALL_DESTINATION ${GD_CMAKE_DIR})
# 0.x: a new minor version may change the API (the soname is 0 throughout).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/geardynConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/geardynConfig.cmake
              ${PROJECT_BINARY_DIR}/geardynConfigVersion.cmake
        DESTINATION ${GD_CMAKE_DIR})

enable_testing()
add_subdirectory(tests)
if(GD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
