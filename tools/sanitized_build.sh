#!/usr/bin/env bash
# Configures and builds build-san/: the whole project, its tests and the libFuzzer
# harnesses, compiled by clang with AddressSanitizer + UndefinedBehaviorSanitizer. One build
# serves both tools/sanitize.sh (runs ctest in it) and tools/fuzz.sh (runs the harnesses).
#
#   bash tools/sanitized_build.sh [TARGET ...]   (no target: everything)
#
# Why these flags:
#   -fsanitize=address,undefined   ASan (with LeakSanitizer at exit) and UBSan everywhere;
#   -fno-sanitize-recover=...      a UBSan report aborts, so it fails the test instead of
#                                  scrolling past;
#   -fno-omit-frame-pointer        whole stacks from ASan's fast unwinder;
#   -O1 -gline-tables-only         what the ASan documentation suggests: fast enough for the GPU
#                                  suite, file:line in every report, and cheap to build;
#   tests at -O0                   (VKMORPH_TEST_COMPILE_OPTIONS) the test sources only: they are
#                                  assertions, and unoptimized they compile in half the time;
#   fuzzer-no-link                 libFuzzer's coverage, on the loaders only (fuzz/CMakeLists.txt).
# VKMORPH_PLAIN_BUILD names the unsanitized build/ (tools/test.sh builds vkmorph and
# gpu_allocation_tests there) for the three tests that cannot run sanitized: valgrind's memcheck,
# the host-memory peak a user sees, and the frame-allocation count (tests/CMakeLists.txt).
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

flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# Configured every time (a no-op when nothing changed), so a build-san/ configured with other
# flags by an older checkout takes these.
echo "vkmorph sanitized build: configuring $build (clang, ASan + UBSan, -O1, tests -O0)"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -Wno-dev \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
    -DCMAKE_CXX_FLAGS="$flags" -DVKMORPH_FUZZ=ON -DVKMORPH_WERROR=ON \
    -DVKMORPH_TEST_COMPILE_OPTIONS=-O0 -DVKMORPH_PLAIN_BUILD="$root/build" >/dev/null
echo "vkmorph sanitized build: building ${*:-everything} in $build with $jobs jobs"
cmake --build "$build" -j"$jobs" ${1:+--target "$@"}
