#!/usr/bin/env bash
# The function-size rule: no function under src/ over 150 lines, as clang-tidy's
# readability-function-size counts them (LineThreshold 150: the lines of the body, blank lines
# and comments included). Reads compile_commands.json of a configured and built tree (the
# generated shader headers must exist), so it is not part of ctest: 8 to 11 minutes on two busy
# cores.
#
#   bash tools/function_sizes.sh [BUILD_DIR]      default build/
#   VKMORPH_FUNCTION_LINES=100 VKMORPH_FUNCTION_FILES=src/app/ bash tools/function_sizes.sh
#                                                 another limit, or only the files under a path
#
# Prints each function over the limit with its size, and exits 1 if there is any.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
threshold="${VKMORPH_FUNCTION_LINES:-150}"
if [[ ! -f "$build/compile_commands.json" ]]; then
    echo "function_sizes: error: $build/compile_commands.json is missing (configure and build first)" >&2
    exit 2
fi
tidy="$(command -v clang-tidy || true)"
runner="$(command -v run-clang-tidy || true)"
if [[ -z "$tidy" || -z "$runner" ]]; then
    echo "function_sizes: error: clang-tidy and run-clang-tidy are needed (Debian: clang-tidy)" >&2
    exit 2
fi
config="{Checks: '-*,readability-function-size', CheckOptions: [{key: readability-function-size.LineThreshold, value: $threshold}]}"
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
# Every translation unit under src/, and the headers under src/ that they include (run-clang-tidy
# colours its output; the colour codes are stripped).
"$runner" -quiet -j "$(nproc)" -p "$build" -config="$config" -header-filter="^$root/src/" \
    "^$root/${VKMORPH_FUNCTION_FILES:-src/}" 2>/dev/null | sed 's/\x1b\[[0-9;]*m//g' >"$log" || true
# "file:line:col: warning: function 'name' exceeds ..." then a note "N lines including ...".
over="$(awk '
    /warning: function .* exceeds recommended size\/complexity thresholds/ {
        where = $1; sub(/:$/, "", where); name = $0; sub(/^.*function /, "", name)
        sub(/ exceeds.*$/, "", name); next
    }
    where != "" && /note: [0-9]+ lines including/ {
        n = $0; sub(/^.*note: /, "", n); sub(/ lines.*$/, "", n)
        print n " lines: " name " at " where; where = ""
    }' "$log" | sed "s|$root/||" | sort -u | sort -rn)"
if [[ -n "$over" ]]; then
    echo "$over"
    echo "function_sizes: $(wc -l <<<"$over") function(s) over $threshold lines"
    exit 1
fi
echo "function_sizes: every function under src/ is at most $threshold lines"
