// A counting global allocator for the tests that prove a loop allocates nothing: while
// gAllocationCounting is on, every operator new on any thread (worker threads included) bumps
// gAllocations and adds its size to gAllocatedBytes. GoogleTest allocates freely, so tests turn
// counting on only around the calls they measure. This header defines the replaceable global
// operators, so include it in exactly one source file of a test executable.
//
// With gIgnoreVulkanCalls on, an allocation whose call stack passes through the Vulkan loader
// or a layer (libvulkan*.so, libVkLayer*.so: the loader, a driver, a layer) is not counted: the
// validation layer that every GPU test enables allocates inside vkCmd* calls, and what a driver
// does is its own business. What remains is what vkmorph's own code allocates.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>

#include <dlfcn.h>
#include <execinfo.h>

inline std::atomic<bool> gAllocationCounting{false};
inline std::atomic<uint64_t> gAllocations{0};
inline std::atomic<uint64_t> gAllocatedBytes{0};  // the sizes of the counted allocations
inline std::atomic<bool> gIgnoreVulkanCalls{false};

namespace {

bool calledThroughVulkan() {
    thread_local bool walking = false;  // backtrace and dladdr may allocate themselves
    if (walking) {
        return true;
    }
    walking = true;
    void* frames[128];
    const int count = backtrace(frames, 128);
    bool throughVulkan = false;
    for (int i = 0; i < count && !throughVulkan; ++i) {
        Dl_info info;
        throughVulkan = dladdr(frames[i], &info) != 0 && info.dli_fname != nullptr &&
                        (std::strstr(info.dli_fname, "libvulkan") != nullptr ||
                         std::strstr(info.dli_fname, "VkLayer") != nullptr);
    }
    walking = false;
    return throughVulkan;
}

void* countedAllocate(size_t size, size_t alignment) {
    if (gAllocationCounting.load(std::memory_order_relaxed) &&
        !(gIgnoreVulkanCalls.load(std::memory_order_relaxed) && calledThroughVulkan())) {
        gAllocations.fetch_add(1, std::memory_order_relaxed);
        gAllocatedBytes.fetch_add(size, std::memory_order_relaxed);
    }
    size = size == 0 ? 1 : size;
    void* memory =
        alignment <= alignof(std::max_align_t)
            ? std::malloc(size)
            : std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
    if (memory == nullptr) {
        throw std::bad_alloc();
    }
    return memory;
}
}  // namespace

void* operator new(size_t size) {
    return countedAllocate(size, 0);
}
void* operator new[](size_t size) {
    return countedAllocate(size, 0);
}
void* operator new(size_t size, std::align_val_t alignment) {
    return countedAllocate(size, static_cast<size_t>(alignment));
}
void* operator new[](size_t size, std::align_val_t alignment) {
    return countedAllocate(size, static_cast<size_t>(alignment));
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete[](void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, size_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, size_t) noexcept {
    std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
    std::free(p);
}
void operator delete(void* p, size_t, std::align_val_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, size_t, std::align_val_t) noexcept {
    std::free(p);
}
