#!/usr/bin/env bash
# Runs the whole test suite, GPU tests on lavapipe and the bad-input corpus included, built with
# ASan + UBSan (tools/sanitized_build.sh, in build-san/). Any sanitizer report fails its test:
# UBSan does not recover, ASan aborts on its first error, and LeakSanitizer checks every test
# process at exit. Extra arguments go to ctest (e.g. -L core).
#
# One known leak inside the validation layer is suppressed by tools/lsan.supp (ours are not; the
# driver and the loader need no suppression). A suppression can only match because
# vk::keepLoadedLibrariesForLeakReports() keeps those libraries mapped until exit: once
# vkDestroyInstance has unloaded them, their frames would print as "<unknown module>".
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/sanitized_build.sh"

# shellcheck source=lavapipe_env.sh
source "$root/tools/lavapipe_env.sh"
vkmorph_pin_lavapipe sanitize

# The defaults, spelled out: leak checking on (also for the vkmorph processes the CLI tests and
# the corpus start), ASan's fast frame-pointer unwinder. The caller's options come last and win.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$root/tools/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
echo "vkmorph sanitize: running ctest in $root/build-san"
# --timeout: a hang (the soak test takes about 30 s here, the rest far less) fails instead of stalling.
# Left out here, and run in stage 1 (plain ctest) instead: the tests whose cost is repetition of
# code that the rest of this stage already runs under the sanitizers. The command x input x option
# matrix and the README examples re-run whole renders to check CLI wiring (each option once more);
# the 10,000-frame soak, the 144 MB delta-store test and the 2 M-vertex sparse face rig check
# sizes and memory growth, not new code (and ASan's shadow memory would swamp the rig's peak);
# bench's file and device-limit runs repeat its smoke run's code over more configurations, and
# the sample goldens re-render through the loader and renderer code the glTF GPU tests already
# run here. In an older -j1 run on this 2-core machine these were about 40 % of the stage's
# test time.
repeats='CliMatrixTest\.|CliReadmeTest\.|SoakTest\.|DeltaStorageTest\.deltasBeyond128MiB'
repeats+='|CliGltfTest\.sparseTargetsOnABigMesh|CliGltfTest\.renderedSamplesMatchGoldens'
repeats+='|CliBenchTest\.benchFileMeasures|CliBenchTest\.configurationBeyondTheDevice'
ctest --test-dir "$root/build-san" --output-on-failure -j2 --timeout 300 -E "$repeats" "$@"
