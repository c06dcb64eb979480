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

bool TimestampQueries::readMilliseconds(std::span<double> out) const {
    if (!mPool || out.size() < mCount) {
        return false;
    }
    mRaw.resize(size_t{mCount} * 2);  // sized once; the same size every later frame
    const VkResult result = vkGetQueryPoolResults(
        mDevice, mPool.get(), 0, mCount, mRaw.size() * sizeof(uint64_t), mRaw.data(),
        2 * sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WITH_AVAILABILITY_BIT);
    if (result == VK_NOT_READY) {
        return false;
    }
    MORPH_VK_CHECK(result);
    const uint64_t first = mRaw[0] & mValidMask;
    for (uint32_t i = 0; i < mCount; ++i) {
        if (mRaw[2 * i + 1] == 0) {
            return false;
        }
        // Modular difference: the counter may wrap within its valid bits.
        const uint64_t ticks = ((mRaw[2 * i] & mValidMask) - first) & mValidMask;
        out[i] = static_cast<double>(ticks) * mNanosecondsPerTick * 1e-6;
    }
    return true;
}

}  // namespace morph::vk
