#!/usr/bin/env bash
# Runs the whole vkmorph test suite (the README's second command; .ci/run calls it):
#   build     tools/setup.sh installs what is missing and builds vkmorph in build/ (gcc, the
#             build tools/demo.sh makes, so after the demo only gpu_allocation_tests is left to
#             build: the one test that cannot run under ASan); then
#             tools/sanitized_build.sh builds everything, tests and fuzzers included, in
#             build-san/ (clang, ASan + UBSan).
#   ctest     every test once, in build-san/ (tools/sanitize.sh): unit, GPU (on lavapipe, with the
#             validation layer), CLI, the bad-input corpus, the goldens and the bench. Three run
#             the unsanitized build/ (tests/CMakeLists.txt, VKMORPH_PLAIN_BUILD): memcheck,
#             the host-memory peak, and the frame-allocation count.
#   fuzz      libFuzzer on the OBJ, scene and glTF/GLB loaders, VKMORPH_FUZZ_SECONDS each
#             (default 30; tools/fuzz.sh).
# With CI set (or VKMORPH_REQUIRE_GPU=1), a missing Vulkan device fails the GPU tests instead of
# skipping them. Extra arguments go to ctest (e.g. -L core, -R Golden).
# VKMORPH_QUICK=1 instead builds all of build/ and runs ctest there, without sanitizers or
# fuzzing: the quick check while editing. CI never sets it.
# Every stage runs even when an earlier one failed, so one run reports everything; the summary
# gives each build's and stage's result and time, and the exit status is non-zero if any failed.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
start_all="$SECONDS"

summary=()
failed=0
run_stage() {
    local name="$1" start status=0
    shift
    start="$SECONDS"
    echo "vkmorph test: $name"
    "$@" || status=$?
    local took=$((SECONDS - start))
    if ((status == 0)); then
        summary+=("$name: ok (${took} s)")
    else
        summary+=("$name: FAILED with exit $status (${took} s)")
        failed=1
    fi
    return "$status"
}
print_summary() {
    local line
    for line in "${summary[@]}"; do
        echo "vkmorph test: $line"
    done
    echo "vkmorph test: total $((SECONDS - start_all)) s"
}

if [[ "${VKMORPH_QUICK:-}" == 1 ]]; then
    echo "vkmorph test: VKMORPH_QUICK=1: build/ and its ctest only (no sanitizers, no fuzzing)"
    run_stage "build (build/, everything)" bash "$root/tools/setup.sh" || {
        print_summary
        exit 1
    }
    # shellcheck source=lavapipe_env.sh
    source "$root/tools/lavapipe_env.sh"
    vkmorph_pin_lavapipe test
    run_stage ctest ctest --test-dir "$root/build" --output-on-failure -j2 --timeout 300 "$@" || true
    print_summary
    exit "$failed"
fi

# A failed build stops the run: the stages after it would only fail for the same reason.
# build/: the demo's vkmorph, and the one test executable that cannot be sanitized.
if ! run_stage "build (build/: vkmorph, gpu_allocation_tests)" bash "$root/tools/setup.sh" vkmorph gpu_allocation_tests ||
    ! run_stage "build (build-san/, everything)" bash "$root/tools/sanitized_build.sh"; then
    print_summary
    exit 1
fi
run_stage ctest bash "$root/tools/sanitize.sh" "$@" || true
run_stage fuzz bash "$root/tools/fuzz.sh" || true
print_summary
exit "$failed"
