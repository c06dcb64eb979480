#!/usr/bin/env bash
# Configures (once) and builds build-san/: the whole project, its tests and the libFuzzer
# harnesses, compiled by clang with AddressSanitizer + UndefinedBehaviorSanitizer. One build
# serves both tools/sanitize.sh (runs ctest in it) and tools/fuzz.sh (runs the harnesses).
#
#   bash tools/sanitized_build.sh [TARGET ...]   (no target: everything)
#
# Why these flags:
#   -fsanitize=address,undefined   ASan (with LeakSanitizer at exit) and UBSan everywhere;
#   -fno-sanitize-recover=...      a UBSan report aborts, so it fails the test instead of
#                                  scrolling past;
#   -fsanitize=fuzzer-no-link      coverage for libFuzzer in the libraries the harnesses link;
#                                  the test binaries run with it too, at a small cost;
#   -fno-omit-frame-pointer        whole stacks from ASan's fast unwinder;
#   -O1 -gline-tables-only         what the ASan documentation suggests: fast enough for the GPU
#                                  suite, file:line in every report, and cheap to build (about
#                                  2.5 minutes for everything on two cores).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-san"
# -j2: the CI machine and the developer machine have two cores.
jobs="${VKMORPH_SAN_JOBS:-2}"

for tool in clang clang++; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "vkmorph sanitized build: error: $tool not found" \
            "(Debian packages clang, libclang-rt-14-dev; tools/setup.sh installs them)" >&2
        exit 1
    fi
done

flags="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined"
flags+=" -fno-omit-frame-pointer"
if [[ ! -f "$build/build.ninja" ]]; then
    echo "vkmorph sanitized build: configuring $build (clang, ASan + UBSan, -O1)"
    CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
        -DCMAKE_CXX_FLAGS="$flags" -DVKMORPH_FUZZ=ON
fi
echo "vkmorph sanitized build: building ${*:-everything} in $build with $jobs jobs"
cmake --build "$build" -j"$jobs" ${1:+--target "$@"}
