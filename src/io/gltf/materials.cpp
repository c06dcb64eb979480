#include "io/gltf/materials.h"

#include <span>
#include <vector>

#include "io/gltf/accessors.h"
#include "io/gltf/resources.h"
#include "io/texture_image.h"

namespace morph::io::gltf {
namespace {

// Sampler enums (§5.26).
constexpr int kNearest = 9728;
constexpr int kLinear = 9729;
constexpr int kNearestMipmapNearest = 9984;
constexpr int kLinearMipmapNearest = 9985;
constexpr int kNearestMipmapLinear = 9986;
constexpr int kLinearMipmapLinear = 9987;
constexpr int kClampToEdge = 33071;
constexpr int kMirroredRepeat = 33648;
constexpr int kRepeat = 10497;

bool inUnitRange(double value) {
    return value >= 0.0 && value <= 1.0;
}

bool checkIndex(Context& ctx, int index, size_t count, const std::string& where, const char* what) {
    if (index < -1 || (index >= 0 && static_cast<size_t>(index) >= count)) {
        return ctx.fail(where + ": UNRESOLVED_REFERENCE: " + what + " " + std::to_string(index) +
                        " does not exist (the file has " + str(count) + ")");
    }
    return true;
}

bool checkSampler(Context& ctx, const tinygltf::Sampler& sampler, const std::string& name) {
    for (const auto& [value, member] :
         {std::pair{sampler.wrapS, "wrapS"}, {sampler.wrapT, "wrapT"}}) {
        if (value != kClampToEdge && value != kMirroredRepeat && value != kRepeat) {
            return ctx.fail(name + "." + member + ": VALUE_NOT_IN_LIST: " + std::to_string(value) +
                            " is not 33071 (CLAMP_TO_EDGE), 33648 (MIRRORED_REPEAT) or 10497 "
                            "(REPEAT)");
        }
    }
    if (sampler.magFilter != -1 && sampler.magFilter != kNearest && sampler.magFilter != kLinear) {
        return ctx.fail(name +
                        ".magFilter: VALUE_NOT_IN_LIST: " + std::to_string(sampler.magFilter) +
                        " is not 9728 (NEAREST) or 9729 (LINEAR)");
    }
    const int min = sampler.minFilter;
    if (min != -1 && min != kNearest && min != kLinear && min != kNearestMipmapNearest &&
        min != kLinearMipmapNearest && min != kNearestMipmapLinear && min != kLinearMipmapLinear) {
        return ctx.fail(name + ".minFilter: VALUE_NOT_IN_LIST: " + std::to_string(min) +
                        " is not a glTF minification filter (9728, 9729, 9984 to 9987)");
    }
    return true;
}

bool checkMaterial(Context& ctx, const tinygltf::Material& material, const std::string& name) {
    const tinygltf::PbrMetallicRoughness& pbr = material.pbrMetallicRoughness;
    const std::string pbrName = name + ".pbrMetallicRoughness";
    if (pbr.baseColorFactor.size() != 4) {
        return ctx.fail(pbrName + ".baseColorFactor: ARRAY_LENGTH_NOT_IN_LIST: " +
                        str(pbr.baseColorFactor.size()) + " numbers; it has 4 (RGBA)");
    }
    for (size_t c = 0; c < 4; ++c) {
        if (!inUnitRange(pbr.baseColorFactor[c])) {
            return ctx.fail(pbrName + ".baseColorFactor[" + str(c) + "]: VALUE_NOT_IN_RANGE: " +
                            formatNumber(pbr.baseColorFactor[c]) + " is not in [0, 1]");
        }
    }
    for (const auto& [value, member] : {std::pair{pbr.metallicFactor, "metallicFactor"},
                                        {pbr.roughnessFactor, "roughnessFactor"}}) {
        if (!inUnitRange(value)) {
            return ctx.fail(pbrName + "." + member +
                            ": VALUE_NOT_IN_RANGE: " + formatNumber(value) + " is not in [0, 1]");
        }
    }
    if (material.alphaMode != "OPAQUE" && material.alphaMode != "MASK" &&
        material.alphaMode != "BLEND") {
        return ctx.fail(name + ".alphaMode: VALUE_NOT_IN_LIST: " + quote(material.alphaMode) +
                        " is not OPAQUE, MASK or BLEND");
    }
    if (!(material.alphaCutoff >= 0.0) || !fitsFloat(material.alphaCutoff)) {
        return ctx.fail(name + ".alphaCutoff: VALUE_NOT_IN_RANGE: " +
                        formatNumber(material.alphaCutoff) + " is not a number >= 0");
    }
    if (pbr.baseColorTexture.texCoord < 0) {
        return ctx.fail(pbrName + ".baseColorTexture.texCoord: VALUE_NOT_IN_RANGE: " +
                        std::to_string(pbr.baseColorTexture.texCoord) + " is negative");
    }
    return checkIndex(ctx, pbr.baseColorTexture.index, ctx.model.textures.size(),
                      pbrName + ".baseColorTexture.index", "texture");
}

// "image 0 (tex.png)": the index and where its bytes are, for messages.
std::string imageLabel(const tinygltf::Image& image, size_t index) {
    std::string where;
    if (!image.uri.empty()) {
        where = quoteEscaped(image.uri.substr(0, image.uri.rfind("data:", 0) == 0 ? 24 : 200));
    } else if (image.bufferView >= 0) {
        where = "bufferView " + std::to_string(image.bufferView);
    } else {
        where = "data: URI";
    }
    if (!image.name.empty() && image.name != image.uri) {
        where += " " + quote(image.name);
    }
    return "image " + str(index) + " (" + where + ")";
}

// Reads and decodes images[index] (bufferView, data: URI or external file), or the copy decoded
// for an earlier primitive.
bool decodeImage(Context& ctx, size_t index, std::shared_ptr<const Image>* out) {
    if (ctx.decodedImages.size() != ctx.model.images.size()) {
        ctx.decodedImages.resize(ctx.model.images.size());
    }
    if (ctx.decodedImages[index]) {
        *out = ctx.decodedImages[index];
        return true;
    }
    const tinygltf::Image& image = ctx.model.images[index];
    const std::string label = imageLabel(image, index);
    if (ctx.resources == nullptr) {
        return ctx.fail(label + ": the asset's images cannot be read");
    }
    std::vector<uint8_t> fileBytes;
    std::span<const uint8_t> bytes;
    std::string mimeType = image.mimeType;
    std::string problem;
    if (image.bufferView >= 0) {
        // §5.17: an image in a buffer view states its mimeType.
        if (image.mimeType.empty()) {
            return ctx.fail(label +
                            ": IMAGE_MIME_TYPE_MISSING: an image in a bufferView needs a "
                            "mimeType (image/png or image/jpeg)");
        }
        const uint8_t* data = nullptr;
        uint64_t length = 0;
        uint64_t stride = 0;
        if (!viewBytes(ctx, image.bufferView, label, &data, &length, &stride)) {
            return false;
        }
        bytes = std::span<const uint8_t>(data, static_cast<size_t>(length));
    } else if (const auto embedded = ctx.resources->embeddedImages.find(static_cast<int>(index));
               embedded != ctx.resources->embeddedImages.end()) {
        // tinygltf leaves mimeType empty for a data: URI that is not image/* or text/plain.
        mimeType = embedded->second.mimeType;
        if (mimeType.empty() || mimeType.rfind("image/", 0) != 0) {
            return ctx.fail(label +
                            ": a data: URI of an image has the media type image/png or "
                            "image/jpeg");
        }
        bytes = embedded->second.bytes;
    } else if (image.uri.rfind("data:", 0) == 0) {
        // What tinygltf does not decode: other media types, or no base64.
        return ctx.fail(label + ": " + quoteEscaped(image.uri.substr(0, image.uri.find(','))) +
                        " is not a base64 data: URI of media type image/png or image/jpeg");
    } else if (!image.uri.empty()) {
        if (!readResource(*ctx.resources, image.uri, &fileBytes, &problem)) {
            return ctx.fail(label + ": " + problem);
        }
        bytes = fileBytes;
    } else {
        return ctx.fail(label + ": it has neither a uri nor a bufferView");
    }
    std::optional<Image> decoded = decodeTextureImage(bytes, mimeType, &problem);
    if (!decoded) {
        return ctx.fail(label + ": " + problem);
    }
    ctx.decodedImages[index] = std::make_shared<const Image>(std::move(*decoded));
    *out = ctx.decodedImages[index];
    return true;
}

TextureWrap wrapMode(int value) {
    return value == kClampToEdge      ? TextureWrap::ClampToEdge
           : value == kMirroredRepeat ? TextureWrap::MirroredRepeat
                                      : TextureWrap::Repeat;
}

// The base colour texture of a material, or nullopt (with a warning) when it cannot apply.
bool baseColorTexture(Context& ctx, const tinygltf::TextureInfo& info, bool hasTexcoord0,
                      const std::string& where, std::optional<Texture>* out) {
    out->reset();
    if (info.index < 0) {
        return true;
    }
    if (info.texCoord != 0) {
        ctx.warn(where + ": baseColorTexture uses TEXCOORD_" + std::to_string(info.texCoord) +
                 "; vkmorph samples TEXCOORD_0 only, so the texture is ignored");
        return true;
    }
    if (!hasTexcoord0) {
        ctx.warn(where +
                 ": baseColorTexture needs TEXCOORD_0, which the primitive lacks; the "
                 "texture is ignored");
        return true;
    }
    const tinygltf::Texture& texture = ctx.model.textures[static_cast<size_t>(info.index)];
    if (texture.source < 0) {
        ctx.warn(where + ": texture " + std::to_string(info.index) +
                 " has no source image (an extension's image format?); the texture is ignored");
        return true;
    }
    Texture result;
    if (!decodeImage(ctx, static_cast<size_t>(texture.source), &result.image)) {
        return false;
    }
    if (texture.sampler >= 0) {
        // §5.26: a texture without a sampler repeats and filters as the client chooses.
        const tinygltf::Sampler& sampler = ctx.model.samplers[static_cast<size_t>(texture.sampler)];
        result.wrapS = wrapMode(sampler.wrapS);
        result.wrapT = wrapMode(sampler.wrapT);
        result.nearestMagnification = sampler.magFilter == kNearest;
        result.nearestMinification = sampler.minFilter == kNearest ||
                                     sampler.minFilter == kNearestMipmapNearest ||
                                     sampler.minFilter == kNearestMipmapLinear;
    }
    *out = std::move(result);
    return true;
}

}  // namespace

bool checkMaterials(Context& ctx) {
    for (size_t s = 0; s < ctx.model.samplers.size(); ++s) {
        if (!checkSampler(ctx, ctx.model.samplers[s], "samplers[" + str(s) + "]")) {
            return false;
        }
    }
    for (size_t t = 0; t < ctx.model.textures.size(); ++t) {
        const tinygltf::Texture& texture = ctx.model.textures[t];
        const std::string name = "textures[" + str(t) + "]";
        if (!checkIndex(ctx, texture.source, ctx.model.images.size(), name + ".source", "image") ||
            !checkIndex(ctx, texture.sampler, ctx.model.samplers.size(), name + ".sampler",
                        "sampler")) {
            return false;
        }
    }
    for (size_t m = 0; m < ctx.model.materials.size(); ++m) {
        if (!checkMaterial(ctx, ctx.model.materials[m], "materials[" + str(m) + "]")) {
            return false;
        }
    }
    return true;
}

bool primitiveMaterial(Context& ctx, int index, bool hasTexcoord0, const std::string& where,
                       Material* out) {
    *out = Material{};
    if (index == -1) {
        return true;
    }
    if (!checkIndex(ctx, index, ctx.model.materials.size(), where + " material", "material")) {
        return false;
    }
    const tinygltf::Material& material = ctx.model.materials[static_cast<size_t>(index)];
    const tinygltf::PbrMetallicRoughness& pbr = material.pbrMetallicRoughness;
    out->name = material.name;
    for (int c = 0; c < 4; ++c) {
        out->baseColorFactor[c] = static_cast<float>(pbr.baseColorFactor[static_cast<size_t>(c)]);
    }
    out->metallicFactor = static_cast<float>(pbr.metallicFactor);
    out->roughnessFactor = static_cast<float>(pbr.roughnessFactor);
    out->alphaMode = material.alphaMode == "MASK"    ? AlphaMode::Mask
                     : material.alphaMode == "BLEND" ? AlphaMode::Blend
                                                     : AlphaMode::Opaque;
    out->alphaCutoff = static_cast<float>(material.alphaCutoff);
    out->doubleSided = material.doubleSided;
    return baseColorTexture(ctx, pbr.baseColorTexture, hasTexcoord0,
                            where + " material " + std::to_string(index), &out->baseColorTexture);
}

}  // namespace morph::io::gltf
