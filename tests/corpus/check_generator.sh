#!/usr/bin/env bash
# Checks that tools/make_corpus.cpp still writes exactly the committed corpus files.
#
#   check_generator.sh GENERATOR_BINARY SCRATCH_DIR
#
# Runs the generator into SCRATCH_DIR and compares every file it writes with the file of the
# same name under tests/corpus/, byte for byte. A missing or different file fails, naming it:
# either the generator changed (regenerate with `build/vkmorph_make_corpus tests/corpus` and
# commit the files) or a committed file was edited by hand (make the edit in the generator).
set -euo pipefail

if [ "$#" -ne 2 ]; then
    echo "usage: check_generator.sh GENERATOR_BINARY SCRATCH_DIR" >&2
    exit 1
fi
generator=$1
scratch=$2
corpus=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

rm -rf "$scratch"
"$generator" "$scratch" >/dev/null
count=0
failed=0
while IFS= read -r -d '' file; do
    rel=${file#"$scratch"/}
    count=$((count + 1))
    if [ ! -f "$corpus/$rel" ]; then
        echo "FAIL: the generator writes $rel, which tests/corpus/ does not hold"
        failed=1
    elif ! cmp -s "$file" "$corpus/$rel"; then
        echo "FAIL: tests/corpus/$rel differs from what the generator writes"
        failed=1
    fi
done < <(find "$scratch" -type f -print0)
if [ "$count" -lt 100 ]; then
    echo "FAIL: the generator wrote only $count files"
    failed=1
fi
if [ "$failed" -eq 0 ]; then
    echo "ok: all $count generated files equal the committed ones"
fi
exit "$failed"
