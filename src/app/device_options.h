// The program's device options (--validation, --gpu), which every command that draws takes, and
// --list-gpus.
#pragma once

namespace morph::app {

struct DeviceOptions {
    bool validation = false;
    int gpuIndex = -1;  // -1: the best device (vk::ContextOptions::gpuIndex)
};

// Prints the Vulkan devices, one a line, and returns the exit status.
int listGpus();

}  // namespace morph::app
