#!/bin/sh
# check_no_gl.sh GEARDYN GL_MODULE REPORT_MODULE — the command line maps no
# OpenGL and no cairo or pango: the dynamic dependencies of the geardyn
# program (ldd: the whole closure) include no OSMesa, libLLVM,
# libGL/GLX/EGL, gallium or glapi, and no cairo, pango or harfbuzz, while
# those of the 3D renderer module geardyn_gl.so do include OSMesa and those
# of the report module geardyn_report.so cairo and pango (so the patterns
# are the right ones); and `geardyn --version` still maps none of them when
# it runs (the libraries LD_DEBUG=files of the loader says it initialises).
set -eu
exe=$1
module=$2
report=$3
gl='libOSMesa|libLLVM|libGL\.so|libGLX|libEGL|libgallium|libglapi|libcairo|libpango|libharfbuzz'
fail=0

deps=$(ldd "$exe")
case "$deps" in
*libc.so*) ;;
*) echo "ldd $exe printed no libc: $deps"; exit 1 ;;
esac
if printf '%s\n' "$deps" | grep -E "$gl"; then
    echo "$exe links OpenGL or cairo (above)"
    fail=1
fi
if ! ldd "$module" | grep -q 'libOSMesa'; then
    echo "$module does not link libOSMesa: the pattern tests nothing"
    fail=1
fi
if ! ldd "$report" | grep -q 'libcairo' || ! ldd "$report" | grep -q 'libpango'; then
    echo "$report does not link libcairo and libpango: the pattern tests nothing"
    fail=1
fi
loaded=$(LD_DEBUG=files "$exe" --version 2>&1 >/dev/null | grep 'calling init' || true)
if [ -z "$loaded" ]; then
    echo "LD_DEBUG=files showed no library loaded by $exe --version"
    fail=1
fi
if printf '%s\n' "$loaded" | grep -E "$gl"; then
    echo "$exe --version loads OpenGL or cairo (above)"
    fail=1
fi
exit $fail
