#!/usr/bin/env bash
# Mutation check: plants each bug of tests/mutations/*.patch in a scratch copy of the tree,
# builds it, runs the tests the patch names, and reports whether the suite caught the bug.
# A caught bug is a failing test run; a missed one means the suite passes with the bug in it.
#
#   bash tools/mutate.sh                 every mutation
#   bash tools/mutate.sh NAME...         only these (tests/mutations/NAME.patch)
#   bash tools/mutate.sh --check [BUILD] no build: every patch's header is complete, its files
#                                        are the ones it changes, and it applies to the working
#                                        tree as a run applies it; with BUILD (a configured
#                                        build folder), its test pattern names some test there
#
# Each patch starts with three header lines, then a unified diff against the repository root:
#   # bug: what the planted bug does
#   # tests: a ctest -R regular expression for the tests that must catch it
#   # files: the files the diff changes, space-separated, in the order the diff has them
# A patch applies with `patch -p1 --fuzz=0`: every context line must match, so a patch whose
# code moved fails (the suite's mutations.patchesApply test runs --check) instead of landing
# somewhere else.
#
# The scratch folder (build-mutate/, or VKMORPH_MUTATE_DIR) holds tree/, a snapshot of the tracked
# files as they are in the working tree when the run starts, src/, the copy that is mutated, and
# src/build/, one build of the copy rebuilt incrementally. It lies inside the copy as build/ lies
# inside the repository, so the compiler sees the same relative paths, and a ccache with a
# base_dir serves the unmutated objects the developer's build already made. src/ is made equal
# to tree/ by content, before the first build and again after every mutation: a file whose bytes
# differ is copied with the current time, so the build recompiles it, and an identical one keeps
# its time, so nothing else is rebuilt. A bug left behind by an earlier run, an interrupted one
# or a reverse patch that did not apply cannot stay compiled into the next build: a restored
# file that kept its own, older time would look older than the objects built with the bug.
# The GPU tests run on lavapipe with VKMORPH_REQUIRE_GPU=1, so a missing device fails instead of
# passing by a skip. Not part of the per-commit test command; docs/TESTING.md has its times.
# Prints one line per mutation and a total; exits 1 if any mutation was missed or its patch
# failed to apply or build.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

header() {  # header FIELD PATCH: the value of "# FIELD: ..." in the patch
    sed -n "s/^# $1: //p" "$2" | head -n 1
}

changed_files() {  # changed_files PATCH: the files the diff changes, space-separated, in order
    sed -n 's|^+++ b/\([^[:space:]]*\).*|\1|p' "$1" | paste -sd ' ' -
}

apply() {  # apply DIR PATCH [patch options]: applies PATCH to DIR as a mutation run does
    local dir="$1" file="$2"
    shift 2
    patch -s -p1 --fuzz=0 --no-backup-if-mismatch -r - "$@" -d "$dir" <"$file"
}

