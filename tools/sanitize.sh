#!/usr/bin/env bash
# Builds the whole project and its test suite with ASan + UBSan (gcc) in build-asan/ and runs
# ctest there, on lavapipe as tools/test.sh does. Any sanitizer report fails the run: UBSan does
# not recover, ASan aborts on its first error, and LeakSanitizer runs at each test's exit.
# Leaks inside the Vulkan driver, loader and validation layer are suppressed (tools/lsan.supp);
# ours are not. Extra arguments go to ctest (e.g. -L core).
#
# Known issue (open): with fast_unwind_on_malloc=0 (needed so the driver's leak stacks match the
# suppressions), some GPU tests hang in vkWaitForFences inside lavapipe with all its threads
# idle. ctest's --timeout below turns such a hang into a failure instead of a stuck run; the
# core, io and CLI usage tests are clean (no ASan, UBSan or LSan report).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-asan"
# -j2: the builders share two cores with other work; more jobs would only thrash.
jobs="${VKMORPH_ASAN_JOBS:-2}"

# Frame pointers keep the reports' stacks whole; no recovery, so a UBSan report fails the test.
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
if [[ ! -f "$build/build.ninja" ]]; then
    echo "vkmorph sanitize: configuring $build (gcc, ASan + UBSan, RelWithDebInfo)"
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_FLAGS="$flags"
fi
echo "vkmorph sanitize: building $build with $jobs jobs"
cmake --build "$build" -j"$jobs"

lavapipe="$(bash "$root/tools/find_lavapipe.sh" || true)"
if [[ -z "$lavapipe" ]]; then
    echo "vkmorph sanitize: error: lavapipe not found (/usr/share/vulkan/icd.d/lvp_icd.*.json)" >&2
    exit 1
fi
export VK_DRIVER_FILES="$lavapipe"
export VK_ICD_FILENAMES="$lavapipe"  # the same, for Vulkan loaders older than 1.3.207
# Pin lavapipe alone: drivers added on top of it would change which device the tests pick.
unset VK_ADD_DRIVER_FILES
if [[ -n "${CI:-}" ]]; then
    export VKMORPH_REQUIRE_GPU=1
fi

# fast_unwind_on_malloc=0: the driver and LLVM have no frame pointers, so the fast unwinder cuts
# allocation stacks short of the driver's frames and tools/lsan.supp could not match them.
export ASAN_OPTIONS="detect_leaks=1:fast_unwind_on_malloc=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
supp="$root/tools/lsan.supp"
export LSAN_OPTIONS="suppressions=$supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
echo "vkmorph sanitize: running ctest on lavapipe ($lavapipe)"
# The corpus.* cases run vkmorph under `ulimit -v 4194304` (tests/corpus/run_case.sh), and ASan
# needs terabytes of address space for its shadow memory, so under ASan they abort before main
# (exit 134). They run in the plain suite; here they are left out until run_case.sh allows it.
ctest --timeout 300 --test-dir "$build" --output-on-failure -j2 -E '^corpus\.' "$@"
