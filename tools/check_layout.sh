#!/usr/bin/env bash
# The rules of the source tree that no compiler checks, in well under a second (ctest
# layout.sourceRules runs it):
#   - CLI11 is included only under src/cli, the command line's one home;
#   - no file under src/ is over 700 lines;
#   - no string literal in src/core, src/io, src/render or src/vk names a command-line option
#     ("--name"): those layers give a neutral reason, and the layer that owns the option words
#     the message with it.
# The function-size rule (no function over 150 lines) needs a parser: tools/function_sizes.sh.
# Prints one line per broken rule and exits 1 if there is any.
set -euo pipefail

root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
cd "$root"
max_lines=700
failed=0

while IFS= read -r file; do
    echo "check_layout: $file includes CLI11; only src/cli may"
    failed=1
done < <(grep -rlE '#[[:space:]]*include[[:space:]]*[<"]CLI/' src | grep -v '^src/cli/' | sort)

while read -r lines file; do
    if [[ "$file" != total && "$lines" -gt "$max_lines" ]]; then
        echo "check_layout: $file has $lines lines, more than $max_lines"
        failed=1
    fi
done < <(find src -type f \( -name '*.cpp' -o -name '*.h' \) -print0 | sort -z |
    xargs -0 wc -l)

# String literals holding --name, outside comment lines.
while IFS= read -r hit; do
    echo "check_layout: a message below the app names a command-line option: $hit"
    failed=1
done < <(grep -rnE '"[^"]*--[a-z][^"]*"' src/core src/io src/render src/vk |
    grep -vE '^[^:]+:[0-9]+:[[:space:]]*//' || true)

exit "$failed"
