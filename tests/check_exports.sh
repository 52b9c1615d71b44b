#!/bin/sh
# check_exports.sh LIBGEARDYN INCLUDE_DIR GENERATED_DIR — libgeardyn.so
# exports exactly the public API: every symbol of `nm -D --defined-only` is
# a function declared GD_API in a public header (no internal gd_ function,
# no symbol of a dependency), every GD_API function is exported, and there
# are more than 50 of them (a library built with nothing exported, or with
# everything hidden by mistake, fails). Also the soname, libgeardyn.so.0.
set -eu
lib=$1
inc=$2
gen=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

nm -D --defined-only "$lib" | awk '{ print $NF }' | sort -u > "$tmp/exported"
cat "$inc"/geardyn/*.h "$gen"/geardyn/*.h |
    sed -n 's/^GD_API [^(]*[ *]\(gd_[a-z0-9_]*\)(.*/\1/p' | sort -u > "$tmp/declared"

n=$(wc -l < "$tmp/exported")
d=$(wc -l < "$tmp/declared")
extra=$(comm -23 "$tmp/exported" "$tmp/declared")
missing=$(comm -13 "$tmp/exported" "$tmp/declared")
if [ -n "$extra" ]; then
    echo "exported but not declared GD_API in include/geardyn/:"
    echo "$extra"
    fail=1
fi
if [ -n "$missing" ]; then
    echo "declared GD_API but not exported:"
    echo "$missing"
    fail=1
fi
if [ "$n" -le 50 ]; then
    echo "only $n symbols exported (expected more than 50)"
    fail=1
fi
soname=$(readelf -d "$lib" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
if [ "$soname" != "libgeardyn.so.0" ]; then
    echo "soname is '$soname', expected libgeardyn.so.0"
    fail=1
fi
[ "$fail" -eq 0 ] && echo "libgeardyn exports the $n functions declared GD_API ($d), soname $soname"
exit "$fail"
