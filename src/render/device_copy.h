// The device side of the bench's roofline: how fast this device moves the bytes of one compute
// morph through the views the morph uses, with no arithmetic (shaders/device_copy.comp). A
// path's effective bandwidth divided by this is the fraction of what the device can do this
// way, which reads the same on lavapipe and on a discrete GPU.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/mesh.h"
#include "vk/context.h"

namespace morph::render {

struct DeviceCopyResult {
    uint32_t vertices = 0;
    uint32_t terms = 0;  // dense delta texels read per vertex
    DeltaFormat format = DeltaFormat::F32;
    uint64_t bytes = 0;               // per dispatch: neutral read, deltas read, output written
    double medianMs = 0.0;            // of the dispatch: GPU timestamps, else wall time
    bool timestamps = true;           // false: wall time
    double gigabytesPerSecond = 0.0;  // bytes / medianMs, in 1e9 B/s
};

// Copies, `repeat` times after a few warm-up dispatches, the bytes morph.comp moves for
// `vertices` vertices with `terms` dense delta terms of `format`: 24 B of neutral vertex and
// terms x the stored delta size read from uniform texel buffers, 24 B written to a storage
// buffer, per vertex. The buffers are filled on the device (their contents do not matter).
// Fails (nullopt, *error set) where the buffers exceed the device's limits or memory.
std::optional<DeviceCopyResult> measureDeviceCopy(const vk::Context& context, uint32_t vertices,
                                                  uint32_t terms, DeltaFormat format,
                                                  uint32_t repeat, std::string* error);

}  // namespace morph::render
