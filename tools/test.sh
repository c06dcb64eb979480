#!/usr/bin/env bash
# Runs the whole vkmorph test suite: installs what is missing and builds (tools/setup.sh), then
# runs ctest on build/. Extra arguments are passed on to ctest (e.g. -L core, -R Morph, -V).
# The golden images are lavapipe renders, so the suite always runs on lavapipe (Mesa's CPU Vulkan
# driver). With CI set, a missing Vulkan device fails the GPU tests instead of skipping them.
# With VKMORPH_FULL=1, a passing ctest run is followed by the sanitizer suite
# (tools/sanitize.sh) and the fuzzers (tools/fuzz.sh, VKMORPH_FUZZ_SECONDS each, default 30).
# CI does not run them yet: the ASan build's GPU tests can hang inside lavapipe (see
# tools/sanitize.sh), and a stage that can hang has no place in CI until that is understood.
# The exit status is non-zero if any stage fails.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/setup.sh"

lavapipe="$(bash "$root/tools/find_lavapipe.sh" || true)"
if [[ -z "$lavapipe" ]]; then
    echo "vkmorph test: error: lavapipe not found (/usr/share/vulkan/icd.d/lvp_icd.*.json);" \
        "it comes with the Debian package mesa-vulkan-drivers" >&2
    exit 1
fi
export VK_DRIVER_FILES="$lavapipe"
export VK_ICD_FILENAMES="$lavapipe"  # the same, for Vulkan loaders older than 1.3.207
# Pin lavapipe alone: drivers added on top of it would change which device the tests pick.
unset VK_ADD_DRIVER_FILES
echo "vkmorph test: Vulkan driver pinned to lavapipe ($lavapipe)"

if [[ -n "${CI:-}" ]]; then
    export VKMORPH_REQUIRE_GPU=1
    echo "vkmorph test: CI is set, so VKMORPH_REQUIRE_GPU=1 (a missing device fails GPU tests)"
fi

echo "vkmorph test: running ctest"
if [[ "${VKMORPH_FULL:-}" != 1 ]]; then
    exec ctest --test-dir "$root/build" --output-on-failure -j2 "$@"
fi

# Full run: every stage runs once the plain suite passes, so one run reports all findings;
# the summary names each stage's result and time.
summary=()
failed=0
run_stage() {
    local name="$1" start status=0
    shift
    start="$SECONDS"
    "$@" || status=$?
    local took=$((SECONDS - start))
    if ((status == 0)); then
        summary+=("$name: ok (${took}s)")
    else
        summary+=("$name: FAILED with exit $status (${took}s)")
        failed=1
    fi
    return "$status"
}
print_summary() {
    local line
    for line in "${summary[@]}"; do
        echo "vkmorph test: $line"
    done
}
if ! run_stage ctest ctest --test-dir "$root/build" --output-on-failure -j2 "$@"; then
    # The slower stages only matter once the plain suite passes.
    print_summary
    exit 1
fi
export VKMORPH_FUZZ_SECONDS="${VKMORPH_FUZZ_SECONDS:-30}"
run_stage sanitize bash "$root/tools/sanitize.sh" || true
run_stage fuzz bash "$root/tools/fuzz.sh" || true
print_summary
exit "$failed"
