#!/usr/bin/env bash
# Runs a short render of the bundled scene under valgrind's memcheck, with the validation layer
# on, and fails on any memcheck error: an invalid read or write, a use of uninitialised memory,
# or a leak (definite or indirect) that tools/valgrind.supp does not name.
#
#   run_valgrind.sh VALGRIND VKMORPH_BINARY SOURCE_DIR OUTDIR
#
# Exits 77 (ctest's skip) when there is no Vulkan device, unless VKMORPH_REQUIRE_GPU=1 (CI),
# where a missing device is a failure, as for every other GPU test.
set -u

if [ "$#" -ne 4 ]; then
    echo "usage: run_valgrind.sh VALGRIND VKMORPH_BINARY SOURCE_DIR OUTDIR" >&2
    exit 1
fi
valgrind=$1
binary=$2
source_dir=$3
outdir=$4

if [ ! -x "$binary" ]; then
    # A sanitized build runs the unsanitized build/vkmorph here, which tools/test.sh builds first.
    echo "FAIL: $binary is not built (bash tools/setup.sh vkmorph builds it)"
    exit 1
fi
if ! "$binary" --list-gpus >/dev/null 2>&1; then
    if [ "${VKMORPH_REQUIRE_GPU:-}" = 1 ]; then
        echo "FAIL: no Vulkan device, and VKMORPH_REQUIRE_GPU=1"
        "$binary" --list-gpus
        exit 1
    fi
    echo "SKIP: no Vulkan device (vkmorph --list-gpus fails)"
    exit 77
fi

rm -rf "$outdir"
mkdir -p "$outdir"
log="$outdir/memcheck.log"
# --keep-debuginfo: the loader unloads the driver and the layer before exit, and without it
# their frames in a leak report would lose their library names, which the suppressions match.
# Possibly-lost blocks are not errors: LLVM's JIT keeps interior pointers into its allocations.
status=0
"$valgrind" --tool=memcheck --error-exitcode=99 --leak-check=full --keep-debuginfo=yes \
    --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect \
    --num-callers=40 --suppressions="$source_dir/tools/valgrind.supp" --log-file="$log" \
    "$binary" --validation render "$source_dir/assets/default.json" --frames 3 --size 32x32 \
    --out "$outdir/frames" || status=$?
grep -E "ERROR SUMMARY|definitely lost|indirectly lost|suppressed:" "$log"
if [ "$status" -ne 0 ]; then
    echo "FAIL: vkmorph under memcheck exited $status; the whole report is in $log:"
    cat "$log"
    exit 1
fi
for frame in 0000 0001 0002; do
    if [ ! -f "$outdir/frames/frame_$frame.png" ]; then
        echo "FAIL: $outdir/frames/frame_$frame.png was not written"
        exit 1
    fi
done
echo "ok: memcheck found no errors and no leaks"
