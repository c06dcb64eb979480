#include "render/device_copy.h"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <vector>

#include "core/delta_format.h"
#include "render/gpu_layout.h"
#include "render/morph_target_buffers.h"
#include "shaders/device_copy_comp.h"
#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/descriptor_writer.h"
#include "vk/pipeline.h"
#include "vk/timestamp_queries.h"

namespace morph::render {

namespace {

// As morph.comp's pipelines: the most straight-line terms that `terms` fills.
constexpr uint32_t kLeadingVariants[] = {0, 1, 2, 4, 8};
constexpr uint32_t kWarmupDispatches = 3;

struct CopyPush {
    uint32_t vertexCount;
    uint32_t terms;
};

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const size_t n = values.size();
    return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

std::optional<DeviceCopyResult> measureDeviceCopy(const vk::Context& context, uint32_t vertices,
                                                  uint32_t terms, DeltaFormat format,
                                                  uint32_t repeat, std::string* error) {
    const DenseTexel texel = denseTexelFormat(context, format);
    const StoreLimits limits = storeLimits(context);
    const uint64_t vertexBytes = uint64_t{vertices} * sizeof(Vertex);
    const uint64_t deltaTexels = std::max<uint64_t>(uint64_t{terms} * vertices, 1);
    const uint64_t deltaBytes = deltaTexels * texel.words * 4;
    if (2 * uint64_t{vertices} > limits.maxTexels || deltaTexels > limits.maxTexels ||
        deltaBytes > limits.maxBufferBytes || vertexBytes > limits.maxStorageBytes ||
        (limits.heapBytes != 0 && deltaBytes + 2 * vertexBytes > limits.heapBytes)) {
        *error = "the device copy of " + std::to_string(vertices) + " vertices x " +
                 std::to_string(terms) + " terms (" + std::to_string(deltaBytes + 2 * vertexBytes) +
                 " bytes) exceeds a view, buffer or heap limit of " + context.gpu().name;
        return std::nullopt;
    }
    const VkDevice device = context.device();
    vk::CommandRunner commands(context);
    const VkBufferUsageFlags texelUsage =
        VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    vk::Buffer neutral =
        vk::createBuffer(context, vertexBytes, texelUsage, vk::MemoryKind::DeviceLocal);
    vk::Buffer deltas =
        vk::createBuffer(context, deltaBytes, texelUsage, vk::MemoryKind::DeviceLocal);
    vk::Buffer output = vk::createBuffer(context, vertexBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                         vk::MemoryKind::DeviceLocal);
    // The neutral view is RGB32 as morph.comp's; where the device lacks it, R32 texels of the
    // same bytes would change the access pattern, so the measurement is refused instead.
    VkFormatProperties rgb;
    vkGetPhysicalDeviceFormatProperties(context.physicalDevice(), VK_FORMAT_R32G32B32_UINT, &rgb);
    if (!(rgb.bufferFeatures & VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT)) {
        *error = context.gpu().name + " has no R32G32B32_UINT uniform texel buffers";
        return std::nullopt;
    }
    vk::BufferView neutralView = vk::createBufferView(device, neutral, VK_FORMAT_R32G32B32_UINT);
    vk::BufferView deltaView = vk::createBufferView(device, deltas, texel.format);
    {
        // Any contents: a word pattern, written on the device.
        VkCommandBuffer cmd = commands.begin();
        vkCmdFillBuffer(cmd, neutral.get(), 0, VK_WHOLE_SIZE, 0x3f800000u);
        vkCmdFillBuffer(cmd, deltas.get(), 0, VK_WHOLE_SIZE, 0x3c003c00u);
        vk::pipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                            VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                            std::vector<VkBufferMemoryBarrier>{
                                vk::bufferBarrier(neutral.get(), VK_ACCESS_TRANSFER_WRITE_BIT,
                                                  VK_ACCESS_SHADER_READ_BIT),
                                vk::bufferBarrier(deltas.get(), VK_ACCESS_TRANSFER_WRITE_BIT,
                                                  VK_ACCESS_SHADER_READ_BIT)});
        commands.submitAndWait();
    }

