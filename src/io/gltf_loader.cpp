// The glTF reader's entry: the file's bytes through the GLB container, JSON depth and schema
// checks into tinygltf (whose file access goes through the sandbox in gltf/resources.cpp), then
// the tinygltf::Model into an Asset, one object kind per file under gltf/, in the order the kinds
// refer to each other (cut as gltfpack's parsegltf.cpp and Filament's gltfio are).
#include "io/gltf_loader.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <limits>
#include <new>
#include <string_view>
#include <vector>

#include "io/file_read.h"
#include "io/glb_container.h"
#include "io/gltf/animation.h"
#include "io/gltf/context.h"
#include "io/gltf/materials.h"
#include "io/gltf/meshes.h"
#include "io/gltf/nodes.h"
#include "io/gltf/resources.h"
#include "io/gltf/skins.h"
#include "io/gltf_schema.h"
#include "io/json_depth.h"
#include "io/messages.h"

namespace morph::io {
namespace {

namespace fs = std::filesystem;
using gltf::Context;

// Extensions a file may require that change nothing vkmorph reads: materials and texture
// transforms only affect shading, which vkmorph does not take from the file.
bool isIgnorableRequiredExtension(const std::string& name) {
    return name.rfind("KHR_materials_", 0) == 0 || name == "KHR_texture_transform";
}

// Small text helpers for one-line error messages.

// Joins tinygltf's newline-separated messages into one line.
std::string oneLine(std::string_view text) {
    std::string line;
    bool pendingBreak = false;
    for (char c : text) {
        if (c == '\n' || c == '\r') {
            pendingBreak = !line.empty();
            continue;
        }
        if (pendingBreak) {
            line += "; ";
            pendingBreak = false;
        }
        line += c;
    }
    return line;
}

// tinygltf's parse errors, made fit for one line: a data: URI it quotes whole (megabytes for a
// large embedded buffer) is cut to its head, and the two messages that hide the real cause are
// replaced by what the spec requires (glTF 2.0 §5.2 asset.version, §5.10 buffer.byteLength).
std::string tinygltfError(std::string_view err) {
    std::string text = oneLine(err);
    if (text.find("\"asset\" object not found") != std::string::npos) {
        return "asset: UNDEFINED_PROPERTY: the required 'asset' object or its 'version' is "
               "missing (glTF 2.0 5.2)";
    }
    const size_t decode = text.find("Failed to decode 'uri'");
    if (decode != std::string::npos && text.find("for image[", decode) != std::string::npos) {
        return "images: an image's data: URI is not valid base64: " + text;
    }
    if (decode != std::string::npos) {
        return "buffers: BUFFER_BYTE_LENGTH_MISMATCH: a buffer's data: URI is not valid base64 "
               "or does not decode to its declared byteLength";
    }
    if (text.find("Must be equal or less than binary size") != std::string::npos) {
        return "buffers[0].byteLength: BUFFER_BYTE_LENGTH_MISMATCH: " + text;
    }
    if (text.find("primitive indices accessor out of bounds") != std::string::npos) {
        return "meshes: UNRESOLVED_REFERENCE: " + text;
    }
    if (text.find("GLB with empty BIN chunk") != std::string::npos) {
        return "buffers[0]: BUFFER_MISSING_GLB_DATA: the buffer has no uri, and the GLB has no "
               "BIN chunk";
    }
    // nlohmann's exceptions, which tinygltf passes on, and tinygltf's own checks of the root.
    if (text.find("[json.exception.") != std::string::npos ||
        text.find("Root element is not a JSON object") != std::string::npos ||
        text.find("JSON string too short") != std::string::npos) {
        text = "INVALID_JSON: " + text;
    }
    constexpr size_t kMaxLength = 400;
    for (size_t at = text.find("data:"); at != std::string::npos; at = text.find("data:", at + 1)) {
        const size_t end = text.find_first_of(" '\"", at);
        const size_t length = (end == std::string::npos ? text.size() : end) - at;
        if (length > 48) {
            text.replace(at + 40, length - 40, "...(" + std::to_string(length) + " bytes)");
        }
    }
    if (text.size() > kMaxLength) {
        text = text.substr(0, kMaxLength) + "...";
    }
    return text;
}

// Splits tinygltf's warning text into lines, dropping empty ones.
std::vector<std::string> splitLines(std::string_view text) {
    std::vector<std::string> lines;
    size_t begin = 0;
    while (begin <= text.size()) {
        size_t end = text.find_first_of("\r\n", begin);
        if (end == std::string_view::npos) {
            end = text.size();
        }
        if (end > begin) {
            lines.emplace_back(text.substr(begin, end - begin));
        }
        begin = end + 1;
    }
    return lines;
}

// Asset (§5.2): a minVersion above version contradicts itself, but version decides.
bool checkAsset(Context& ctx) {
    const std::string& version = ctx.model.asset.version;
    const std::string& minVersion = ctx.model.asset.minVersion;
    const auto minor = [](const std::string& v) {
        const size_t dot = v.find('.');
        return dot == std::string::npos ? std::string() : v.substr(dot + 1);
    };
    if (!minVersion.empty() && minVersion.rfind("2.", 0) == 0 && version.rfind("2.", 0) == 0) {
        const std::string a = minor(minVersion);
        const std::string b = minor(version);
        const bool greater = a.size() != b.size() ? a.size() > b.size() : a > b;
        if (greater &&
            !ctx.recoverable(
                "asset.minVersion", "ASSET_MIN_VERSION_GREATER_THAN_VERSION",
                quoteEscaped(minVersion) + " is greater than version " + quoteEscaped(version))) {
            return false;
        }
    }
    return true;
}

// Extensions (§3.12): a required one that vkmorph cannot honour makes the file unreadable,
// since its data is only meaningful through it (Draco and meshopt replace the buffers).
bool checkExtensions(Context& ctx) {
    ctx.asset.extensionsUsed = ctx.model.extensionsUsed;
    ctx.asset.extensionsRequired = ctx.model.extensionsRequired;
    for (const std::string& name : ctx.model.extensionsRequired) {
        if (name == "KHR_mesh_quantization") {
            continue;  // decoded: every integer component type is read (readComponent)
        }
        if (isIgnorableRequiredExtension(name)) {
            ctx.warn("requires extension " + name +
                     ", which only affects materials; ignored (vkmorph draws geometry only)");
            continue;
        }
        return ctx.fail("requires extension " + name + ", which vkmorph cannot decode");
    }
    for (const std::string& name : ctx.model.extensionsRequired) {
        if (std::find(ctx.model.extensionsUsed.begin(), ctx.model.extensionsUsed.end(), name) ==
                ctx.model.extensionsUsed.end() &&
            !ctx.recoverable("extensionsRequired", "UNUSED_EXTENSION_REQUIRED",
                             name + " is required but not in extensionsUsed")) {
            return false;
        }
    }
    for (const std::string& name : ctx.model.extensionsUsed) {
        const bool required =
            std::find(ctx.model.extensionsRequired.begin(), ctx.model.extensionsRequired.end(),
                      name) != ctx.model.extensionsRequired.end();
        if (!required &&
            (name == "KHR_draco_mesh_compression" || name == "EXT_meshopt_compression")) {
            ctx.warn("uses extension " + name +
                     ", which vkmorph cannot decode; reading the uncompressed fallback data");
        }
    }
    return true;
}

// tinygltf takes 32-bit lengths (and GLB's length field is 32 bits, §4.3.2), hence the
// second bound on top of the caller's.
uint64_t maxInputBytes(const GltfLimits& limits) {
    return std::min<uint64_t>(limits.maxFileBytes, std::numeric_limits<uint32_t>::max());
}

// Parses the file's bytes; `path` names it in messages and anchors external resources. On
// failure returns false with *error set to the whole message (the file name, then the
// problem).
bool parseBytes(std::string_view text, const fs::path& path, const GltfLimits& limits, Asset* asset,
                std::string* error) {
    const auto fail = [&](const std::string& problem) {
        *error = path.string() + ": " + problem;
        return false;
    };
    // Checked here too, so in-memory input is held to the same bound as a file.
    if (text.size() > maxInputBytes(limits)) {
        return fail("the file is " + str(text.size()) + " bytes, over the limit of " +
                    str(maxInputBytes(limits)));
    }
    if (text.empty()) {
        return fail("is empty");
    }
    const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
    const size_t size = text.size();

    tinygltf::TinyGLTF loader;
    gltf::ResourceGuard guard;
    std::string problem;
    if (!gltf::guardResources(path, limits.maxFileBytes, &guard, &loader, &problem)) {
        return fail(problem);
    }
    const std::string baseDir = guard.folder.string();

    // The file is read once (size-checked above) and handed to tinygltf from memory,
    // instead of through LoadBinaryFromFile / LoadASCIIFromFile: the GLB magic decides the
    // format (§4.4), which is more robust than the extension. A GLB's container is checked
    // first, and tinygltf gets it in the canonical layout (header, JSON, BIN) that it
    // understands.
    tinygltf::Model model;
    std::string err;
    std::string warn;
    const bool binary = size >= 4 && std::memcmp(bytes, "glTF", 4) == 0;
    std::string_view json = text;
    size_t jsonOffset = 0;
    std::optional<GlbChunks> chunks;
    std::string repacked;
    if (binary) {
        chunks = readGlbContainer(text, &problem);
        if (!chunks) {
            return fail(problem);
        }
        for (const std::string& line : chunks->warnings) {
            asset->warnings.push_back(line);
        }
        json = chunks->json;
        jsonOffset = chunks->jsonOffset;
        if (!chunks->canonical) {
            repacked = packGlb(chunks->json, chunks->bin);
        }
    }
    // Before tinygltf, whose JSON reader recurses once per nesting level.
    if (const auto deep = findJsonTooDeep(json, limits.maxJsonDepth)) {
        return fail((deep->location.empty() ? std::string("top level") : deep->location) +
                    ": INVALID_JSON: nested more than " + str(limits.maxJsonDepth) +
                    " levels deep (at byte " + str(jsonOffset + deep->byteOffset) + ")");
    }
    // What tinygltf reads without a word: negative or fractional offsets, counts and
    // indices (it keeps the default instead).
    if (const auto bad = findGltfSchemaProblem(json)) {
        return fail(*bad);
    }
    const std::string_view container = repacked.empty() ? text : std::string_view(repacked);
    const auto length = static_cast<unsigned int>(binary ? container.size() : size);
    const bool ok =
        binary ? loader.LoadBinaryFromMemory(
                     &model, &err, &warn, reinterpret_cast<const unsigned char*>(container.data()),
                     length, baseDir)
               : loader.LoadASCIIFromString(&model, &err, &warn, text.data(), length, baseDir);
    if (!guard.rejection.empty()) {
        return fail(guard.rejection);
    }
    if (!ok) {
        return fail(err.empty() ? std::string("tinygltf could not parse the file")
                                : tinygltfError(err));
    }
    // A loader must refuse a major version it does not know (glTF 2.0 5.2: asset.version is
    // "<major>.<minor>", and minVersion, when present, is the least a loader must support).
    const std::string& version =
        model.asset.minVersion.empty() ? model.asset.version : model.asset.minVersion;
    if (version.rfind("2.", 0) != 0) {
        return fail(
            "asset." + std::string(model.asset.minVersion.empty() ? "version" : "minVersion") +
            ": UNKNOWN_ASSET_MAJOR_VERSION: " + quoteEscaped(version) + "; vkmorph reads glTF 2.x");
    }
    // tinygltf reports what it dropped while still succeeding (a channel without a target
    // node, a primitive without attributes) in err; those become warnings.
    for (const std::string& line : splitLines(err)) {
        asset->warnings.push_back("tinygltf: " + line);
    }
    for (const std::string& line : splitLines(warn)) {
        asset->warnings.push_back("tinygltf: " + line);
    }

    std::optional<uint64_t> glbBinBytes;
    if (chunks) {
        glbBinBytes = chunks->bin ? chunks->bin->size() : 0;
    }
    gltf::Context ctx{model, limits, *asset, {}, {}};
    ctx.resources = &guard;
    // In dependency order: nodes refer to meshes, skins to nodes and meshes, animations to
    // nodes and meshes.
    const bool converted = checkAsset(ctx) && checkExtensions(ctx) &&
                           gltf::checkBuffers(ctx, glbBinBytes) && gltf::checkMaterials(ctx) &&
                           gltf::convertMeshes(ctx) && gltf::convertCameras(ctx) &&
                           gltf::convertNodes(ctx) && gltf::convertSkins(ctx) &&
                           gltf::convertScenes(ctx) && gltf::convertAnimations(ctx);
    if (!converted) {
        return fail(ctx.problem);
    }
    return true;
}

// Reads the file (the shared bounded reader checks the size before reading), then parses
// it.
bool loadFile(const fs::path& path, const GltfLimits& limits, Asset* asset, std::string* error) {
    const std::optional<std::string> text = readFileBounded(path, maxInputBytes(limits), error);
    if (!text) {
        return false;
    }
    return parseBytes(*text, path, limits, asset, error);
}

// loadGltf and parseGltf share this: `load` fills the asset or the message, and whatever it
// throws (tinygltf and the standard library may throw, bad_alloc above all) becomes an
// error, so nothing escapes.
template <typename Load>
std::optional<Asset> guardedLoad(const fs::path& path, std::string* error, Load&& load) {
    std::string message;
    try {
        Asset asset;
        if (load(&asset, &message)) {
            return asset;
        }
    } catch (const std::bad_alloc&) {
        message = path.string() + ": out of memory";
    } catch (const std::exception& e) {
        message = path.string() + ": " + e.what();
    } catch (...) {
        message = path.string() + ": unexpected failure";
    }
    if (error != nullptr) {
        try {
            *error = oneLine(message);
        } catch (...) {
            error->clear();
        }
    }
    return std::nullopt;
}

}  // namespace

std::optional<Asset> loadGltf(const std::filesystem::path& path, std::string* error,
                              const GltfLimits& limits) {
    return guardedLoad(path, error, [&](Asset* asset, std::string* message) {
        return loadFile(path, limits, asset, message);
    });
}

std::optional<Asset> parseGltf(std::string_view bytes, const std::filesystem::path& path,
                               std::string* error, const GltfLimits& limits) {
    return guardedLoad(path, error, [&](Asset* asset, std::string* message) {
        return parseBytes(bytes, path, limits, asset, message);
    });
}

}  // namespace morph::io
