#!/usr/bin/env bash
# Mutation check: plants each bug of tests/mutations/*.patch in a scratch copy of the tree,
# builds it, runs the tests the patch names, and reports whether the suite caught the bug.
# A caught bug is a failing test run; a missed one means the suite passes with the bug in it.
#
#   bash tools/mutate.sh                 every mutation
#   bash tools/mutate.sh NAME...         only these (tests/mutations/NAME.patch)
#
# Each patch starts with two header lines, then a unified diff against the repository root:
#   # bug: what the planted bug does
#   # tests: a ctest -R regular expression for the tests that must catch it
# The scratch copy (build-mutate/, or VKMORPH_MUTATE_DIR) holds the tracked files as they are in
# the working tree and one build, rebuilt incrementally per mutation. The GPU tests run on
# lavapipe with VKMORPH_REQUIRE_GPU=1, so a missing device fails instead of passing by a skip.
# Not part of the per-commit test command: a run from scratch took 8 min 49 s on two cores (the
# first build, then 12 mutations of 7 to 39 s each).
# Exits 1 if any mutation was missed or its patch failed to apply or build.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
scratch="${VKMORPH_MUTATE_DIR:-$root/build-mutate}"
jobs="$(nproc)"

# shellcheck source=lavapipe_env.sh
source "$root/tools/lavapipe_env.sh"
export VKMORPH_REQUIRE_GPU=1
vkmorph_pin_lavapipe mutate

patches=()
if (($# > 0)); then
    for name in "$@"; do
        patches+=("$root/tests/mutations/$name.patch")
    done
else
    patches=("$root"/tests/mutations/*.patch)
fi
for patch in "${patches[@]}"; do
    if [[ ! -f "$patch" ]]; then
        echo "vkmorph mutate: error: no such mutation: $patch" >&2
        exit 2
    fi
done

echo "vkmorph mutate: copying the tracked files into $scratch/src"
rm -rf "$scratch/src"
mkdir -p "$scratch/src"
(cd "$root" && git ls-files -z | tar --null -T - -cf -) | tar -C "$scratch/src" -xf -
if [[ ! -f "$scratch/build/build.ninja" ]]; then
    cmake -S "$scratch/src" -B "$scratch/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        >"$scratch/configure.log"
fi
echo "vkmorph mutate: building the unmutated tree"
cmake --build "$scratch/build" -j"$jobs" >"$scratch/build.log"

header() {  # header FIELD PATCH: the value of "# FIELD: ..." in the patch
    sed -n "s/^# $1: //p" "$2" | head -n 1
}

rows=()
failed=0
for patch in "${patches[@]}"; do
    name="$(basename "$patch" .patch)"
    tests="$(header tests "$patch")"
    bug="$(header bug "$patch")"
    start="$SECONDS"
    log="$scratch/$name.log"
    result=""
    if ! patch -s -p1 -d "$scratch/src" <"$patch" >"$log" 2>&1; then
        result="PATCH FAILED"
    elif ! cmake --build "$scratch/build" -j"$jobs" >>"$log" 2>&1; then
        result="BUILD FAILED"
    elif ctest --test-dir "$scratch/build" -R "$tests" -j"$jobs" --timeout 300 >>"$log" 2>&1; then
        result="missed"
    else
        result="caught"
    fi
    if [[ "$result" != "PATCH FAILED" ]]; then
        patch -s -R -p1 -d "$scratch/src" <"$patch" >>"$log" 2>&1
    fi
    failing="$(grep -c -E '^\s*[0-9]+ - .*\((Failed|Timeout|Subprocess)' "$log" || true)"
    took=$((SECONDS - start))
    # A '|' inside a Markdown table cell must be escaped, also within code.
    rows+=("| $name | $bug | \`${tests//|/\\|}\` | $result | $failing | ${took}s |")
    echo "vkmorph mutate: $name: $result ($failing failing tests, ${took}s)"
    [[ "$result" == caught ]] || failed=1
done

echo
echo "| mutation | planted bug | tests run | result | failing tests | time |"
echo "|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"
exit "$failed"
