// Fault injection for tests: makes chosen Vulkan calls fail the way a real driver can, so the
// error paths (one clear line, exit 1, no partial output) are exercised on any device. Driven by
// the VKMORPH_FAULT environment variable, read once; see vk/check.h for its syntax. With the
// variable unset every query here returns false and costs one atomic increment at most.
#pragma once

namespace morph::vk::fault {

// Called once per vkAllocateMemory (before it): true when this call must fail.
bool failNextAllocation();
// Called once per CommandRunner::submitAndWait: true when its wait must report a lost device.
bool loseDeviceOnNextWait();
// True when the device must be treated as lacking vertexPipelineStoresAndAtomics.
bool hideVertexPipelineStores();
// True when each new device must get one VkBuffer that is never destroyed: the leak the
// validation layer reports only at vkDestroyDevice, which proves verdicts wait for teardown.
bool leakOneBuffer();

}  // namespace morph::vk::fault
