#!/usr/bin/env bash
# Runs the whole vkmorph test suite (the README's second command; .ci/run calls it). First
# tools/setup.sh installs what is missing and builds build/, then three stages run:
#   1. ctest: the suite on build/, GPU tests on lavapipe (Mesa's CPU Vulkan driver: the golden
#      images are lavapipe renders) with the validation layer on,
#   2. sanitize: the same suite built with ASan + UBSan in build-san/ (tools/sanitize.sh),
#   3. fuzz: libFuzzer on the OBJ, scene and glTF/GLB loaders, VKMORPH_FUZZ_SECONDS each
#      (default 30; tools/fuzz.sh).
# With CI set, a missing Vulkan device fails the GPU tests instead of skipping them.
# Extra arguments go to both ctest runs (e.g. -L core, -R Morph). VKMORPH_QUICK=1 runs stage 1
# only, for a quick check while editing; CI never sets it.
# Every stage runs even when an earlier one failed, so one run reports everything; the summary
# names each stage's result and time, and the exit status is non-zero if any stage failed.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Warnings are errors in the suite's build (VKMORPH_WERROR), so a warning cannot land unseen.
VKMORPH_WERROR=ON bash "$root/tools/setup.sh"

# shellcheck source=lavapipe_env.sh
source "$root/tools/lavapipe_env.sh"
vkmorph_pin_lavapipe test

if [[ "${VKMORPH_QUICK:-}" == 1 ]]; then
    echo "vkmorph test: VKMORPH_QUICK=1: plain ctest only (no sanitizer or fuzz stage)"
    exec ctest --test-dir "$root/build" --output-on-failure -j2 --timeout 300 "$@"
fi

summary=()
failed=0
run_stage() {
    local name="$1" start status=0
    shift
    start="$SECONDS"
    echo "vkmorph test: stage $name"
    "$@" || status=$?
    local took=$((SECONDS - start))
    if ((status == 0)); then
        summary+=("$name: ok (${took}s)")
    else
        summary+=("$name: FAILED with exit $status (${took}s)")
        failed=1
    fi
}
# --timeout: a hung test fails after 5 minutes instead of stalling the run (the slowest, the
# 10,000-frame soak, takes about 30 s).
run_stage ctest ctest --test-dir "$root/build" --output-on-failure -j2 --timeout 300 "$@"
run_stage sanitize bash "$root/tools/sanitize.sh" "$@"
run_stage fuzz bash "$root/tools/fuzz.sh"
for line in "${summary[@]}"; do
    echo "vkmorph test: $line"
done
exit "$failed"
