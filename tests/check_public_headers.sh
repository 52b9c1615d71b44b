#!/bin/sh
# check_public_headers.sh CC INCLUDE_DIR GENERATED_DIR — the public headers
# (README.md, "Using geardyn as a library") stand alone:
#   - each compiles as the only include of a C17 file, with the project's
#     warnings as errors, and twice in a row (its include guard works);
#   - each includes only other public headers ("geardyn/x.h" that exist in
#     INCLUDE_DIR/geardyn or GENERATED_DIR/geardyn) and standard C headers,
#     never an internal gd_*.h or a dependency's header (cJSON, GSL, ...);
#   - every function it declares is marked GD_API (so libgeardyn exports it).
# Does not check what the functions do; the exports test checks the library.
set -eu
cc=$1
inc=$2
gen=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
n=0
std=' assert.h complex.h ctype.h errno.h fenv.h float.h inttypes.h iso646.h limits.h
 locale.h math.h setjmp.h signal.h stdalign.h stdarg.h stdatomic.h stdbool.h stddef.h
 stdint.h stdio.h stdlib.h stdnoreturn.h string.h tgmath.h threads.h time.h uchar.h
 wchar.h wctype.h '
std=$(echo "$std" | tr '\n' ' ')
for h in "$inc"/geardyn/*.h "$gen"/geardyn/*.h; do
    name=geardyn/$(basename "$h")
    n=$((n + 1))
    printf '#include "%s"\n#include "%s"\ntypedef int not_empty;\n' "$name" "$name" > "$tmp/one.c"
    if ! "$cc" -std=c17 -Wall -Wextra -Wshadow -Wundef -Wconversion -Wstrict-prototypes \
        -Wmissing-prototypes -Wpedantic -Werror -fsyntax-only \
        -I"$inc" -I"$gen" "$tmp/one.c" 2> "$tmp/err"; then
        echo "$name does not compile alone:"
        cat "$tmp/err"
        fail=1
    fi
    # Every #include: a standard header or an existing public one.
    for i in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*\(.*\)$/\1/p' "$h" | tr -d ' '); do
        case $i in
            \<*\>)
                b=$(echo "$i" | tr -d '<>')
                case $std in
                    *" $b "*) ;;
                    *) echo "$name includes $i, not a standard C header"; fail=1 ;;
                esac ;;
            \"geardyn/*\")
                b=$(echo "$i" | tr -d '"')
                if [ ! -f "$inc/$b" ] && [ ! -f "$gen/$b" ]; then
                    echo "$name includes $i, not a public header"; fail=1
                fi ;;
            *) echo "$name includes $i, not a public header"; fail=1 ;;
        esac
    done
    # A declaration at column 0 of a gd_ function ("type gd_x(" or
    # "type *gd_x(") must begin with GD_API.
    bad=$(grep -nE '^[A-Za-z_][A-Za-z0-9_ *]*[ *]gd_[a-z0-9_]+\(' "$h" |
          grep -vE '^[0-9]+:(GD_API |typedef )' || true)
    if [ -n "$bad" ]; then
        echo "$name declares functions without GD_API:"
        echo "$bad"
        fail=1
    fi
done
if [ "$n" -lt 14 ]; then
    echo "only $n public headers found under $inc and $gen"
    fail=1
fi
[ "$fail" -eq 0 ] && echo "$n public headers stand alone"
exit "$fail"
