#include "vk/context.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "vk/check.h"
#include "vk/fault_injection.h"
#include "vk/leak_check_support.h"

namespace morph::vk {

namespace {

constexpr const char* kValidationLayer = kValidationLayerName;
// Vulkan 1.1 is enough for everything vkmorph does and is what lavapipe, every desktop driver
// and MoltenVK offer; the shaders are compiled for --target-env vulkan1.1 to match.
constexpr uint32_t kApiVersion = VK_API_VERSION_1_1;

VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                             VkDebugUtilsMessageTypeFlagsEXT type,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data,
                                             void* userData) {
    auto* state = static_cast<Context::DebugState*>(userData);
    // Only warnings and errors count: at info level the layer reports its own status (settings
    // in use, a missing shader cache), which says nothing about vkmorph's use of Vulkan.
    (void)type;
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        state->messageCount.fetch_add(1);
        if (state->deferring) {
            state->deferred.emplace_back(data->pMessage ? data->pMessage : "(no message)");
        } else if (state->print) {
            std::fprintf(stderr, "vkmorph: validation: %s\n",
                         data->pMessage ? data->pMessage : "(no message)");
        }
    }
    return VK_FALSE;  // the spec requires false: never abort the call that triggered it
}

// Warnings and errors of every type: at info level the layer only reports its own status.
VkDebugUtilsMessengerCreateInfoEXT messengerInfo(Context::DebugState* debug) {
    VkDebugUtilsMessengerCreateInfoEXT info{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
    info.pfnUserCallback = debugCallback;
    info.pUserData = debug;
    return info;
}

std::string deviceTypeName(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return "discrete";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return "integrated";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return "virtual";
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return "cpu";
        default:
            return "other";
    }
}

int typeRank(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return 3;
        default:
            return 4;
    }
}

bool hasLayer(const char* name) {
    uint32_t count = 0;
    if (vkEnumerateInstanceLayerProperties(&count, nullptr) != VK_SUCCESS) {
        return false;
    }
    std::vector<VkLayerProperties> layers(count);
    if (vkEnumerateInstanceLayerProperties(&count, layers.data()) != VK_SUCCESS) {
        return false;
    }
    return std::any_of(layers.begin(), layers.end(), [&](const VkLayerProperties& l) {
        return std::strcmp(l.layerName, name) == 0;
    });
}

bool hasInstanceExtension(const char* layer, const char* name) {
    uint32_t count = 0;
    if (vkEnumerateInstanceExtensionProperties(layer, &count, nullptr) != VK_SUCCESS) {
        return false;
    }
    std::vector<VkExtensionProperties> extensions(count);
    if (vkEnumerateInstanceExtensionProperties(layer, &count, extensions.data()) != VK_SUCCESS) {
        return false;
    }
    return std::any_of(extensions.begin(), extensions.end(), [&](const VkExtensionProperties& e) {
        return std::strcmp(e.extensionName, name) == 0;
    });
}

constexpr const char* kNoDeviceHint =
    "no Vulkan device found (for a software device on Debian: apt-get install "
    "mesa-vulkan-drivers; check VK_DRIVER_FILES / VK_ICD_FILENAMES if set)";

