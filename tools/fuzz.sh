#!/usr/bin/env bash
# Fuzzes the three loaders (OBJ, scene JSON, glTF/GLB) with libFuzzer + ASan + UBSan:
#   1. builds the harnesses in build-san/ (tools/sanitized_build.sh, shared with tools/sanitize.sh),
#   2. copies the seeds (assets/, tests/corpus/, tests/data/gltf/) into a
#      scratch corpus per harness under build-san/fuzz-corpus/, so the fuzzer's additions never
#      land in the source tree,
#   3. runs each harness for VKMORPH_FUZZ_SECONDS (default 30) and prints its execution count.
# Exits non-zero if any harness finds a crash, leak or timeout; the reproducer stays in
# build-san/fuzz-findings/<harness>/.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-san"
seconds="${VKMORPH_FUZZ_SECONDS:-30}"
if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
    echo "vkmorph fuzz: error: VKMORPH_FUZZ_SECONDS must be a whole number of seconds, not" \
        "'$seconds'" >&2
    exit 2
fi

harnesses=(fuzz_obj fuzz_scene fuzz_gltf)
bash "$root/tools/sanitized_build.sh" "${harnesses[@]}"

# Seeds per harness: globs that match nothing expand to nothing (nullglob), so a missing
# folder is simply skipped.
seeds_for() {
    shopt -s nullglob globstar
    case "$1" in
        fuzz_obj) printf '%s\n' "$root"/assets/*.obj "$root"/tests/corpus/**/*.obj ;;
        fuzz_scene) printf '%s\n' "$root"/assets/*.json "$root"/tests/corpus/**/*.json ;;
        fuzz_gltf)
            printf '%s\n' "$root"/assets/gltf/* "$root"/tests/corpus/**/*.gltf \
                "$root"/tests/corpus/**/*.glb "$root"/tests/corpus/**/*.bin \
                "$root"/tests/data/gltf/**/*.gltf "$root"/tests/data/gltf/**/*.glb
            ;;
    esac
}

# Seeds too big to commit: the corpus's generator scripts (tests/corpus/**/NAME.EXT.sh, see
# run_case.sh's {gen:...}) write them, e.g. the OBJ with a line over 1 MiB for fuzz_obj.
generators_for() {
    shopt -s nullglob globstar
    case "$1" in
        fuzz_obj) printf '%s\n' "$root"/tests/corpus/**/*.obj.sh ;;
        fuzz_scene) printf '%s\n' "$root"/tests/corpus/**/*.json.sh ;;
        fuzz_gltf) printf '%s\n' "$root"/tests/corpus/**/*.gltf.sh "$root"/tests/corpus/**/*.glb.sh ;;
    esac
}

# Inputs up to this many bytes: room for the generated seeds (the deep-nesting glTF is about
# 200 KB) and fuzz_gltf's own file limit. libFuzzer's default is the largest seed's size, which
# would stop mutations from growing past it.
max_len=$((1 << 20))

# ASan's leak check stays on (the default); UBSan reports abort, so libFuzzer saves the input.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

failed=()
summary=()
for harness in "${harnesses[@]}"; do
    corpus="$build/fuzz-corpus/$harness"
    findings="$build/fuzz-findings/$harness"
    log="$build/fuzz-logs/$harness.log"
    rm -rf "$corpus"
    mkdir -p "$corpus" "$findings" "$(dirname "$log")"
    count=0
    while IFS= read -r seed; do
        if [[ -f "$seed" ]]; then
            # Flattened names, so same-named seeds from different folders do not overwrite.
            cp "$seed" "$corpus/seed-$count-$(basename "$seed")"
            count=$((count + 1))
        fi
    done < <(seeds_for "$harness")
    while IFS= read -r generator; do
        if [[ -f "$generator" ]]; then
            bash "$generator" "$corpus/gen-$count-$(basename "${generator%.sh}")"
            count=$((count + 1))
        fi
    done < <(generators_for "$harness")
    echo "vkmorph fuzz: $harness: $count seeds, ${seconds}s"
    status=0
    # The corpus directory is where the fuzzer writes its new inputs; artifact_prefix is where
    # it writes a crashing/leaking/slow input.
    "$build/fuzz/$harness" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 \
        -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" >"$log" 2>&1 || status=$?
    runs="$(grep -Eo 'Done [0-9]+ runs' "$log" | tail -n 1 | grep -Eo '[0-9]+' || true)"
    if ((status != 0)); then
        failed+=("$harness")
        summary+=("$harness: FAILED (exit $status) after ${runs:-?} runs")
        echo "vkmorph fuzz: $harness: FAILED (exit $status); log: $log" >&2
        tail -n 40 "$log" >&2
        for artifact in "$findings"/*; do
            [[ -f "$artifact" ]] || continue
            echo "vkmorph fuzz: reproducer saved: $artifact" >&2
            echo "vkmorph fuzz:   replay: $build/fuzz/$harness $artifact" >&2
            echo "vkmorph fuzz:   once fixed, keep it as a regression input:" \
                "cp $artifact $root/tests/corpus/<area>/<name>" >&2
        done
    else
        summary+=("$harness: ok, ${runs:-?} runs in ${seconds}s")
    fi
done

for line in "${summary[@]}"; do
    echo "vkmorph fuzz: $line"
done
if ((${#failed[@]} > 0)); then
    echo "vkmorph fuzz: error: findings in ${failed[*]}" >&2
    exit 1
fi
echo "vkmorph fuzz: no findings"
