// The Vulkan instance and logical device. Headless by default: no surface extensions, and any
// device is accepted, lavapipe (VK_PHYSICAL_DEVICE_TYPE_CPU) included, which is what CI renders
// on. A window (`view`) adds its surface through ContextOptions::createSurface.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace morph::vk {

struct ContextOptions {
    // Enables VK_LAYER_KHRONOS_validation with synchronization validation; every message is
    // printed to stderr and counted (see Context::validationMessageCount).
    bool validation = false;
    // Index into the device list (listGpus); -1 picks the first device, preferring a
    // discrete GPU, then integrated, then virtual, then CPU.
    int gpuIndex = -1;
    // Print validation messages to stderr (tests keep this on; it is what makes them readable).
    bool printValidationMessages = true;
    // Presenting to a window: the instance extensions the window system asks for, and a
    // function that creates the window's surface on the new instance. With it set, the device
    // must have a queue family that draws, computes and presents to that surface, and
    // VK_KHR_swapchain is enabled; the Context owns the surface and destroys it before the
    // instance. Empty for every headless command.
    std::vector<std::string> instanceExtensions;
    std::function<VkResult(VkInstance, VkSurfaceKHR*)> createSurface;
};

// The layer --validation loads.
inline constexpr const char* kValidationLayerName = "VK_LAYER_KHRONOS_validation";

// Why creating a Context failed, for a caller that words the failure in its own terms (a command
// line names the option that asked for it); Other where *error says all there is.
struct ContextFailure {
    enum class Kind { Other, ValidationLayerMissing, DeviceIndexOutOfRange };
    Kind kind = Kind::Other;
    uint32_t deviceCount = 0;  // DeviceIndexOutOfRange: the devices found
};

struct GpuInfo {
    uint32_t index = 0;
    std::string name;
    std::string type;  // "discrete", "integrated", "virtual", "cpu", "other"
    uint32_t apiVersion = 0;
    uint32_t driverVersion = 0;
    // From VK_KHR_driver_properties where the device has it (empty otherwise): e.g. "llvmpipe"
    // and "Mesa 22.3.6", which say more than lavapipe's driverVersion 0.0.1.
    std::string driverName;
    std::string driverInfo;
    uint32_t vendorId = 0;
    uint32_t deviceId = 0;
};

std::string formatVersion(uint32_t version);

class Context {
public:
    // On failure returns nullptr and sets *error to one line (no Vulkan loader, no device, the
    // validation layer requested but not installed, a device index out of range, ...) and, where
    // given, *failure to the kind of failure.
    static std::unique_ptr<Context> createHeadless(const ContextOptions& options,
                                                   std::string* error,
                                                   ContextFailure* failure = nullptr);
    // The same with the window options of ContextOptions in effect (createSurface set).
    static std::unique_ptr<Context> createPresenting(const ContextOptions& options,
                                                     std::string* error,
                                                     ContextFailure* failure = nullptr);

    // Lists the devices without creating one.
    static std::optional<std::vector<GpuInfo>> listGpus(std::string* error);

    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return mInstance; }
    VkPhysicalDevice physicalDevice() const { return mPhysicalDevice; }
    VkDevice device() const { return mDevice; }
    VkQueue queue() const { return mQueue; }
    uint32_t queueFamily() const { return mQueueFamily; }
    const VkPhysicalDeviceProperties& properties() const { return mProperties; }
    const VkPhysicalDeviceMemoryProperties& memoryProperties() const { return mMemoryProperties; }
    const GpuInfo& gpu() const { return mGpu; }
    // The window's surface (createPresenting), VK_NULL_HANDLE when headless.
    VkSurfaceKHR surface() const { return mSurface; }

    // Optional features that the device offered and that were enabled.
    bool vertexPipelineStores() const { return mVertexPipelineStores; }
    bool fillModeNonSolid() const { return mFillModeNonSolid; }
    bool timestamps() const { return mTimestamps; }
    VkSampleCountFlagBits maxColorDepthSamples() const { return mMaxSamples; }
    // The largest single allocation the device allows (Vulkan 1.1
    // VkPhysicalDeviceMaintenance3Properties::maxMemoryAllocationSize).
    VkDeviceSize maxMemoryAllocationSize() const { return mMaxMemoryAllocationSize; }

    // The number of validation warnings and errors (of any message type) seen so far. Zero unless
    // ContextOptions::validation was set.
    uint32_t validationMessageCount() const { return mDebug->messageCount.load(); }
    // The same count, readable after the Context is gone: the layer reports objects left alive
    // at vkDestroyDevice (VUID-vkDestroyDevice-device-00378) and vkDestroyInstance, so a verdict
    // on a run is only complete once the Context has been destroyed. The messenger chained into
    // vkCreateInstance stays active until vkDestroyInstance returns.
    struct DebugState;
    std::shared_ptr<const DebugState> validationLog() const { return mDebug; }
    bool validationEnabled() const { return mValidation; }

    // A memory type index allowed by typeBits with all `required` flags, preferring one that
    // also has the `preferred` flags. Returns UINT32_MAX if there is none.
    uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                            VkMemoryPropertyFlags preferred) const;

    struct DebugState {
        std::atomic<uint32_t> messageCount{0};
        bool print = true;
        // While vkCreateInstance runs, messages are held here: if it fails (no driver), the
        // loader's own complaints would only repeat the one error line vkmorph prints.
        bool deferring = false;
        std::vector<std::string> deferred;
    };

private:
    Context() = default;
    static std::unique_ptr<Context> create(const ContextOptions& options, std::string* error,
                                           ContextFailure* failure);
    // The steps of create, in order: the instance (with its messenger and the window's surface),
    // the physical device, what it offers (and which features to enable), the logical device.
    bool createInstanceObjects(const ContextOptions& options, std::string* error,
                               ContextFailure* failure);
    bool chooseDevice(const ContextOptions& options, std::string* error, ContextFailure* failure);
    bool readDevice(VkPhysicalDeviceFeatures* enabled, std::string* error);
    bool createDevice(const VkPhysicalDeviceFeatures& enabled, std::string* error);

    VkInstance mInstance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT mMessenger = VK_NULL_HANDLE;
    VkSurfaceKHR mSurface = VK_NULL_HANDLE;
    VkPhysicalDevice mPhysicalDevice = VK_NULL_HANDLE;
    VkDevice mDevice = VK_NULL_HANDLE;
    VkQueue mQueue = VK_NULL_HANDLE;
    uint32_t mQueueFamily = 0;
    VkPhysicalDeviceProperties mProperties{};
    VkPhysicalDeviceMemoryProperties mMemoryProperties{};
    GpuInfo mGpu;
    bool mVertexPipelineStores = false;
    bool mFillModeNonSolid = false;
    bool mTimestamps = false;
    bool mValidation = false;
    VkSampleCountFlagBits mMaxSamples = VK_SAMPLE_COUNT_1_BIT;
    VkDeviceSize mMaxMemoryAllocationSize = 0;
    std::shared_ptr<DebugState> mDebug = std::make_shared<DebugState>();
};

}  // namespace morph::vk
