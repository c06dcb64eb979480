#!/usr/bin/env bash
# Renders the bundled default animation: installs what is missing and builds (tools/setup.sh),
# then renders the scene assets/default.json (144 frames), a contact sheet and the timing plan
# (CSV and plot) into out/default/ under the repository root.
# Extra arguments are passed on to `vkmorph render` (e.g. --size 1024x1024, --path compute);
# relative paths in them are taken from the current directory. Giving --out replaces out/default,
# --frames replaces 144, and --time T (with --out FILE.png) renders one still instead. Into its
# own out/default it passes --overwrite, so a run replaces the frames of the last one.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Only the binary the demo runs; the test command (tools/test.sh) builds the test targets.
bash "$root/tools/setup.sh" vkmorph

vkmorph="$root/build/vkmorph"

# With no driver chosen by the caller, use the loader's default search; if that finds no device
# and lavapipe (Mesa's CPU Vulkan driver) is installed, pin it.
if [[ -z "${VK_DRIVER_FILES:-}" && -z "${VK_ICD_FILENAMES:-}" ]]; then
    if ! "$vkmorph" --list-gpus >/dev/null 2>&1; then
        lavapipe="$(bash "$root/tools/find_lavapipe.sh" || true)"
        if [[ -n "$lavapipe" ]]; then
            echo "vkmorph demo: no Vulkan device found by the default search; using lavapipe" \
                "($lavapipe)"
            export VK_DRIVER_FILES="$lavapipe"
        fi
    fi
fi
if ! gpus="$("$vkmorph" --list-gpus 2>&1)"; then
    echo "$gpus" >&2
    echo "vkmorph demo: error: no usable Vulkan device (is mesa-vulkan-drivers installed?)" >&2
    exit 1
fi
echo "vkmorph demo: Vulkan devices:"
echo "$gpus"

# Defaults for --frames and --out, each left out when the extra arguments give it (the CLI takes
# each option once); --time (a still image) replaces --frames.
out="$root/out/default"
out_given=0
frames_given=0
overwrite_given=0
still=0
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
    case "${args[i]}" in
    --out) if ((i + 1 < ${#args[@]})); then out="${args[i + 1]}"; out_given=1; fi ;;
    --out=*) out="${args[i]#--out=}"; out_given=1 ;;
    --frames | --frames=*) frames_given=1 ;;
    --time | --time=*) frames_given=1; still=1 ;;
    --overwrite) overwrite_given=1 ;;
    esac
done
defaults=()
if ((frames_given == 0)); then
    defaults+=(--frames 144)  # the scene's 6 s at its 24 frames per second
fi
if ((out_given == 0)); then
    defaults+=(--out "$out")
    # out/default is the demo's own folder: a second run replaces the frames of the first.
    if ((still == 0 && overwrite_given == 0)); then
        defaults+=(--overwrite)
    fi
fi

# The bundled default animation is a scene (assets/default.json): the blob morphs through the
# cube, star and twist poses while it travels a closed constant-speed path, easing in and out,
# and loops seamlessly.
echo "vkmorph demo: rendering the default animation (assets/default.json) into $out"
"$vkmorph" render "$root/assets/default.json" "${defaults[@]}" "$@"
if ((still == 0)); then
    "$vkmorph" plan "$root/assets/default.json" --frames 144 --plot "$out/plan.png" \
        >"$out/plan.csv"
fi

echo "vkmorph demo: done"
if ((still)); then
    echo "vkmorph demo:   image:         $out"
else
    echo "vkmorph demo:   frames:        $out/frame_NNNN.png"
    echo "vkmorph demo:   contact sheet: $out/contact_sheet.png"
    echo "vkmorph demo:   timing plan:   $out/plan.csv and $out/plan.png"
fi
