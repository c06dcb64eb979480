#include "render/material_resources.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "render/gpu_layout.h"
#include "vk/check.h"
#include "vk/descriptor_writer.h"

namespace morph::render {

namespace {

VkSamplerAddressMode addressMode(TextureWrap wrap) {
    switch (wrap) {
        case TextureWrap::ClampToEdge:
            return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
        case TextureWrap::MirroredRepeat:
            return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
        case TextureWrap::Repeat:
            break;
    }
    return VK_SAMPLER_ADDRESS_MODE_REPEAT;
}

uint32_t shadingMode(AlphaMode mode) {
    switch (mode) {
        case AlphaMode::Mask:
            return MORPH_SHADING_MASK;
        case AlphaMode::Blend:
            return MORPH_SHADING_BLEND;
        case AlphaMode::Opaque:
            break;
    }
    return MORPH_SHADING_OPAQUE;
}

MaterialUniforms uniformsOf(const Material& material) {
    MaterialUniforms uniforms{};
    uniforms.baseColorFactor = material.baseColorFactor;
    uniforms.factors =
        glm::vec4(material.metallicFactor, material.roughnessFactor, material.alphaCutoff, 0.0f);
    uniforms.modes[0] = shadingMode(material.alphaMode);
    uniforms.modes[1] = material.doubleSided ? 1u : 0u;
    return uniforms;
}

bool usesMaterials(const MorphMesh& mesh, MaterialUse use) {
    return use != MaterialUse::Off && !mesh.materials.empty();
}

}  // namespace

std::optional<MaterialResources> MaterialResources::create(const vk::Context& context,
                                                           vk::CommandRunner& commands,
                                                           std::span<const MorphMesh* const> meshes,
                                                           MaterialUse use, std::string* error) {
    const VkDevice device = context.device();
    const uint32_t maxSide = context.properties().limits.maxImageDimension2D;
    size_t materialCount = 1;  // the classic set comes first
    for (const MorphMesh* mesh : meshes) {
        if (!usesMaterials(*mesh, use)) {
            continue;
        }
        for (const MaterialRange& range : mesh->materialRanges) {
            if (range.material >= mesh->materials.size() ||
                uint64_t{range.firstIndex} + range.indexCount > mesh->triangleIndices.size()) {
                *error = "a material range lies outside its mesh's triangles or materials";
                return std::nullopt;
            }
        }
        if (use != MaterialUse::Full) {
            continue;  // the sides only: no set or texture of its own
        }
        materialCount += mesh->materials.size();
        for (const Material& material : mesh->materials) {
            if (!material.baseColorTexture || !material.baseColorTexture->image) {
                continue;
            }
            const Image& image = *material.baseColorTexture->image;
            if (image.empty() || image.width > maxSide || image.height > maxSide) {
                *error = "texture of material '" + material.name + "' is " +
                         std::to_string(image.width) + "x" + std::to_string(image.height) +
                         ", out of range (1.." + std::to_string(maxSide) + " per side on " +
                         context.gpu().name + ")";
                return std::nullopt;
            }
            if (image.rgba.size() != size_t{image.width} * image.height * 4) {
                *error = "texture of material '" + material.name +
                         "' holds a different number of pixels than its size says";
                return std::nullopt;
            }
        }
    }

    MaterialResources result;
    const uint8_t white[4] = {255, 255, 255, 255};
    result.mWhite =
        vk::createTexture2D(context, commands, 1, 1, VK_FORMAT_R8G8B8A8_SRGB, white, false);

    // Every material's uniforms in one buffer, each at the device's uniform offset alignment.
    const VkDeviceSize alignment =
        std::max<VkDeviceSize>(context.properties().limits.minUniformBufferOffsetAlignment, 16);
    const VkDeviceSize stride = (sizeof(MaterialUniforms) + alignment - 1) / alignment * alignment;
    result.mUniforms =
        vk::createBuffer(context, stride * materialCount, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                         vk::MemoryKind::HostVisible);

    const VkDescriptorSetLayoutBinding bindings[] = {
        {MORPH_MATERIAL_BINDING_FACTORS, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1,
         VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
        {MORPH_MATERIAL_BINDING_BASE_COLOR, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
         VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
    VkDescriptorSetLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    layoutInfo.bindingCount = 2;
    layoutInfo.pBindings = bindings;
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateDescriptorSetLayout(device, &layoutInfo, nullptr, &setLayout));
    result.mSetLayout = vk::DescriptorSetLayout(device, setLayout);

    const uint32_t setCount = static_cast<uint32_t>(materialCount);
    const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, setCount},
                                          {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, setCount}};
    VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = setCount;
    poolInfo.poolSizeCount = 2;
    poolInfo.pPoolSizes = sizes;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateDescriptorPool(device, &poolInfo, nullptr, &pool));
    result.mPool = vk::DescriptorPool(device, pool);

