#!/bin/sh
# check_layers.sh — checks from the sources that no file includes a header
# of a higher layer.
#
#   sh tests/check_layers.sh SOURCE_DIR [LAYERS_FILE]
#
# LAYERS_FILE (default SOURCE_DIR/tests/layers.txt) lists the layer folders
# bottom to top. For every #include "..." of every .c and .h under src/,
# render/, cli/ and include/ of SOURCE_DIR it finds the folder the header
# lives in: a path with a folder ("geardyn/x.h") by its last folder and name
# (include/geardyn/x.h, or x.h.in for a header CMake configures, such as
# geardyn/version.h), a bare name by the name alone among the layers'
# headers (the including file's own folder first). It fails, naming
# file:line, when
#   - the header is in a higher layer than the including file (for a file
#     under src/ or include/: also any header of render/ or cli/);
#   - a public header (include/geardyn/) includes a header that is not
#     public;
#   - the header is found in no layer, or by its name in two other layers;
#   - a source file sits in a folder the layer list does not name.
# Angle-bracket includes (system and library headers) are not checked: the
# layers' CMake targets already decide which libraries each layer links.
# Exit status: 0 clean, 1 violations (one line each on stderr), 2 usage.
# POSIX sh, find and awk only.

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
    echo "usage: check_layers.sh SOURCE_DIR [LAYERS_FILE]" >&2
    exit 2
fi
root=$1
layers=${2:-$root/tests/layers.txt}
if [ ! -r "$layers" ]; then
    echo "check_layers.sh: cannot read the layer list $layers" >&2
    exit 2
fi
cd "$root" || exit 2

# Headers of the layers (the folders that exist), then the files to check.
# Both lists are made here, so a file name with a newline is not a concern
# for sources that follow the project's naming.
existing=$(awk '!/^[ \t]*(#|$)/ { print $1 }' "$layers" | while read -r d; do
    [ -d "$d" ] && printf '%s\n' "$d"
done)
scan=""
for d in src render cli include; do
    [ -d "$d" ] && scan="$scan $d"
done
if [ -z "$scan" ]; then
    echo "check_layers.sh: no src/, render/, cli/ or include/ under $root" >&2
    exit 2
fi
headers=$( [ -n "$existing" ] && find $existing -type f \( -name '*.h' -o -name '*.h.in' \) | sort)
# shellcheck disable=SC2086  # word splitting of the folder list is meant
sources=$(find $scan -type f \( -name '*.c' -o -name '*.h' \) | sort)

printf '%s\n' "$sources" | awk -v layers_file="$layers" -v headers="$headers" '
function layer_of(path,   i, best, bl) {
    best = 0; bl = 0
    for (i = 1; i <= n_layers; i++)
        if ((index(path, layer[i] "/") == 1) && length(layer[i]) > bl) {
            best = i; bl = length(layer[i])
        }
    return best
}
function under_library(path) {
    return index(path, "src/") == 1 || index(path, "include/") == 1
}
function upper_folder(l) {
    return index(layer[l], "render/") == 1 || layer[l] == "render" ||
           index(layer[l], "cli/") == 1 || layer[l] == "cli"
}
function complain(msg) {
    print msg > "/dev/stderr"
    bad++
}
BEGIN {
    while ((getline line < layers_file) > 0) {
        if (line ~ /^[ \t]*(#|$)/) continue
        split(line, f, /[ \t]+/)
        d = f[1] == "" ? f[2] : f[1]
        sub(/\/+$/, "", d)
        if (d in rank) {
            print "check_layers.sh: " layers_file ": " d " is listed twice" > "/dev/stderr"
            usage_error = 1
            exit 2
        }
        layer[++n_layers] = d
        rank[d] = n_layers
    }
    close(layers_file)
    if (n_layers == 0) {
        print "check_layers.sh: " layers_file " lists no layer" > "/dev/stderr"
        usage_error = 1
        exit 2
    }
    # key -> the layers holding a header of that key (SUBSEP-separated).
    nh = split(headers, hl, "\n")
    for (i = 1; i <= nh; i++) {
        h = hl[i]
        if (h == "") continue
        l = layer_of(h)
        if (l == 0) continue
        sub(/\.in$/, "", h)
        n = split(h, part, "/")
        name = part[n]
        # bare name, and last-folder/name ("geardyn/x.h")
        add_key(name, l)
        if (n >= 2) add_key(part[n - 1] "/" name, l)
    }
}
function add_key(k, l) {
    if (!((k, l) in has)) {
        has[k, l] = 1
        where[k] = (k in where) ? where[k] " " l : l
    }
}
{
    file = $0
    if (file == "") next
    nfiles++
    fl = layer_of(file)
    if (fl == 0) {
        complain(file ": in a folder that " layers_file " does not list")
        next
    }
    ln = 0
    while ((getline src < file) > 0) {
        ln++
        if (src !~ /^[ \t]*#[ \t]*include[ \t]*"/) continue
        inc = src
        sub(/^[ \t]*#[ \t]*include[ \t]*"/, "", inc)
        sub(/".*$/, "", inc)
        nincl++
        n = split(inc, part, "/")
        key = n >= 2 ? part[n - 1] "/" part[n] : inc
        if (inc ~ /(^|\/)\.\.?\// || n > 2 || !(key in where)) {
            complain(file ":" ln ": includes \"" inc "\", which is in no layer of " layers_file)
            continue
        }
        # The own folder first; otherwise the name must be unique.
        if ((key, fl) in has) {
            hl_ = fl
        } else {
            m = split(where[key], cand, " ")
            if (m > 1) {
                s = layer[cand[1]]
                for (j = 2; j <= m; j++) s = s " and " layer[cand[j]]
                complain(file ":" ln ": includes \"" inc "\", found in " s ": ambiguous")
                continue
            }
            hl_ = cand[1] + 0
        }
        if (layer[fl] == "include/geardyn" && layer[hl_] != "include/geardyn") {
            complain(file ":" ln ": public header includes \"" inc "\" from " layer[hl_] \
                     ": public headers include only other public headers (geardyn/*.h)")
        } else if (hl_ > fl) {
            msg = file ":" ln ": includes \"" inc "\" from a higher layer, " layer[hl_] \
                  " (this file is in " layer[fl] ")"
            if (under_library(file) && upper_folder(hl_))
                msg = msg "; src/ and include/ never include render/ or cli/"
            complain(msg)
        }
    }
    close(file)
}
END {
    if (usage_error) exit 2
    printf "check_layers.sh: %d files, %d includes, %d upward or unresolved\n", \
           nfiles, nincl, bad
    exit bad > 0 ? 1 : 0
}'