    const VkDescriptorSetLayoutBinding bindings[] = {
        {0, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
        {1, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
        {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
    VkDescriptorSetLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    layoutInfo.bindingCount = static_cast<uint32_t>(std::size(bindings));
    layoutInfo.pBindings = bindings;
    VkDescriptorSetLayout rawLayout = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateDescriptorSetLayout(device, &layoutInfo, nullptr, &rawLayout));
    const vk::DescriptorSetLayout setLayout(device, rawLayout);
    const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 2},
                                          {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}};
    VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = 1;
    poolInfo.poolSizeCount = static_cast<uint32_t>(std::size(sizes));
    poolInfo.pPoolSizes = sizes;
    VkDescriptorPool rawPool = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateDescriptorPool(device, &poolInfo, nullptr, &rawPool));
    const vk::DescriptorPool pool(device, rawPool);
    VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    allocate.descriptorPool = rawPool;
    allocate.descriptorSetCount = 1;
    allocate.pSetLayouts = &rawLayout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkAllocateDescriptorSets(device, &allocate, &set));
    vk::DescriptorWriter writer;
    writer.texelView(set, 0, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, neutralView.get())
        .texelView(set, 1, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, deltaView.get())
        .buffer(set, 2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, output.get());
    writer.update(device);

    const vk::PipelineLayout pipelineLayout =
        vk::createPipelineLayout(device, rawLayout, VK_SHADER_STAGE_COMPUTE_BIT, sizeof(CopyPush));
    size_t variant = std::size(kLeadingVariants) - 1;
    while (kLeadingVariants[variant] > terms) {
        --variant;
    }
    vk::SpecializationConstants constants;
    constants.set(0, kLeadingVariants[variant]).set(1, texel.words);
    const vk::ShaderModule shader =
        vk::createShaderModule(device, vk::spirvOf(device_copy_comp_spv));
    const vk::Pipeline pipeline =
        vk::createComputePipeline(device, pipelineLayout.get(), shader.get(), constants.info());

    const vk::TimestampQueries timestamps(context, 2);
    const CopyPush push{vertices, terms};
    std::vector<double> times;
    for (uint32_t i = 0; i < kWarmupDispatches + repeat; ++i) {
        const auto start = std::chrono::steady_clock::now();
        VkCommandBuffer cmd = commands.begin();
        timestamps.reset(cmd);
        timestamps.write(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0);
        // The previous dispatch's writes are overwritten: write-after-write.
        vk::pipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                            VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                            vk::bufferBarrier(output.get(), VK_ACCESS_SHADER_WRITE_BIT,
                                              VK_ACCESS_SHADER_WRITE_BIT));
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.get());
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelineLayout.get(), 0, 1,
                                &set, 0, nullptr);
        vkCmdPushConstants(cmd, pipelineLayout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push),
                           &push);
        vkCmdDispatch(cmd, (vertices + kWorkgroupSize - 1) / kWorkgroupSize, 1, 1);
        timestamps.write(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 1);
        commands.submitAndWait();
        const double wallMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        double ms[2];
        const bool timed = timestamps.readMilliseconds(ms);
        if (i >= kWarmupDispatches) {
            times.push_back(timed ? ms[1] - ms[0] : wallMs);
        }
    }

    DeviceCopyResult result;
    result.vertices = vertices;
    result.terms = terms;
    result.format = format;
    result.bytes = 2 * vertexBytes + uint64_t{terms} * vertices * storedDeltaBytes(format);
    result.timestamps = timestamps.supported();
    result.medianMs = times.empty() ? 0.0 : median(times);
    result.gigabytesPerSecond =
        result.medianMs > 0.0 ? static_cast<double>(result.bytes) / (result.medianMs * 1e6) : 0.0;
    return result;
}

}  // namespace morph::render
