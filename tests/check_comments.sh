#!/bin/sh
# check_comments.sh SRCDIR — fails if a tracked source, test, template or
# README line points somewhere a clone of the project cannot follow: the
# design folder that lived beside the repository, its notes by file name,
# or an issue number. Comments cite the published source (ISO 6336-1 clause,
# ISO 21771, the paper's table or equation) or a README section instead.
#
# The pattern is built from pieces so that this file does not match itself.
# Files: `git ls-files` when SRCDIR is a git work tree, else every file under
# the same folders (an unpacked source archive).
set -u
src=${1:?usage: check_comments.sh SRCDIR}
cd "$src" || exit 2

sh_=shared
md_='\.md'
pat="\.\./${sh_}/|${sh_}/(design|spec|paper)|[Ii]ssue [0-9]+"
pat="$pat|(MODEL|outputs|NOTES|STYLE|PLATFORM)${md_}"
where="src render cli include tests examples bench templates README.md CMakeLists.txt"

# The pattern must catch what it is for and pass a clean line, or the
# check below proves nothing.
i_=ssue
m_=md
for bad in "see ../${sh_}/x" "${sh_}/design/X" "(i${i_} 4)" "I${i_} 12:" \
           "MODEL.${m_} §5" "outputs.${m_}" "NOTES.${m_} 7" "STYLE.${m_}" "PLATFORM.${m_}"; do
    if ! printf '%s\n' "$bad" | grep -qE -e "$pat"; then
        echo "check_comments.sh: the pattern misses '$bad'" >&2
        exit 1
    fi
done
if printf '%s\n' "ISO 6336-1 §9 (README, The model)" | grep -qE -e "$pat"; then
    echo "check_comments.sh: the pattern matches a clean line" >&2
    exit 1
fi

if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    # shellcheck disable=SC2086
    hits=$(git ls-files -z -- $where | xargs -0 grep -nIE -e "$pat" --)
else
    # shellcheck disable=SC2086
    hits=$(find $where -type f -exec grep -nIE -e "$pat" -- {} +)
fi
if [ -n "$hits" ]; then
    printf '%s\n' "$hits"
    n=$(printf '%s\n' "$hits" | wc -l)
    echo "check_comments.sh: $n line(s) cite the design folder or an issue number;" \
         "cite the published source or a README section instead" >&2
    exit 1
fi
echo "check_comments.sh: no line cites the design folder or an issue number"
exit 0
