#!/usr/bin/env bash
# Renders the bundled default animation: installs what is missing and builds (tools/setup.sh),
# then renders 24 ping-pong frames of the neutral blob morphing into the cube, star and twist
# targets, plus a contact sheet, into out/default/ under the repository root.
# Extra arguments are passed on to `vkmorph render` (e.g. --size 1024x1024, --path compute);
# relative paths in them are taken from the current directory. Giving --out replaces out/default,
# --frames replaces 24, and --weights W1,W2,W3 renders one still image instead of the animation.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/setup.sh"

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
# each option once); --weights (a still image) replaces --frames.
out="$root/out/default"
out_given=0
frames_given=0
still=0
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
    case "${args[i]}" in
    --out) if ((i + 1 < ${#args[@]})); then out="${args[i + 1]}"; out_given=1; fi ;;
    --out=*) out="${args[i]#--out=}"; out_given=1 ;;
    --frames | --frames=*) frames_given=1 ;;
    --weights | --weights=*) frames_given=1; still=1 ;;
    esac
done
defaults=()
if ((frames_given == 0)); then
    defaults+=(--frames 24)
fi
if ((out_given == 0)); then
    defaults+=(--out "$out")
fi

echo "vkmorph demo: rendering the default morph targets into $out"
"$vkmorph" render "$root/assets/blob_neutral.obj" \
    --target "$root/assets/blob_cube.obj" \
    --target "$root/assets/blob_star.obj" \
    --target "$root/assets/blob_twist.obj" \
    --ping-pong "${defaults[@]}" "$@"

echo "vkmorph demo: done"
if ((still)); then
    echo "vkmorph demo:   image:         $out"
else
    echo "vkmorph demo:   frames:        $out/frame_NNNN.png"
    echo "vkmorph demo:   contact sheet: $out/contact_sheet.png"
fi
