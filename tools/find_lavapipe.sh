#!/usr/bin/env bash
# Prints the path of lavapipe's Vulkan driver manifest (Mesa's CPU implementation, from the
# Debian package mesa-vulkan-drivers), this machine's architecture first; exits 1 if none.
for json in "/usr/share/vulkan/icd.d/lvp_icd.$(uname -m).json" \
    /usr/share/vulkan/icd.d/lvp_icd.*.json; do
    if [[ -f "$json" ]]; then
        echo "$json"
        exit 0
    fi
done
exit 1