if [[ "${1:-}" == --check ]]; then
    build="${2:-}"
    listed=""
    if [[ -n "$build" ]]; then
        # Every test name once (ctest -N is slow to start); each pattern is matched against it.
        listed="$(ctest --test-dir "$build" -N | sed -n 's/^ *Test *#[0-9]*: //p')"
    fi
    bad=0
    count=0
    for patch in "$root"/tests/mutations/*.patch; do
        name="$(basename "$patch" .patch)"
        count=$((count + 1))
        problem=""
        tests="$(header tests "$patch")"
        files="$(header files "$patch")"
        changed="$(changed_files "$patch")"
        if [[ -z "$(header bug "$patch")" || -z "$tests" || -z "$files" ]]; then
            problem="the header needs '# bug:', '# tests:' and '# files:' lines"
        elif [[ "$files" != "$changed" ]]; then
            problem="'# files: $files' but the diff changes: $changed"
        elif ! output="$(apply "$root" "$patch" --dry-run 2>&1)"; then
            problem="does not apply to the working tree: $(echo "$output" | paste -sd ' ' -)"
        elif [[ -n "$build" ]] && ! grep -qE -- "$tests" <<<"$listed"; then
            problem="'# tests: $tests' names no test in $build"
        fi
        if [[ -n "$problem" ]]; then
            echo "vkmorph mutate: $name: $problem" >&2
            bad=1
        else
            echo "vkmorph mutate: $name: applies"
        fi
    done
    echo "vkmorph mutate: $count mutations checked"
    exit "$bad"
fi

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

# Makes src/ hold exactly tree/'s files, by content; prints how many it copied or removed.
sync_src() {
    local file changed=0
    mkdir -p "$scratch/src"
    while IFS= read -r -d '' file; do
        if ! cmp -s "$scratch/tree/$file" "$scratch/src/$file"; then
            mkdir -p "$(dirname "$scratch/src/$file")"
            # No --preserve=timestamps: the copy is newer than every object built before it.
            cp --preserve=mode "$scratch/tree/$file" "$scratch/src/$file"
            changed=$((changed + 1))
        fi
    done < <(cd "$scratch/tree" && find . -type f -print0)
    while IFS= read -r -d '' file; do
        if [[ ! -f "$scratch/tree/$file" ]]; then
            rm -f "$scratch/src/$file"
            changed=$((changed + 1))
        fi
    done < <(cd "$scratch/src" && find . -path ./build -prune -o -type f -print0)
    echo "$changed"
}

echo "vkmorph mutate: snapshot of the tracked files in $scratch/tree"
rm -rf "$scratch/tree"
mkdir -p "$scratch/tree"
(cd "$root" && git ls-files -z | tar --null -T - -cf -) | tar -C "$scratch/tree" -xf -
echo "vkmorph mutate: $(sync_src) files of $scratch/src differed from the snapshot (copied)"
build="$scratch/src/build"
if [[ ! -f "$build/build.ninja" ]]; then
    # Configured as the suite's build/ is (warnings are errors: a planted bug must build cleanly),
    # with ccache where it is installed, so the unmutated objects can come from its cache.
    launcher=()
    if command -v ccache >/dev/null; then
        launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    fi
    cmake -S "$scratch/src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DVKMORPH_WERROR=ON "${launcher[@]}" >"$scratch/configure.log"
fi
echo "vkmorph mutate: building the unmutated tree"
cmake --build "$build" -j"$jobs" >"$scratch/build.log"

rows=()
caught=0
missed=0
broken=0
begin="$SECONDS"
for patch in "${patches[@]}"; do
    name="$(basename "$patch" .patch)"
    tests="$(header tests "$patch")"
    bug="$(header bug "$patch")"
    start="$SECONDS"
    log="$scratch/$name.log"
    result=""
    if ! apply "$scratch/src" "$patch" >"$log" 2>&1; then
        result="PATCH FAILED"
    elif ! cmake --build "$build" -j"$jobs" >>"$log" 2>&1; then
        result="BUILD FAILED"
    elif ctest --test-dir "$build" -R "$tests" -j"$jobs" --timeout 300 >>"$log" 2>&1; then
        result="missed"
    else
        result="caught"
    fi
    # Undo by content, whatever the patch did (a partial apply included).
    restored="$(sync_src)"
    failing="$(grep -c -E '^\s*[0-9]+ - .*\((Failed|Timeout|Subprocess)' "$log" || true)"
    took=$((SECONDS - start))
    case "$result" in
        caught) caught=$((caught + 1)) ;;
        missed) missed=$((missed + 1)) ;;
        *) broken=$((broken + 1)) ;;
    esac
    # A '|' inside a Markdown table cell must be escaped, also within code.
    rows+=("| $name | $bug | \`${tests//|/\\|}\` | $result | $failing | ${took}s |")
    echo "vkmorph mutate: $name: $result ($failing failing tests, ${took}s, $restored files restored)"
done

echo
echo "| mutation | planted bug | tests run | result | failing tests | time |"
echo "|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"
echo
echo "vkmorph mutate: total: ${#patches[@]} mutations, $caught caught, $missed missed," \
    "$broken failed to apply or build ($((SECONDS - begin))s after the first build)"
exit $((caught == ${#patches[@]} ? 0 : 1))
