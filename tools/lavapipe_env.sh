# Sourced by tools/test.sh and tools/sanitize.sh: vkmorph_pin_lavapipe NAME pins the Vulkan
# loader to lavapipe (Mesa's CPU driver) alone, because the golden images are lavapipe renders
# and another driver would change which device the tests pick. With CI set it also sets
# VKMORPH_REQUIRE_GPU=1 (.ci/run sets it itself), so a missing Vulkan device fails the GPU tests
# instead of skipping them.
# NAME prefixes the messages. Returns 1 (after one line on stderr) if lavapipe is not installed.
vkmorph_pin_lavapipe() {
    local name="$1" here lavapipe
    here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
    lavapipe="$(bash "$here/find_lavapipe.sh" || true)"
    if [[ -z "$lavapipe" ]]; then
        echo "vkmorph $name: error: lavapipe not found (/usr/share/vulkan/icd.d/lvp_icd.*.json);" \
            "it comes with the Debian package mesa-vulkan-drivers" >&2
        return 1
    fi
    export VK_DRIVER_FILES="$lavapipe"
    export VK_ICD_FILENAMES="$lavapipe"  # the same, for Vulkan loaders older than 1.3.207
    unset VK_ADD_DRIVER_FILES
    echo "vkmorph $name: Vulkan driver pinned to lavapipe ($lavapipe)"
    if [[ -n "${CI:-}" ]]; then
        export VKMORPH_REQUIRE_GPU=1
    fi
    if [[ "${VKMORPH_REQUIRE_GPU:-}" == 1 ]]; then
        echo "vkmorph $name: VKMORPH_REQUIRE_GPU=1: a missing Vulkan device fails the GPU tests"
    fi
}
