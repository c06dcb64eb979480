#include "vk/timestamp_queries.h"

#include "vk/check.h"

namespace morph::vk {

TimestampQueries::TimestampQueries(const Context& context, uint32_t count)
    : mDevice(context.device()), mCount(count) {
    uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(context.physicalDevice(), &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(context.physicalDevice(), &familyCount,
                                             families.data());
    const uint32_t validBits = context.queueFamily() < familyCount
                                   ? families[context.queueFamily()].timestampValidBits
                                   : 0;
    const VkPhysicalDeviceLimits& limits = context.properties().limits;
    // The renderer records graphics and compute on one queue, so both must be able to write.
    if (validBits == 0 || !limits.timestampComputeAndGraphics || count == 0) {
        return;
    }
    mValidMask = validBits >= 64 ? ~uint64_t{0} : (uint64_t{1} << validBits) - 1;
    mNanosecondsPerTick = static_cast<double>(limits.timestampPeriod);
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = count;
    VkQueryPool pool = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateQueryPool(mDevice, &info, nullptr, &pool));
    mPool = QueryPool(mDevice, pool);
}

void TimestampQueries::reset(VkCommandBuffer cmd) const {
    if (mPool) {
        vkCmdResetQueryPool(cmd, mPool.get(), 0, mCount);
    }
}

void TimestampQueries::write(VkCommandBuffer cmd, VkPipelineStageFlagBits stage,
                             uint32_t index) const {
    if (mPool) {
        vkCmdWriteTimestamp(cmd, stage, mPool.get(), index);
    }
}

std::optional<std::vector<double>> TimestampQueries::readMilliseconds() const {
    if (!mPool) {
        return std::nullopt;
    }
    // Each result followed by its availability word.
    std::vector<uint64_t> raw(size_t{mCount} * 2);
    const VkResult result = vkGetQueryPoolResults(
        mDevice, mPool.get(), 0, mCount, raw.size() * sizeof(uint64_t), raw.data(),
        2 * sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WITH_AVAILABILITY_BIT);
    if (result == VK_NOT_READY) {
        return std::nullopt;
    }
    MORPH_VK_CHECK(result);
    std::vector<double> ms(mCount);
    const uint64_t first = raw[0] & mValidMask;
    for (uint32_t i = 0; i < mCount; ++i) {
        if (raw[2 * i + 1] == 0) {
            return std::nullopt;
        }
        // Modular difference: the counter may wrap within its valid bits.
        const uint64_t ticks = ((raw[2 * i] & mValidMask) - first) & mValidMask;
        ms[i] = static_cast<double>(ticks) * mNanosecondsPerTick * 1e-6;
    }
    return ms;
}

}  // namespace morph::vk