    vk::DescriptorWriter writer;
    size_t nextSlot = 0;
    const VkSampler defaultSampler = result.sampler(device, vk::SamplerDesc{});
    // Allocates the next set and fills it with `uniforms` and the given texture.
    auto addSet = [&](const MaterialUniforms& uniforms, VkImageView view, VkSampler sampler) {
        VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        allocate.descriptorPool = pool;
        allocate.descriptorSetCount = 1;
        allocate.pSetLayouts = &setLayout;
        VkDescriptorSet set = VK_NULL_HANDLE;
        MORPH_VK_CHECK(vkAllocateDescriptorSets(device, &allocate, &set));
        const VkDeviceSize offset = stride * nextSlot++;
        std::memcpy(static_cast<uint8_t*>(result.mUniforms.mapped()) + offset, &uniforms,
                    sizeof(uniforms));
        writer
            .buffer(set, MORPH_MATERIAL_BINDING_FACTORS, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                    result.mUniforms.get(), offset, sizeof(MaterialUniforms))
            .image(set, MORPH_MATERIAL_BINDING_BASE_COLOR,
                   VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, view,
                   VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, sampler);
        return set;
    };
    MaterialUniforms classic{};
    classic.modes[0] = MORPH_SHADING_CLASSIC;
    const VkDescriptorSet classicSet = addSet(classic, result.mWhite.view(), defaultSampler);

    for (const MorphMesh* mesh : meshes) {
        std::vector<MaterialDraw>& draws = result.mDraws.emplace_back();
        if (!usesMaterials(*mesh, use)) {
            draws.push_back(
                {0, static_cast<uint32_t>(mesh->triangleIndices.size()), classicSet, false, false});
            continue;
        }
        if (use == MaterialUse::SidesOnly) {
            for (const MaterialRange& range : mesh->materialRanges) {
                const bool cullBack = !mesh->materials[range.material].doubleSided;
                draws.push_back({range.firstIndex, range.indexCount, classicSet, false, cullBack});
                result.mAnyCulled = result.mAnyCulled || cullBack;
            }
            continue;
        }
        std::vector<VkDescriptorSet> sets;
        for (const Material& material : mesh->materials) {
            VkImageView view = result.mWhite.view();
            VkSampler sampler = defaultSampler;
            if (material.baseColorTexture && material.baseColorTexture->image) {
                const Texture& texture = *material.baseColorTexture;
                view = result.textureView(context, commands, *texture.image);
                vk::SamplerDesc desc;
                desc.addressU = addressMode(texture.wrapS);
                desc.addressV = addressMode(texture.wrapT);
                desc.magFilter =
                    texture.nearestMagnification ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
                desc.minFilter = texture.nearestMinification ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
                desc.mipmapMode = texture.nearestMinification ? VK_SAMPLER_MIPMAP_MODE_NEAREST
                                                              : VK_SAMPLER_MIPMAP_MODE_LINEAR;
                sampler = result.sampler(device, desc);
            }
            sets.push_back(addSet(uniformsOf(material), view, sampler));
        }
        for (const MaterialRange& range : mesh->materialRanges) {
            const Material& material = mesh->materials[range.material];
            const bool blend = material.alphaMode == AlphaMode::Blend;
            draws.push_back({range.firstIndex, range.indexCount, sets[range.material], blend,
                             !material.doubleSided});
            result.mAnyBlend = result.mAnyBlend || blend;
            result.mAnyCulled = result.mAnyCulled || !material.doubleSided;
        }
    }
    writer.update(device);
    return result;
}

size_t MaterialResources::blendDrawCount(size_t mesh) const {
    size_t count = 0;
    for (const MaterialDraw& draw : mDraws[mesh]) {
        count += draw.blend ? 1 : 0;
    }
    return count;
}

VkImageView MaterialResources::textureView(const vk::Context& context, vk::CommandRunner& commands,
                                           const Image& image) {
    for (const auto& [source, texture] : mTextures) {
        if (source == &image) {
            return texture.view();
        }
    }
    vk::DeviceImage texture = vk::createTexture2D(context, commands, image.width, image.height,
                                                  VK_FORMAT_R8G8B8A8_SRGB, image.rgba, true);
    const VkImageView view = texture.view();
    mTextures.emplace_back(&image, std::move(texture));
    return view;
}

VkSampler MaterialResources::sampler(VkDevice device, const vk::SamplerDesc& desc) {
    for (const auto& [existing, sampler] : mSamplers) {
        if (existing == desc) {
            return sampler.get();
        }
    }
    mSamplers.emplace_back(desc, vk::createSampler(device, desc));
    return mSamplers.back().second.get();
}

}  // namespace morph::render
