#!/bin/sh
# check_install.sh CMAKE BUILD_DIR SOURCE_DIR CC "EXTRA_FLAGS" — what
# `cmake --install` puts under a prefix is a library a program can use
# (README.md, "Using geardyn as a library"):
#   1. the install tree holds bin/geardyn, its renderer modules
#      lib/geardyn/geardyn_gl.so and geardyn_report.so, libgeardyn.so ->
#      .so.0 -> .so.VERSION, the public headers and nothing else under
#      include/geardyn/, geardyn.pc and the CMake package files; the
#      installed `geardyn report` finds its module (a folder that is not a
#      results folder is then bad input, exit 2, not a missing module, 1);
#   2. examples/embed.c compiled with `pkg-config --cflags --libs geardyn`
#      prints the dynamic factor of the first case of examples/paper.ini,
#      and it equals the dynamic_factor of that case's summary.json written
#      by the installed `geardyn run`, to the last bit;
#   3. embed on a missing file prints the library's message and exits 2;
#   4. the same program built by a CMake project through
#      find_package(geardyn) and geardyn::geardyn prints the same line.
# EXTRA_FLAGS is what a program must add to link against this build's
# library (the sanitizer flags in a GD_SANITIZE build, else empty).
set -eu
cmake=$1
build=$2
src=$3
cc=$4
extra=$5
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
p=$tmp/prefix
fail() { echo "FAIL: $*"; exit 1; }

"$cmake" --install "$build" --prefix "$p" > "$tmp/install.log" ||
    { cat "$tmp/install.log"; fail "cmake --install"; }

# 1. The tree.
version=$(sed -n 's/^#define GD_VERSION "\(.*\)"$/\1/p' "$build/generated/geardyn/version.h")
[ -n "$version" ] || fail "no GD_VERSION in the generated version.h"
for f in bin/geardyn lib/geardyn/geardyn_gl.so lib/geardyn/geardyn_report.so \
         lib/libgeardyn.so.$version lib/pkgconfig/geardyn.pc \
         lib/cmake/geardyn/geardynConfig.cmake lib/cmake/geardyn/geardynConfigVersion.cmake \
         lib/cmake/geardyn/geardynTargets.cmake include/geardyn/geardyn.h \
         include/geardyn/version.h; do
    [ -f "$p/$f" ] || fail "$f not installed"
done
[ "$(readlink "$p/lib/libgeardyn.so")" = libgeardyn.so.0 ] || fail "libgeardyn.so is not a link to libgeardyn.so.0"
[ "$(readlink "$p/lib/libgeardyn.so.0")" = "libgeardyn.so.$version" ] ||
    fail "libgeardyn.so.0 is not a link to libgeardyn.so.$version"
# Exactly the source tree's public headers, plus the generated version.h.
(cd "$src/include/geardyn" && ls *.h; echo version.h) | sort > "$tmp/want"
(cd "$p/include/geardyn" && ls) | sort > "$tmp/got"
cmp -s "$tmp/want" "$tmp/got" || { diff "$tmp/want" "$tmp/got"; fail "include/geardyn/ differs from the public headers"; }
grep -q "^#define GD_VERSION \"$version\"" "$p/include/geardyn/version.h" || fail "installed version.h"

# 2. embed.c through pkg-config, against the installed tree only.
flags=$(PKG_CONFIG_PATH=$p/lib/pkgconfig pkg-config --cflags --libs geardyn) ||
    fail "pkg-config --cflags --libs geardyn"
# shellcheck disable=SC2086  # word splitting of the flags is intended
"$cc" -std=c17 -Wall -Wextra -Werror $extra "$src/examples/embed.c" $flags -o "$tmp/embed" ||
    fail "compiling examples/embed.c with: $flags"
LD_LIBRARY_PATH=$p/lib "$tmp/embed" "$src/examples/paper.ini" > "$tmp/embed.out" ||
    fail "embed exited $?"
read -r id key value < "$tmp/embed.out" || fail "embed printed nothing"
[ "$key" = dynamic_factor ] || fail "embed printed: $(cat "$tmp/embed.out")"
"$p/bin/geardyn" run "$src/examples/paper.ini" --case "$id" --out "$tmp/out" --quiet ||
    fail "installed geardyn run --case $id"
json=$(sed -n 's/^[[:space:]]*"dynamic_factor":[[:space:]]*\([^,]*\),*$/\1/p' "$tmp/out/$id/summary.json")
[ -n "$json" ] || fail "no dynamic_factor in $id/summary.json"
# Both are shortest round-trip or %.17g decimal forms: equal as doubles.
awk -v a="$value" -v b="$json" 'BEGIN { exit !(a + 0 == b + 0 && a + 0 > 1) }' ||
    fail "embed says $value, summary.json says $json"
echo "embed: $id dynamic_factor $value; summary.json: $json"
set +e
"$p/bin/geardyn" report --from "$tmp/out/$id" > /dev/null 2> "$tmp/report.err"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "installed geardyn report --from a case folder exited $rc, expected 2: $(cat "$tmp/report.err")"

# 3. An error is the library's message and exit status 2.
set +e
LD_LIBRARY_PATH=$p/lib "$tmp/embed" "$tmp/missing.ini" > /dev/null 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "embed on a missing file exited $rc, expected 2"
grep -q "^embed: $tmp/missing.ini: cannot open" "$tmp/err" || fail "embed's message: $(cat "$tmp/err")"

# 4. The CMake package.
mkdir "$tmp/proj"
cat > "$tmp/proj/CMakeLists.txt" <<EOF2
cmake_minimum_required(VERSION 3.24)
project(embed C)
find_package(geardyn $version REQUIRED)
add_executable(embed "$src/examples/embed.c")
target_link_libraries(embed PRIVATE geardyn::geardyn)
EOF2
"$cmake" -S "$tmp/proj" -B "$tmp/proj/build" -DCMAKE_C_COMPILER="$cc" \
    -DCMAKE_PREFIX_PATH="$p" -DCMAKE_C_FLAGS="$extra" -DCMAKE_EXE_LINKER_FLAGS="$extra" \
    > "$tmp/proj.log" 2>&1 || { cat "$tmp/proj.log"; fail "configuring a find_package(geardyn) project"; }
"$cmake" --build "$tmp/proj/build" > "$tmp/proj.log" 2>&1 ||
    { cat "$tmp/proj.log"; fail "building against geardyn::geardyn"; }
# Its RPATH points into the prefix: no LD_LIBRARY_PATH.
"$tmp/proj/build/embed" "$src/examples/paper.ini" > "$tmp/cmake.out" || fail "CMake-built embed exited $?"
cmp -s "$tmp/embed.out" "$tmp/cmake.out" ||
    fail "CMake-built embed printed: $(cat "$tmp/cmake.out")"
echo "find_package(geardyn $version): the same line"