// A bare instance for enumeration; the caller destroys it.
VkResult createInstance(bool validation, Context::DebugState* debug, VkInstance* instance,
                        std::string* error, const std::vector<std::string>& windowExtensions = {}) {
    std::vector<const char*> layers;
    std::vector<const char*> extensions;
    for (const std::string& name : windowExtensions) {
        if (!hasInstanceExtension(nullptr, name.c_str())) {
            *error = "the Vulkan instance lacks " + name +
                     ", which the window needs (no presentation support in the driver)";
            return VK_ERROR_EXTENSION_NOT_PRESENT;
        }
        extensions.push_back(name.c_str());
    }
    if (validation) {
        if (!hasLayer(kValidationLayer)) {
            *error = std::string("validation needs ") + kValidationLayer +
                     ", which is not installed (Debian: apt-get install vulkan-validationlayers)";
            return VK_ERROR_LAYER_NOT_PRESENT;
        }
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    // Loaders that hide portability drivers (MoltenVK) show them only when asked to.
    VkInstanceCreateFlags flags = 0;
    if (hasInstanceExtension(nullptr, VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME)) {
        extensions.push_back(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME);
        flags |= VK_INSTANCE_CREATE_ENUMERATE_PORTABILITY_BIT_KHR;
    }

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "vkmorph";
    app.applicationVersion = VK_MAKE_API_VERSION(0, 0, 1, 0);
    app.pEngineName = "vkmorph";
    app.apiVersion = kApiVersion;

    // Synchronization validation is off by default in the layer; it is what catches a missing
    // barrier between the compute morph and the draw that reads its output.
    const VkValidationFeatureEnableEXT enables[] = {
        VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;

    // Chained into instance creation, the messenger also reports vkCreateInstance itself.
    VkDebugUtilsMessengerCreateInfoEXT messenger = messengerInfo(debug);
    if (validation) {
        features.pNext = &messenger;
    }

    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pNext = validation ? &features : nullptr;
    info.flags = flags;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = static_cast<uint32_t>(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    debug->deferring = validation;
    const VkResult result = vkCreateInstance(&info, nullptr, instance);
    debug->deferring = false;
    if (result == VK_SUCCESS) {
        // The loader has now opened the driver and the layers (a no-op outside sanitizer builds).
        keepLoadedLibrariesForLeakReports();
    }
    if (result == VK_SUCCESS && debug->print) {
        for (const std::string& message : debug->deferred) {
            std::fprintf(stderr, "vkmorph: validation: %s\n", message.c_str());
        }
    }
    debug->deferred.clear();
    if (result == VK_ERROR_INCOMPATIBLE_DRIVER) {
        // What the loader returns when it finds no driver at all (none installed, or
        // VK_DRIVER_FILES naming nothing): to a user that is simply "no device".
        *error = std::string(kNoDeviceHint) + " [vkCreateInstance: " + toString(result) + "]";
    } else if (result != VK_SUCCESS) {
        *error = std::string("cannot create a Vulkan instance (") + toString(result) +
                 "); is a Vulkan driver installed? (Debian: apt-get install mesa-vulkan-drivers)";
    }
    return result;
}

std::vector<VkPhysicalDevice> enumerateDevices(VkInstance instance) {
    uint32_t count = 0;
    if (vkEnumeratePhysicalDevices(instance, &count, nullptr) != VK_SUCCESS || count == 0) {
        return {};
    }
    std::vector<VkPhysicalDevice> devices(count);
    if (vkEnumeratePhysicalDevices(instance, &count, devices.data()) < 0) {
        return {};
    }
    devices.resize(count);
    return devices;
}

GpuInfo describe(VkPhysicalDevice device, uint32_t index) {
    VkPhysicalDeviceProperties properties;
    vkGetPhysicalDeviceProperties(device, &properties);
    GpuInfo info;
    info.index = index;
    info.name = properties.deviceName;
    info.type = deviceTypeName(properties.deviceType);
    info.apiVersion = properties.apiVersion;
    info.driverVersion = properties.driverVersion;
    info.vendorId = properties.vendorID;
    info.deviceId = properties.deviceID;
    // The driver's own name and version string: a query the device may answer without the
    // extension being enabled, as long as it supports it.
    uint32_t extensionCount = 0;
    vkEnumerateDeviceExtensionProperties(device, nullptr, &extensionCount, nullptr);
    std::vector<VkExtensionProperties> extensions(extensionCount);
    vkEnumerateDeviceExtensionProperties(device, nullptr, &extensionCount, extensions.data());
    for (const VkExtensionProperties& extension : extensions) {
        if (std::strcmp(extension.extensionName, VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME) == 0) {
            VkPhysicalDeviceDriverPropertiesKHR driver{
                VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES_KHR};
            VkPhysicalDeviceProperties2 properties2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
            properties2.pNext = &driver;
            vkGetPhysicalDeviceProperties2(device, &properties2);
            info.driverName = driver.driverName;
            info.driverInfo = driver.driverInfo;
            break;
        }
    }
    return info;
}

// The first queue family with graphics and compute (the spec guarantees one exists on any
// device that has graphics; such a family also supports transfers), and where a surface is given
// one that also presents to it: one queue then serves the frame and its presentation.
std::optional<uint32_t> findQueueFamily(VkPhysicalDevice device,
                                        VkSurfaceKHR surface = VK_NULL_HANDLE) {
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
    for (uint32_t i = 0; i < count; ++i) {
        const VkQueueFlags needed = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        if ((families[i].queueFlags & needed) != needed) {
            continue;
        }
        VkBool32 presents = VK_TRUE;
        if (surface != VK_NULL_HANDLE &&
            vkGetPhysicalDeviceSurfaceSupportKHR(device, i, surface, &presents) != VK_SUCCESS) {
            presents = VK_FALSE;
        }
        if (presents) {
            return i;
        }
    }
    return std::nullopt;
}

bool hasDeviceExtension(const std::vector<VkExtensionProperties>& extensions, const char* name) {
    return std::any_of(extensions.begin(), extensions.end(), [&](const VkExtensionProperties& e) {
        return std::strcmp(e.extensionName, name) == 0;
    });
}

}  // namespace

std::string formatVersion(uint32_t version) {
    return std::to_string(VK_API_VERSION_MAJOR(version)) + "." +
           std::to_string(VK_API_VERSION_MINOR(version)) + "." +
           std::to_string(VK_API_VERSION_PATCH(version));
}

std::optional<std::vector<GpuInfo>> Context::listGpus(std::string* error) {
    Context::DebugState debug;
    VkInstance instance = VK_NULL_HANDLE;
    if (createInstance(false, &debug, &instance, error) != VK_SUCCESS) {
        return std::nullopt;
    }
    std::vector<GpuInfo> gpus;
    const std::vector<VkPhysicalDevice> devices = enumerateDevices(instance);
    for (uint32_t i = 0; i < devices.size(); ++i) {
        gpus.push_back(describe(devices[i], i));
    }
    vkDestroyInstance(instance, nullptr);
    return gpus;
}

std::unique_ptr<Context> Context::createHeadless(const ContextOptions& options, std::string* error,
                                                 ContextFailure* failure) {
    ContextOptions headless = options;
    headless.instanceExtensions.clear();
    headless.createSurface = nullptr;
    return create(headless, error, failure);
}

std::unique_ptr<Context> Context::createPresenting(const ContextOptions& options,
                                                   std::string* error, ContextFailure* failure) {
    return create(options, error, failure);
}

std::unique_ptr<Context> Context::create(const ContextOptions& options, std::string* error,
                                         ContextFailure* failure) {
    ContextFailure ignored;
    failure = failure != nullptr ? failure : &ignored;
    *failure = {};
    std::unique_ptr<Context> context(new Context());
    VkPhysicalDeviceFeatures enabled{};
    if (!context->createInstanceObjects(options, error, failure) ||
        !context->chooseDevice(options, error, failure) || !context->readDevice(&enabled, error) ||
        !context->createDevice(enabled, error)) {
        return nullptr;
    }
    return context;
}

bool Context::createInstanceObjects(const ContextOptions& options, std::string* error,
                                    ContextFailure* failure) {
    mDebug->print = options.printValidationMessages;
    mValidation = options.validation;
    const VkResult instanceResult = createInstance(options.validation, mDebug.get(), &mInstance,
                                                   error, options.instanceExtensions);
    if (instanceResult != VK_SUCCESS) {
        mInstance = VK_NULL_HANDLE;
        if (instanceResult == VK_ERROR_LAYER_NOT_PRESENT && options.validation) {
            failure->kind = ContextFailure::Kind::ValidationLayerMissing;
        }
        return false;
    }
    if (options.validation) {
        auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(mInstance, "vkCreateDebugUtilsMessengerEXT"));
        const VkDebugUtilsMessengerCreateInfoEXT info = messengerInfo(mDebug.get());
        if (!createMessenger ||
            createMessenger(mInstance, &info, nullptr, &mMessenger) != VK_SUCCESS) {
            *error = "cannot create the validation messenger (VK_EXT_debug_utils)";
            return false;
        }
    }
    if (options.createSurface) {
        const VkResult created = options.createSurface(mInstance, &mSurface);
        if (created != VK_SUCCESS) {
            mSurface = VK_NULL_HANDLE;
            *error = std::string("cannot create a Vulkan surface for the window (") +
                     toString(created) + ")";
            return false;
        }
    }
    return true;
}

bool Context::chooseDevice(const ContextOptions& options, std::string* error,
                           ContextFailure* failure) {
    const std::vector<VkPhysicalDevice> devices = enumerateDevices(mInstance);
    if (devices.empty()) {
        *error = kNoDeviceHint;
        return false;
    }
    uint32_t chosen = 0;
    if (options.gpuIndex >= 0) {
        if (static_cast<size_t>(options.gpuIndex) >= devices.size()) {
            failure->kind = ContextFailure::Kind::DeviceIndexOutOfRange;
            failure->deviceCount = static_cast<uint32_t>(devices.size());
            *error = "device index " + std::to_string(options.gpuIndex) +
                     " is out of range: " + std::to_string(devices.size()) + " device(s) found";
            return false;
        }
        chosen = static_cast<uint32_t>(options.gpuIndex);
    } else {
        int bestRank = 100;
        for (uint32_t i = 0; i < devices.size(); ++i) {
            VkPhysicalDeviceProperties properties;
            vkGetPhysicalDeviceProperties(devices[i], &properties);
            const int rank = typeRank(properties.deviceType);
            if (rank < bestRank && findQueueFamily(devices[i], mSurface)) {
                bestRank = rank;
                chosen = i;
            }
        }
    }
    mPhysicalDevice = devices[chosen];
    mGpu = describe(devices[chosen], chosen);
    return true;
}

bool Context::readDevice(VkPhysicalDeviceFeatures* enabled, std::string* error) {
    vkGetPhysicalDeviceProperties(mPhysicalDevice, &mProperties);
    vkGetPhysicalDeviceMemoryProperties(mPhysicalDevice, &mMemoryProperties);
    if (mProperties.apiVersion < kApiVersion) {
        *error = "device " + mGpu.name + " supports Vulkan " +
                 formatVersion(mProperties.apiVersion) + "; vkmorph needs 1.1";
        return false;
    }
    VkPhysicalDeviceMaintenance3Properties maintenance3{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
    VkPhysicalDeviceProperties2 properties2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2,
                                            &maintenance3};
    vkGetPhysicalDeviceProperties2(mPhysicalDevice, &properties2);
    mMaxMemoryAllocationSize = maintenance3.maxMemoryAllocationSize;
    const std::optional<uint32_t> family = findQueueFamily(mPhysicalDevice, mSurface);
    if (!family) {
        *error = "device " + mGpu.name + " has no queue with graphics and compute" +
                 (mSurface != VK_NULL_HANDLE ? " that presents to the window" : "");
        return false;
    }
    mQueueFamily = *family;

    VkPhysicalDeviceFeatures available;
    vkGetPhysicalDeviceFeatures(mPhysicalDevice, &available);
    // Needed only by `export --path vertex`, which captures what the vertex shader computed
    // with a storage-buffer write from the vertex stage; rendering works without it.
    // VKMORPH_FAULT=no-vertex-stores: behave as a device without the feature (not enabled
    // either, so validation catches any use of it).
    if (fault::hideVertexPipelineStores()) {
        available.vertexPipelineStoresAndAtomics = VK_FALSE;
    }
    enabled->vertexPipelineStoresAndAtomics = available.vertexPipelineStoresAndAtomics;
    mVertexPipelineStores = available.vertexPipelineStoresAndAtomics == VK_TRUE;
    // Needed only by the wireframe shading view (polygonMode LINE).
    enabled->fillModeNonSolid = available.fillModeNonSolid;
    mFillModeNonSolid = available.fillModeNonSolid == VK_TRUE;

    uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(mPhysicalDevice, &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(mPhysicalDevice, &familyCount, families.data());
    mTimestamps =
        families[*family].timestampValidBits > 0 && mProperties.limits.timestampPeriod > 0.0f;

    const VkSampleCountFlags sampleCounts = mProperties.limits.framebufferColorSampleCounts &
                                            mProperties.limits.framebufferDepthSampleCounts;
    for (VkSampleCountFlagBits bits : {VK_SAMPLE_COUNT_8_BIT, VK_SAMPLE_COUNT_4_BIT,
                                       VK_SAMPLE_COUNT_2_BIT, VK_SAMPLE_COUNT_1_BIT}) {
        if (sampleCounts & bits) {
            mMaxSamples = bits;
            break;
        }
    }
    return true;
}

bool Context::createDevice(const VkPhysicalDeviceFeatures& enabled, std::string* error) {
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queueInfo.queueFamilyIndex = mQueueFamily;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;
    VkDeviceCreateInfo deviceInfo{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    deviceInfo.queueCreateInfoCount = 1;
    deviceInfo.pQueueCreateInfos = &queueInfo;
    deviceInfo.pEnabledFeatures = &enabled;
    // A portability driver (MoltenVK) requires its subset extension to be enabled.
    uint32_t extensionCount = 0;
    VkResult listed =
        vkEnumerateDeviceExtensionProperties(mPhysicalDevice, nullptr, &extensionCount, nullptr);
    std::vector<VkExtensionProperties> extensions(extensionCount);
    if (listed == VK_SUCCESS) {
        listed = vkEnumerateDeviceExtensionProperties(mPhysicalDevice, nullptr, &extensionCount,
                                                      extensions.data());
    }
    // VK_INCOMPLETE (the list grew between the calls) still gives a usable prefix; an error
    // gives nothing trustworthy, so stop with a message instead of guessing at extensions.
    if (listed < 0) {
        *error =
            "cannot list the device extensions of " + mGpu.name + " (" + toString(listed) + ")";
        return false;
    }
    extensions.resize(extensionCount);
    std::vector<const char*> deviceExtensions;
    if (hasDeviceExtension(extensions, "VK_KHR_portability_subset")) {
        deviceExtensions.push_back("VK_KHR_portability_subset");
    }
    if (mSurface != VK_NULL_HANDLE) {
        if (!hasDeviceExtension(extensions, VK_KHR_SWAPCHAIN_EXTENSION_NAME)) {
            *error = "device " + mGpu.name + " lacks " + VK_KHR_SWAPCHAIN_EXTENSION_NAME +
                     ", which the window needs";
            return false;
        }
        deviceExtensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    }
    deviceInfo.enabledExtensionCount = static_cast<uint32_t>(deviceExtensions.size());
    deviceInfo.ppEnabledExtensionNames = deviceExtensions.data();
    const VkResult result = vkCreateDevice(mPhysicalDevice, &deviceInfo, nullptr, &mDevice);
    if (result != VK_SUCCESS) {
        mDevice = VK_NULL_HANDLE;
        *error = "cannot create a logical device on " + mGpu.name + " (" + toString(result) + ")";
        return false;
    }
    vkGetDeviceQueue(mDevice, mQueueFamily, 0, &mQueue);
    if (fault::leakOneBuffer()) {
        VkBufferCreateInfo leakInfo{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
        leakInfo.size = 256;
        leakInfo.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
        VkBuffer leaked = VK_NULL_HANDLE;
        withoutLeakRecording(
            [&] { MORPH_VK_CHECK(vkCreateBuffer(mDevice, &leakInfo, nullptr, &leaked)); });
        (void)leaked;  // never destroyed, on purpose
    }
    return true;
}

Context::~Context() {
    if (mDevice != VK_NULL_HANDLE) {
        // A destructor cannot report, and after a failure (a lost device) the wait fails too:
        // its result is ignored on purpose, destruction proceeds either way.
        (void)vkDeviceWaitIdle(mDevice);
        vkDestroyDevice(mDevice, nullptr);
    }
    if (mSurface != VK_NULL_HANDLE) {
        vkDestroySurfaceKHR(mInstance, mSurface, nullptr);
    }
    if (mMessenger != VK_NULL_HANDLE) {
        auto destroyMessenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(mInstance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroyMessenger) {
            destroyMessenger(mInstance, mMessenger, nullptr);
        }
    }
    if (mInstance != VK_NULL_HANDLE) {
        vkDestroyInstance(mInstance, nullptr);
    }
}

uint32_t Context::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                                 VkMemoryPropertyFlags preferred) const {
    uint32_t fallback = UINT32_MAX;
    for (uint32_t i = 0; i < mMemoryProperties.memoryTypeCount; ++i) {
        const VkMemoryPropertyFlags flags = mMemoryProperties.memoryTypes[i].propertyFlags;
        if (!(typeBits & (1u << i)) || (flags & required) != required) {
            continue;
        }
        if ((flags & preferred) == preferred) {
            return i;
        }
        if (fallback == UINT32_MAX) {
            fallback = i;
        }
    }
    return fallback;
}

}  // namespace morph::vk
