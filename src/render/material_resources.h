// The GPU side of the meshes' materials: every base-colour texture uploaded once per distinct
// image (sRGB, mipmapped where the format blits with a linear filter), one sampler per distinct
// way of sampling, a 1x1 white texture for untextured materials, and one descriptor set (set 1,
// MORPH_SET_MATERIAL) per material holding its factors and its texture. A mesh without
// materials, and every mesh when materials are off, is drawn with the classic set instead.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/image.h"

namespace morph::render {

// One run of a mesh's index buffer drawn with one material.
struct MaterialDraw {
    uint32_t firstIndex = 0;
    uint32_t indexCount = 0;
    VkDescriptorSet set = VK_NULL_HANDLE;  // set 1 for this run (freed with the pool)
    bool blend = false;     // alphaMode BLEND: drawn after every opaque run, back to front
    bool cullBack = false;  // single-sided: back faces culled
};

// What the renderer takes from the meshes' materials.
enum class MaterialUse {
    Off,        // every mesh classic, both sides drawn (--no-materials)
    SidesOnly,  // the shading views: the classic set, but each material's culling, so a view
                // shows the faces the lit picture shows (glTF 3.9.5, doubleSided)
    Full,       // every material: factors, texture, alpha mode and culling
};

class MaterialResources {
public:
    MaterialResources() = default;
    // `meshes` are the distinct meshes the renderer draws, in its order; a mesh without
    // materials draws classic, both sides, whatever `use` says. Fails with one line for a
    // texture the device cannot hold or an image whose pixels do not match its size.
    static std::optional<MaterialResources> create(const vk::Context& context,
                                                   vk::CommandRunner& commands,
                                                   std::span<const MorphMesh* const> meshes,
                                                   MaterialUse use, std::string* error);

    VkDescriptorSetLayout setLayout() const { return mSetLayout.get(); }
    // The runs of distinct mesh `mesh`, covering its index buffer in order.
    std::span<const MaterialDraw> draws(size_t mesh) const { return mDraws[mesh]; }
    bool anyBlend() const { return mAnyBlend; }
    bool anyCulled() const { return mAnyCulled; }
    size_t blendDrawCount(size_t mesh) const;

private:
    VkImageView textureView(const vk::Context& context, vk::CommandRunner& commands,
                            const Image& image);
    VkSampler sampler(VkDevice device, const vk::SamplerDesc& desc);

    std::vector<std::pair<const Image*, vk::DeviceImage>> mTextures;
    std::vector<std::pair<vk::SamplerDesc, vk::Sampler>> mSamplers;
    vk::DeviceImage mWhite;
    vk::Buffer mUniforms;  // every material's MaterialUniforms, each at an aligned offset
    vk::DescriptorSetLayout mSetLayout;
    vk::DescriptorPool mPool;
    std::vector<std::vector<MaterialDraw>> mDraws;
    bool mAnyBlend = false;
    bool mAnyCulled = false;
};

}  // namespace morph::render
