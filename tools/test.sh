#!/usr/bin/env bash
# Runs the whole vkmorph test suite: installs what is missing and builds (tools/setup.sh), then
# runs ctest on build/. Extra arguments are passed on to ctest (e.g. -L core, -R Morph, -V).
# The golden images are lavapipe renders, so the suite always runs on lavapipe (Mesa's CPU Vulkan
# driver). With CI set, a missing Vulkan device fails the GPU tests instead of skipping them.
# The exit status is ctest's.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/setup.sh"

lavapipe="$(bash "$root/tools/find_lavapipe.sh" || true)"
if [[ -z "$lavapipe" ]]; then
    echo "vkmorph test: error: lavapipe not found (/usr/share/vulkan/icd.d/lvp_icd.*.json);" \
        "it comes with the Debian package mesa-vulkan-drivers" >&2
    exit 1
fi
export VK_DRIVER_FILES="$lavapipe"
export VK_ICD_FILENAMES="$lavapipe"  # the same, for Vulkan loaders older than 1.3.207
# Pin lavapipe alone: drivers added on top of it would change which device the tests pick.
unset VK_ADD_DRIVER_FILES
echo "vkmorph test: Vulkan driver pinned to lavapipe ($lavapipe)"

if [[ -n "${CI:-}" ]]; then
    export VKMORPH_REQUIRE_GPU=1
    echo "vkmorph test: CI is set, so VKMORPH_REQUIRE_GPU=1 (a missing device fails GPU tests)"
fi

echo "vkmorph test: running ctest"
exec ctest --test-dir "$root/build" --output-on-failure -j2 "$@"
