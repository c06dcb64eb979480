#!/usr/bin/env bash
# vkmorph set-up, shared by tools/demo.sh and tools/test.sh (Debian 12, as root or with sudo):
#   1. installs the Debian packages below that are missing (apt-get, only when something is missing),
#   2. configures build/ with CMake + Ninja (only when build/build.ninja does not exist yet, or
#      when VKMORPH_WERROR=ON|OFF differs from how build/ was configured), warnings as errors
#      unless VKMORPH_WERROR=OFF: the demo and the suite configure build/ the same way, so one
#      never rebuilds what the other built,
#   3. builds the CMake targets named as arguments, or everything without any (a no-op when
#      nothing changed): tools/demo.sh and tools/test.sh build only `vkmorph` here (the suite's
#      tests are built in build-san/, tools/sanitized_build.sh).
# Run it (`bash tools/setup.sh`) or source it; it works from any current directory. Sourcing runs
# it in a subshell, so the caller's shell options are left alone; a failure still returns non-zero.

vkmorph_setup_main() {
    set -euo pipefail

    local root
    root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
    local build="$root/build"

    # -- 1. packages ----------------------------------------------------------------------------
    local packages=(
        build-essential cmake ninja-build pkg-config git
        libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers
        glslang-tools spirv-tools
        libglm-dev libstb-dev libcli11-dev nlohmann-json3-dev libtinygltf-dev libgtest-dev libbenchmark-dev
        # The sanitizer and fuzz stages: clang with its sanitizer and libFuzzer runtimes, and
        # llvm for llvm-symbolizer, which turns the addresses in their reports into names.
        clang libclang-rt-14-dev llvm
        valgrind  # the memcheck test (tests/valgrind)
        # The window (vkmorph view): GLFW and Dear ImGui (its GLFW and Vulkan backends are built
        # from the sources the package ships under /usr/share/doc), and Xvfb, the X server the
        # view tests open their window on.
        libglfw3-dev libimgui-dev xvfb xauth
        libgif-dev  # --gif output
        zlib1g-dev  # PNG output (deflate)
        patch  # tools/mutate.sh and its check, mutations.patchesApply
    )
    if ! command -v dpkg-query >/dev/null 2>&1 || ! command -v apt-get >/dev/null 2>&1; then
        echo "vkmorph setup: error: dpkg-query/apt-get not found; this script expects Debian 12" >&2
        return 1
    fi
    local missing=() pkg
    for pkg in "${packages[@]}"; do
        if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
            missing+=("$pkg")
        fi
    done
    if ((${#missing[@]} > 0)); then
        local sudo=()
        if ((EUID != 0)); then
            if command -v sudo >/dev/null 2>&1; then
                sudo=(sudo)
            else
                echo "vkmorph setup: error: missing Debian packages: ${missing[*]}" >&2
                echo "vkmorph setup: run this script as root, or install sudo, or install them" \
                    "yourself: apt-get install ${missing[*]}" >&2
                return 1
            fi
        fi
        echo "vkmorph setup: installing missing packages: ${missing[*]}"
        "${sudo[@]}" apt-get update
        "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
            apt-get install -y --no-install-recommends "${missing[@]}"
    else
        echo "vkmorph setup: all ${#packages[@]} required packages are installed"
    fi
    # The view builds Dear ImGui's GLFW and Vulkan backends from the sources libimgui-dev ships
    # under /usr/share/doc. Minimal images often tell dpkg to skip /usr/share/doc (path-exclude in
    # /etc/dpkg/dpkg.cfg.d); reinstall the package with that folder let through (the last
    # matching path filter wins, and the command line's come after the configuration's).
    local backends=/usr/share/doc/libimgui-dev/examples/backends
    if [[ ! -f "$backends/imgui_impl_vulkan.cpp" || ! -f "$backends/imgui_impl_glfw.cpp" ]]; then
        local sudo_cmd=()
        ((EUID == 0)) || sudo_cmd=(sudo)
        echo "vkmorph setup: $backends is missing (dpkg excludes /usr/share/doc?); reinstalling" \
            "libimgui-dev with it included"
        "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --reinstall \
            --no-install-recommends \
            -o "Dpkg::Options::=--path-include=/usr/share/doc/libimgui-dev/*" libimgui-dev
    fi

    # -- 2. configure (once; again when VKMORPH_WERROR asks for a different setting) -------------
    # Warnings are errors (VKMORPH_WERROR=ON) unless the caller says OFF, so a warning cannot
    # land unseen, and the demo's build/ is the suite's.
    local want_werror="${VKMORPH_WERROR:-ON}"
    local configured_werror=""
    if [[ -f "$build/CMakeCache.txt" ]]; then
        configured_werror="$(sed -n 's/^VKMORPH_WERROR:BOOL=//p' "$build/CMakeCache.txt")"
    fi
    if [[ ! -f "$build/build.ninja" ]] || [[ "$configured_werror" != "$want_werror" ]]; then
        echo "vkmorph setup: configuring $build (Ninja, RelWithDebInfo, VKMORPH_WERROR=$want_werror)"
        if ! cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
            -DVKMORPH_WERROR="$want_werror"; then
            echo "vkmorph setup: error: CMake configure failed" >&2
            if [[ -f "$build/CMakeCache.txt" ]]; then
                echo "vkmorph setup: (if $build was configured differently before, remove it" \
                    "and run again)" >&2
            fi
            return 1
        fi
    fi

    # -- 3. build ---------------------------------------------------------------------------------
    local jobs targets=()
    jobs="$(nproc)"
    if (($# > 0)); then
        targets=(--target "$@")
    fi
    echo "vkmorph setup: building ${*:-everything} in $build with $jobs jobs"
    cmake --build "$build" -j"$jobs" "${targets[@]}"
    echo "vkmorph setup: build is up to date"
}

if [[ "${BASH_SOURCE[0]}" != "$0" ]]; then
    # Sourced: run in a subshell so `set -euo pipefail` stays out of the caller's shell.
    (vkmorph_setup_main "$@")
else
    vkmorph_setup_main "$@"
fi
