#!/usr/bin/env bash
# tools/gpu_check.sh [OUT_DIR]: the checks to run by hand on a machine with a discrete GPU
# (Debian or Ubuntu with an NVIDIA or AMD Vulkan driver). Nothing in CI runs it and nothing
# requires it to pass; it collects what the GPU does into OUT_DIR (default out/gpu_check/):
#   1. tools/setup.sh: the packages, the configuration and the build of everything,
#   2. the Vulkan devices (gpus.txt) and the one the runs use: vkmorph's own choice (a discrete
#      GPU before an integrated one before a CPU driver), or VKMORPH_GPU=N (--gpu N),
#   3. the bench sweep: bench.json, bench.csv, bench.png and the printed table bench.txt
#      (VKMORPH_BENCH_ARGS replaces the sweep's options),
#   4. the render loop beside the bench on a generated 10^6-vertex, 8-target file
#      (docs/PERFORMANCE.md, "The render loop"): loop.txt, with the bench's table loop_bench.txt,
#   5. the golden tests with VKMORPH_GOLDEN_ANY_DEVICE=1 (goldens.txt, and the frames and
#      difference images that differ under golden_diffs/). The goldens are lavapipe renders:
#      another driver's rasterization differs by a few pixels, so these are reported, not
#      failures of this script.
# Unlike tools/test.sh it does not pin lavapipe: the Vulkan loader offers every installed driver.
# On a machine without a GPU it runs on lavapipe, says so, and measures smaller sizes.
# Exit status: non-zero only when the set-up, the build, the bench or the loop check fails.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/gpu_check}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
say() { echo "vkmorph gpu_check: $*"; }

# -- 1. set-up and build -----------------------------------------------------------------------
bash "$root/tools/setup.sh"
vkmorph="$root/build/vkmorph"

# -- 2. devices ----------------------------------------------------------------------------------
for variable in VK_DRIVER_FILES VK_ICD_FILENAMES VK_ADD_DRIVER_FILES; do
    if [[ -n "${!variable:-}" ]]; then
        say "note: $variable=${!variable} limits the drivers the loader offers"
    fi
done
"$vkmorph" --list-gpus | tee "$out/gpus.txt"
# Lines read "N: NAME (TYPE, Vulkan X, driver 0x.., vendor 0x...., device 0x....)".
chosen=""
if [[ -n "${VKMORPH_GPU:-}" ]]; then
    chosen="$(grep -E "^${VKMORPH_GPU}: " "$out/gpus.txt" || true)"
    if [[ -z "$chosen" ]]; then
        say "error: VKMORPH_GPU=$VKMORPH_GPU is not a device of --list-gpus (see $out/gpus.txt)" >&2
        exit 2
    fi
else
    for type in discrete integrated virtual cpu other; do
        chosen="$(grep -E "^[0-9]+: .* \(${type}, " "$out/gpus.txt" | head -n 1 || true)"
        [[ -n "$chosen" ]] && break
    done
fi
index="${chosen%%:*}"
name="${chosen#*: }"
name="${name% (*}"
type="$(sed -E 's/^[0-9]+: .* \(([a-z]+), Vulkan .*/\1/' <<<"$chosen")"
gpu=(--gpu "$index")
say "the runs use device $index: $name ($type)" | tee "$out/device.txt"
cpu_driver=0
if [[ "$type" == cpu ]]; then
    cpu_driver=1
    say "the device is a CPU driver ($name), not a GPU: every number below is the CPU's," \
        "and the sizes are cut down to finish in minutes" | tee -a "$out/device.txt"
fi

# -- 3. the bench sweep --------------------------------------------------------------------------
if [[ -n "${VKMORPH_BENCH_ARGS:-}" ]]; then
    read -r -a sweep <<<"$VKMORPH_BENCH_ARGS"
elif ((cpu_driver)); then
    sweep=(--vertices "1e4,1e5" --targets "1,8" --repeat 5)
else
    sweep=()  # the default sweep: N = 10^4 .. 4 10^6, K = 1, 8, 64, every path
fi
say "bench ${sweep[*]}"
"$vkmorph" "${gpu[@]}" bench "${sweep[@]}" --quiet --json "$out/bench.json" \
    --csv "$out/bench.csv" --plot "$out/bench.png" | tee "$out/bench.txt"

# -- 4. the render loop beside the bench ---------------------------------------------------------
# Per frame, `render --frames 22` minus `--frames 2`, against the bench's wall time per frame on
# the same file; both at 64x64 without MSAA.
vertices=1000000
((cpu_driver)) && vertices=100000
sheet="$out/sheet.glb"
"$root/build/vkmorph_make_morph_sheet" "$sheet" --vertices "$vertices" --targets 8
{
    echo "render --frames 22 minus --frames 2, per frame, beside bench FILE --frames 20 --repeat 20"
    echo "(N = $vertices, K = 8, 64x64, --no-msaa; device $index: $name)"
    "$vkmorph" "${gpu[@]}" bench "$sheet" --frames 20 --repeat 20 --paths cpu,vertex,compute \
        --size 64x64 --quiet >"$out/loop_bench.txt"
    for path in cpu vertex compute; do
        nanoseconds=()
        for frames in 2 22; do
            rm -rf "$out/loop_frames"
            start=$(date +%s%N)
            "$vkmorph" "${gpu[@]}" render "$sheet" --frames "$frames" --size 64x64 --no-msaa \
                --path "$path" --out "$out/loop_frames" --quiet
            nanoseconds+=("$(($(date +%s%N) - start))")
        done
        # The bench table's wall_ms column, found by its header.
        bench_ms="$(awk -v path="$path" '$1 == "path" { for (i = 1; i <= NF; ++i) if ($i == "wall_ms") c = i }
            c && $1 == path { print $c; exit }' "$out/loop_bench.txt")"
        awk -v path="$path" -v ns="$(((nanoseconds[1] - nanoseconds[0]) / 20))" -v bench="$bench_ms" \
            'BEGIN { printf "%-8s render %.1f ms per frame, bench wall %s ms\n", path, ns / 1e6, bench }'
    done
    rm -rf "$out/loop_frames" "$sheet"
} | tee "$out/loop.txt"

# -- 5. the golden tests -------------------------------------------------------------------------
# They open the device as vkmorph does (the best-ranked one; VKMORPH_GPU does not reach them),
# with the validation layer, and fail on a missing device instead of skipping.
golden_status=0
VKMORPH_GOLDEN_ANY_DEVICE=1 VKMORPH_REQUIRE_GPU=1 ctest --test-dir "$root/build" \
    -R 'Golden|upAxisTurnsAModelOfThatConventionUpright' --output-on-failure \
    >"$out/goldens.txt" 2>&1 || golden_status=$?
rm -rf "$out/golden_diffs"
if [[ -d "$root/build/test-output/golden" ]]; then
    cp -r "$root/build/test-output/golden" "$out/golden_diffs"
fi
grep -E '^golden |tests passed|tests failed' "$out/goldens.txt" | sort -u || true
if ((golden_status != 0)); then
    say "goldens: some differ from lavapipe's pictures (reported above and in" \
        "$out/goldens.txt, images in $out/golden_diffs/); expected on another driver"
else
    say "goldens: every one within tolerance of lavapipe's pictures"
fi
say "results in $out"
