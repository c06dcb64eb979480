#!/usr/bin/env bash
# Runs the whole test suite, GPU tests on lavapipe and the bad-input corpus included, built with
# ASan + UBSan in build-san/ (tools/sanitized_build.sh builds it; tools/test.sh runs both). Any
# sanitizer report fails its test: UBSan does not recover, ASan aborts on its first error, and
# LeakSanitizer checks every test process at exit. Extra arguments go to ctest (e.g. -L core).
#
# One known leak inside the validation layer, and lavapipe's own, are suppressed by
# tools/lsan.supp (ours are not). A suppression can only match because
# vk::keepLoadedLibrariesForLeakReports() keeps those libraries mapped until exit: once
# vkDestroyInstance has unloaded them, their frames would print as "<unknown module>".
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ ! -f "$root/build-san/build.ninja" ]]; then
    echo "vkmorph sanitize: error: build-san/ is not built (bash tools/sanitized_build.sh)" >&2
    exit 1
fi

# shellcheck source=lavapipe_env.sh
source "$root/tools/lavapipe_env.sh"
vkmorph_pin_lavapipe sanitize

# The defaults, spelled out: leak checking on (also for the vkmorph processes the CLI tests and
# the corpus start), ASan's fast frame-pointer unwinder. The caller's options come last and win.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$root/tools/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
echo "vkmorph sanitize: running ctest in $root/build-san"
# --timeout: a test without a TIMEOUT of its own (the corpus cases, the valgrind test and the
# test groups set theirs) fails after 5 minutes instead of stalling the run.
ctest --test-dir "$root/build-san" --output-on-failure -j2 --timeout 300 "$@"
