#!/bin/sh
# check_layers_selftest.sh — shows that check_layers.sh can fail: on a tiny
# tree made in a temporary folder it must pass while the includes go down
# the layers, and fail (status 1, the expected line) for each kind of
# violation put in on its own: an upward include, a library file including
# render/, a public header including an internal one, a header in no layer,
# a source in a folder the list does not name.
#
#   sh tests/check_layers_selftest.sh tests/check_layers.sh

check=${1:?usage: check_layers_selftest.sh PATH/TO/check_layers.sh}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gd_layers_XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}

# A clean tree: include/geardyn < src/base < src/gear < render/plot < cli.
make_tree() {
    rm -rf "$tmp/t"
    mkdir -p "$tmp/t/include/geardyn" "$tmp/t/src/base" "$tmp/t/src/gear" \
             "$tmp/t/render/plot" "$tmp/t/cli" "$tmp/t/tests"
    printf 'include/geardyn\nsrc/base\nsrc/gear\nrender/plot\ncli\n' > "$tmp/t/tests/layers.txt"
    printf '#include "geardyn/version.h"\n' > "$tmp/t/include/geardyn/pub.h"
    printf '#define V "1"\n' > "$tmp/t/include/geardyn/version.h.in"
    printf '#include "geardyn/pub.h"\n' > "$tmp/t/src/base/gd_a.h"
    printf '#include "gd_a.h"\n#include <stdio.h>\n' > "$tmp/t/src/base/gd_a.c"
    printf '#include "gd_a.h"\n' > "$tmp/t/src/gear/gd_b.h"
    printf '#include "gd_b.h"\n' > "$tmp/t/src/gear/gd_b.c"
    printf '#include "gd_b.h"\n#include "geardyn/pub.h"\n' > "$tmp/t/render/plot/gdr_p.h"
    printf '#include "gdr_p.h"\n#include "gd_a.h"\n' > "$tmp/t/cli/main.c"
}

# expect STATUS TEXT: runs the check on the tree, wants that status and, for
# a failure, TEXT (a fixed string) among its messages.
expect() {
    want=$1 text=$2
    sh "$check" "$tmp/t" > "$tmp/out" 2>&1
    got=$?
    if [ "$got" -ne "$want" ]; then
        fail "status $got, expected $want, for: $text"
        sed 's/^/  | /' "$tmp/out" >&2
    elif [ -n "$text" ] && ! grep -F -q -- "$text" "$tmp/out"; then
        fail "no line \"$text\" in:"
        sed 's/^/  | /' "$tmp/out" >&2
    fi
}

make_tree
expect 0 ""

make_tree
printf '#include "gd_a.h"\n#include "gd_b.h"\n' > "$tmp/t/src/base/gd_a.c"
expect 1 'src/base/gd_a.c:2: includes "gd_b.h" from a higher layer, src/gear (this file is in src/base)'

make_tree
printf '#include "gd_b.h"\n\n#include "gdr_p.h"\n' > "$tmp/t/src/gear/gd_b.c"
expect 1 'src/gear/gd_b.c:3: includes "gdr_p.h" from a higher layer, render/plot (this file is in src/gear); src/ and include/ never include render/ or cli/'

make_tree
printf '#include "gd_a.h"\n' > "$tmp/t/include/geardyn/pub.h"
expect 1 'include/geardyn/pub.h:1: public header includes "gd_a.h" from src/base'

make_tree
printf '#include "nowhere.h"\n' >> "$tmp/t/cli/main.c"
expect 1 'cli/main.c:3: includes "nowhere.h", which is in no layer'

make_tree
mkdir -p "$tmp/t/src/extra"
printf '#include "gd_a.h"\n' > "$tmp/t/src/extra/gd_x.c"
expect 1 'src/extra/gd_x.c: in a folder that'

if [ "$failures" -ne 0 ]; then
    echo "check_layers_selftest.sh: $failures case(s) failed" >&2
    exit 1
fi
echo "check_layers_selftest.sh: check_layers.sh passes the clean tree and fails all 5 violations"
