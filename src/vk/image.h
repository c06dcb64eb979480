// 2D images with one view each: the renderer's color, depth and resolve targets, and the
// sampled textures of materials (with their mip chains and samplers).
#pragma once

#include <cstdint>
#include <span>

#include "vk/context.h"
#include "vk/handle.h"

namespace morph::vk {

class CommandRunner;

class DeviceImage {
public:
    DeviceImage() = default;

    VkImage get() const { return mImage.get(); }
    VkImageView view() const { return mView.get(); }
    VkFormat format() const { return mFormat; }
    uint32_t mipLevels() const { return mMipLevels; }

private:
    friend DeviceImage createImage2D(const Context&, uint32_t, uint32_t, VkFormat,
                                     VkImageUsageFlags, VkSampleCountFlagBits, uint32_t);

    DeviceMemory mMemory;  // destroyed last: the image and its view depend on it
    ImageHandle mImage;
    ImageView mView;
    VkFormat mFormat = VK_FORMAT_UNDEFINED;
    uint32_t mMipLevels = 1;
};

// Device-local, optimal tiling; the view covers the color or depth aspect by format, and every
// one of `mipLevels` levels.
DeviceImage createImage2D(const Context& context, uint32_t width, uint32_t height, VkFormat format,
                          VkImageUsageFlags usage, VkSampleCountFlagBits samples,
                          uint32_t mipLevels = 1);

// floor(log2(max(width, height))) + 1: the levels of a full mip chain down to 1x1.
uint32_t fullMipLevelCount(uint32_t width, uint32_t height);

// Whether `format` with optimal tiling can be both source and destination of a linear-filtered
// vkCmdBlitImage, which is how createTexture2D builds the levels below the first.
bool canBlitLinear(const Context& context, VkFormat format);

// A sampled RGBA8 texture (`format` is R8G8B8A8_SRGB or _UNORM) holding `rgba` (width * height
// * 4 bytes, rows top to bottom), uploaded through a staging buffer and left in
// SHADER_READ_ONLY_OPTIMAL for fragment shaders. With `mipmaps` and a format that canBlitLinear,
// the full chain is built by halving blits (each level a linear-filtered 2x2 box of the one
// above; for sRGB formats the filter averages in linear space); otherwise one level.
DeviceImage createTexture2D(const Context& context, CommandRunner& commands, uint32_t width,
                            uint32_t height, VkFormat format, std::span<const uint8_t> rgba,
                            bool mipmaps);

struct SamplerDesc {
    VkSamplerAddressMode addressU = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    VkSamplerAddressMode addressV = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    VkFilter magFilter = VK_FILTER_LINEAR;
    VkFilter minFilter = VK_FILTER_LINEAR;
    VkSamplerMipmapMode mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;

    bool operator==(const SamplerDesc&) const = default;
};

// No anisotropy (an optional feature); maxLod covers any mip chain.
Sampler createSampler(VkDevice device, const SamplerDesc& desc);

}  // namespace morph::vk
