#include "io/gltf_loader.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <new>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

// tinygltf's implementation lives in tinygltf_impl.cpp; this is only its interface.
#include "io/tinygltf_include.h"

#include "core/morph.h"
#include "io/file_read.h"
#include "io/glb_container.h"
#include "io/gltf_schema.h"
#include "io/json_depth.h"

namespace morph::io {
namespace {

namespace fs = std::filesystem;

// Component types, glTF 2.0 spec §3.6.2.2 "Accessor Data Types".
constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE;
constexpr int kUnsignedByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT;
constexpr int kUnsignedShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kUnsignedInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

}  // namespace

uint32_t gltfComponentSize(int componentType) {
    switch (componentType) {
        case kByte:
        case kUnsignedByte:
            return 1;
        case kShort:
        case kUnsignedShort:
            return 2;
        case kUnsignedInt:
        case kFloat:
            return 4;
        default:
            return 0;  // INT (5124) and DOUBLE are not glTF 2.0 component types
    }
}

namespace {

constexpr uint64_t kMaxU64 = std::numeric_limits<uint64_t>::max();

// MorphMesh indexes vertices with uint32_t, whatever GltfLimits says.
constexpr uint64_t kMaxIndexableVertices = std::numeric_limits<uint32_t>::max();

// Extensions a file may require that change nothing vkmorph reads: materials and texture
// transforms only affect shading, which vkmorph does not take from the file.
bool isIgnorableRequiredExtension(const std::string& name) {
    return name.rfind("KHR_materials_", 0) == 0 || name == "KHR_texture_transform";
}

// ---------------------------------------------------------------------------------------------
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

// Renders a URI for an error message: quoted, cut short, control characters escaped, so that a
// hostile URI cannot break the one-line error or turn it into a megabyte.
std::string quoteUri(std::string_view uri) {
    constexpr size_t kMaxShown = 80;
    std::string text = "'";
    for (size_t i = 0; i < uri.size() && i < kMaxShown; ++i) {
        const auto c = static_cast<unsigned char>(uri[i]);
        if (c < 0x20 || c == 0x7f) {
            static constexpr char kHex[] = "0123456789abcdef";
            text += "\\x";
            text += kHex[c >> 4];
            text += kHex[c & 0xf];
        } else {
            text += static_cast<char>(c);
        }
    }
    if (uri.size() > kMaxShown) {
        text += "...";
    }
    text += "'";
    return text;
}

std::string str(uint64_t value) {
    return std::to_string(value);
}

// ---------------------------------------------------------------------------------------------
// Overflow-safe arithmetic: offsets, counts and strides come straight from the file, so
// a * b + c must not wrap before it is compared with a buffer length.

bool checkedMulAdd(uint64_t a, uint64_t b, uint64_t c, uint64_t* out) {
    if (b != 0 && a > (kMaxU64 - c) / b) {
        return false;
    }
    *out = a * b + c;
    return true;
}

bool checkedAdd(uint64_t a, uint64_t b, uint64_t* out) {
    if (a > kMaxU64 - b) {
        return false;
    }
    *out = a + b;
    return true;
}

// ---------------------------------------------------------------------------------------------
// External resources (CVE-2022-3008 and friends): tinygltf resolves a buffer URI by joining it
// to the base directory and asking these callbacks. They refuse everything that is not a
// relative path to a regular file inside the asset's own folder, after resolving symbolic
// links, so a file cannot make vkmorph read /etc/passwd or ~/.ssh through its buffers.

struct ResourceGuard {
    fs::path folder;     // the asset's folder, canonical
    std::string prefix;  // folder as tinygltf joins it, ending in '/'
    uint64_t maxFileBytes = 0;
    std::string rejection;  // the first refusal, reported instead of tinygltf's "not found"

    void reject(std::string_view uri, std::string_view why) {
        if (rejection.empty()) {
            rejection = "external resource " + quoteUri(uri) + ": " + std::string(why) +
                        "; resources must lie in the asset's folder";
        }
    }
};

bool hasUriScheme(std::string_view uri) {
    // RFC 3986 §3.1: scheme = ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":". A relative
    // reference cannot start like this (§4.2), so this also catches Windows drive letters.
    if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0]))) {
        return false;
    }
    for (size_t i = 1; i < uri.size(); ++i) {
        const auto c = static_cast<unsigned char>(uri[i]);
        if (c == ':') {
            return true;
        }
        if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') {
            return false;
        }
    }
    return false;
}

bool startsWithNoCase(std::string_view text, std::string_view prefix) {
    if (text.size() < prefix.size()) {
        return false;
    }
    for (size_t i = 0; i < prefix.size(); ++i) {
        if (std::tolower(static_cast<unsigned char>(text[i])) !=
            std::tolower(static_cast<unsigned char>(prefix[i]))) {
            return false;
        }
    }
    return true;
}

bool hasDotDotComponent(std::string_view uri) {
    size_t begin = 0;
    while (begin <= uri.size()) {
        size_t end = uri.find_first_of("/\\", begin);
        if (end == std::string_view::npos) {
            end = uri.size();
        }
        if (uri.substr(begin, end - begin) == "..") {
            return true;
        }
        begin = end + 1;
    }
    return false;
}

// True when `path` is `folder` or lies below it; both canonical.
bool isInside(const fs::path& folder, const fs::path& path) {
    auto p = path.begin();
    for (auto f = folder.begin(); f != folder.end(); ++f, ++p) {
        if (f->empty()) {
            continue;  // a trailing separator yields an empty last element
        }
        if (p == path.end() || *p != *f) {
            return false;
        }
    }
    return true;
}

// Maps the path tinygltf built (base dir + '/' + percent-decoded URI) back to the URI and checks
// it. Returns false without a refusal for paths that are not ours to judge: tinygltf also tries
// "./uri" (the working directory) after the base directory, which must simply not be found.
bool resolveResource(ResourceGuard& guard, const std::string& joined, fs::path* resolved) {
    if (joined.compare(0, guard.prefix.size(), guard.prefix) != 0) {
        return false;
    }
    const std::string_view uri = std::string_view(joined).substr(guard.prefix.size());
    if (uri.empty()) {
        return false;
    }
    if (uri.find('\0') != std::string_view::npos) {
        guard.reject(uri, "a NUL byte is not allowed");
        return false;
    }
    if (startsWithNoCase(uri, "file:")) {
        guard.reject(uri, "file: URIs are not allowed (use a relative path)");
        return false;
    }
    if (hasUriScheme(uri)) {
        guard.reject(uri, "only relative paths and base64 data: URIs are supported");
        return false;
    }
    if (uri[0] == '/' || uri[0] == '\\') {
        guard.reject(uri, "absolute paths are not allowed");
        return false;
    }
    if (hasDotDotComponent(uri)) {
        guard.reject(uri, "'..' path components are not allowed");
        return false;
    }
    std::error_code ec;
    const fs::path candidate = fs::weakly_canonical(guard.folder / fs::path(std::string(uri)), ec);
    if (ec) {
        return false;
    }
    if (!isInside(guard.folder, candidate)) {
        guard.reject(uri, "it resolves (through a symbolic link) outside the asset's folder");
        return false;
    }
    *resolved = candidate;
    return true;
}

bool guardedFileExists(const std::string& path, void* userData) {
    auto& guard = *static_cast<ResourceGuard*>(userData);
    fs::path resolved;
    if (!resolveResource(guard, path, &resolved)) {
        return false;
    }
    std::error_code ec;
    return fs::is_regular_file(resolved, ec);
}

// Never wordexp (the CVE): glTF URIs are not shell words. Paths are used as given.
std::string guardedExpandFilePath(const std::string& path, void*) {
    return path;
}

bool guardedReadWholeFile(std::vector<unsigned char>* out, std::string* err,
                          const std::string& path, void* userData) {
    auto& guard = *static_cast<ResourceGuard*>(userData);
    fs::path resolved;
    if (!resolveResource(guard, path, &resolved)) {
        *err = "refused";
        return false;
    }
    // Size first (stat), so a huge or endless file is never read.
    std::error_code ec;
    const uint64_t size = fs::file_size(resolved, ec);
    if (ec) {
        *err = ec.message();
        return false;
    }
    if (size > guard.maxFileBytes) {
        if (guard.rejection.empty()) {
            guard.rejection = "external resource " +
                              quoteUri(std::string_view(path).substr(guard.prefix.size())) +
                              " is " + str(size) + " bytes, more than the limit of " +
                              str(guard.maxFileBytes);
        }
        *err = "too large";
        return false;
    }
    std::ifstream in(resolved, std::ios::binary);
    if (!in) {
        *err = "cannot open";
        return false;
    }
    out->resize(static_cast<size_t>(size));
    if (size > 0) {
        in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size));
        if (static_cast<uint64_t>(in.gcount()) != size) {
            *err = "short read";
            return false;
        }
    }
    return true;
}

bool refuseWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                          void*) {
    *err = "vkmorph never writes glTF files";
    return false;
}

// Images are never decoded: vkmorph draws geometry only. tinygltf insists on a loader for
// images stored in buffer views; this one accepts them without touching the bytes.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
    return true;
}

// ---------------------------------------------------------------------------------------------
// Accessor decoding (glTF 2.0 spec §3.6.2 "Accessors").

const char* componentName(int componentType) {
    switch (componentType) {
        case kByte:
            return "BYTE";
        case kUnsignedByte:
            return "UNSIGNED_BYTE";
        case kShort:
            return "SHORT";
        case kUnsignedShort:
            return "UNSIGNED_SHORT";
        case kUnsignedInt:
            return "UNSIGNED_INT";
        case kFloat:
            return "FLOAT";
        default:
            return "an unknown component type";
    }
}

// Components of the vector types. Matrices are only used by skins, which vkmorph skips, and
// would need the column padding rules of §3.6.2.4, so they are not decoded.
uint32_t typeComponents(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        default:
            return 0;
    }
}

const char* typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return "SCALAR";
        case TINYGLTF_TYPE_VEC2:
            return "VEC2";
        case TINYGLTF_TYPE_VEC3:
            return "VEC3";
        case TINYGLTF_TYPE_VEC4:
            return "VEC4";
        case TINYGLTF_TYPE_MAT2:
            return "MAT2";
        case TINYGLTF_TYPE_MAT3:
            return "MAT3";
        case TINYGLTF_TYPE_MAT4:
            return "MAT4";
        default:
            return "an unknown type";
    }
}

// glTF buffer data is little-endian (§3.6.2.2); assembling bytes explicitly
// is correct on any host and needs no alignment.
uint32_t readLittleEndian(const uint8_t* p, uint32_t size) {
    uint32_t value = 0;
    for (uint32_t i = 0; i < size; ++i) {
        value |= uint32_t{p[i]} << (8 * i);
    }
    return value;
}

uint32_t readUnsigned(const uint8_t* p, int componentType) {
    return readLittleEndian(p, gltfComponentSize(componentType));
}

// One component as float. Normalized integers follow the spec's table (§3.11 "Animations",
// also used for KHR_mesh_quantization): signed max(c / (2^(n-1) - 1), -1), unsigned
// c / (2^n - 1). Unnormalized integers are their value: KHR_mesh_quantization puts the
// dequantization scale in the node transform, which the evaluator applies.
float readComponent(const uint8_t* p, int componentType, bool normalized) {
    switch (componentType) {
        case kByte: {
            const auto c = static_cast<int8_t>(p[0]);
            return normalized ? static_cast<float>(std::max(c / 127.0, -1.0))
                              : static_cast<float>(c);
        }
        case kUnsignedByte:
            return normalized ? static_cast<float>(p[0] / 255.0) : static_cast<float>(p[0]);
        case kShort: {
            const auto c = static_cast<int16_t>(static_cast<uint16_t>(readLittleEndian(p, 2)));
            return normalized ? static_cast<float>(std::max(c / 32767.0, -1.0))
                              : static_cast<float>(c);
        }
        case kUnsignedShort: {
            const uint32_t c = readLittleEndian(p, 2);
            return normalized ? static_cast<float>(c / 65535.0) : static_cast<float>(c);
        }
        case kUnsignedInt:
            return static_cast<float>(readLittleEndian(p, 4));
        default:
            return std::bit_cast<float>(readLittleEndian(p, 4));
    }
}

// Where an accessor's bytes are, after every offset and length has been checked.
struct AccessorLayout {
    const uint8_t* data = nullptr;  // element 0, or null: zeros (§5.1 accessor.bufferView)
    uint64_t stride = 0;
    uint64_t count = 0;
    uint32_t components = 0;
    uint32_t componentSize = 0;
    int componentType = 0;
    bool normalized = false;
    // Sparse substitution (§3.6.2.3 "Sparse Accessors"): indices validated strictly increasing
    // and below count; values tightly packed, one element each.
    uint64_t sparseCount = 0;
    const uint8_t* sparseIndices = nullptr;
    int sparseIndexType = 0;
    const uint8_t* sparseValues = nullptr;
};

// Decodes a laid-out accessor, `convert` turning one component's bytes into a T.
template <typename T, typename Convert>
void readAccessor(const AccessorLayout& layout, Convert convert, std::vector<T>* out) {
    const uint32_t components = layout.components;
    out->assign(static_cast<size_t>(layout.count * components), T{});
    if (layout.data != nullptr) {
        for (uint64_t i = 0; i < layout.count; ++i) {
            const uint8_t* element = layout.data + i * layout.stride;
            for (uint32_t c = 0; c < components; ++c) {
                (*out)[i * components + c] = convert(element + c * layout.componentSize);
            }
        }
    }
    const uint32_t indexSize = gltfComponentSize(layout.sparseIndexType);
    const uint64_t elementSize = uint64_t{components} * layout.componentSize;
    for (uint64_t s = 0; s < layout.sparseCount; ++s) {
        const uint64_t target =
            readUnsigned(layout.sparseIndices + s * indexSize, layout.sparseIndexType);
        const uint8_t* element = layout.sparseValues + s * elementSize;
        for (uint32_t c = 0; c < components; ++c) {
            (*out)[target * components + c] = convert(element + c * layout.componentSize);
        }
    }
}

// The accessor types an attribute accepts: `type`, or `otherType` (COLOR is VEC3 or VEC4).
struct VectorShape {
    int type;
    int otherType;
};
constexpr VectorShape kVec2{TINYGLTF_TYPE_VEC2, TINYGLTF_TYPE_VEC2};
constexpr VectorShape kVec3{TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC3};
constexpr VectorShape kVec4{TINYGLTF_TYPE_VEC4, TINYGLTF_TYPE_VEC4};
constexpr VectorShape kVec3Or4{TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4};

struct FloatData {
    std::vector<float> values;
    uint32_t components = 0;
    uint64_t count = 0;
};

// ---------------------------------------------------------------------------------------------

// True when `value` survives the cast to float: finite, and within float32's range (a double
// such as 3.5e38 is finite but becomes infinity as a float).
bool fitsFloat(double value) {
    return std::isfinite(value) && std::abs(value) <= std::numeric_limits<float>::max();
}

// Shortest round-trip form of a double for messages: "3.5e+38", "0.25".
std::string number(double value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
    return std::string(buffer, result.ec == std::errc() ? result.ptr : buffer);
}

// How far a quaternion's length may be from 1 before it is a validator error: well above the
// rounding of a float quaternion written with 6 or more digits, well below any real mistake.
constexpr double kUnitLengthTolerance = 0.005;

class Converter {
public:
    // glbBinBytes: the GLB's BIN chunk length (0 without one), or nullopt for a .gltf file.
    Converter(const tinygltf::Model& model, const GltfLimits& limits,
              std::optional<uint64_t> glbBinBytes, Asset* asset)
        : mModel(model), mLimits(limits), mGlbBinBytes(glbBinBytes), mAsset(*asset) {}

    // Fills the asset; on failure returns false with problem() naming the object.
    bool run() {
        return checkAsset() && checkExtensions() && checkBuffers() && convertMeshes() &&
               convertNodes() && convertScenes() && convertAnimations();
    }

    const std::string& problem() const { return mProblem; }

private:
    bool fail(std::string problem) {
        mProblem = std::move(problem);
        return false;
    }

    void warn(std::string warning) { mAsset.warnings.push_back(std::move(warning)); }

    // A validator error that still leaves exactly one reading of the file (docs/GLTF.md,
    // "recoverable"): a warning naming the code, or with GltfLimits::strict a fatal error.
    // Returns false when it failed.
    bool recoverable(const std::string& where, const char* code, const std::string& problem) {
        std::string text = where + ": " + code + ": " + problem;
        if (mLimits.strict) {
            return fail(std::move(text) + " (an error with strict)");
        }
        warn(std::move(text));
        return true;
    }

    // -----------------------------------------------------------------------------------------
    // Asset (§5.2): a minVersion above version contradicts itself, but version decides.
    bool checkAsset() {
        const std::string& version = mModel.asset.version;
        const std::string& minVersion = mModel.asset.minVersion;
        const auto minor = [](const std::string& v) {
            const size_t dot = v.find('.');
            return dot == std::string::npos ? std::string() : v.substr(dot + 1);
        };
        if (!minVersion.empty() && minVersion.rfind("2.", 0) == 0 && version.rfind("2.", 0) == 0) {
            const std::string a = minor(minVersion);
            const std::string b = minor(version);
            const bool greater = a.size() != b.size() ? a.size() > b.size() : a > b;
            if (greater &&
                !recoverable(
                    "asset.minVersion", "ASSET_MIN_VERSION_GREATER_THAN_VERSION",
                    quoteUri(minVersion) + " is greater than version " + quoteUri(version))) {
                return false;
            }
        }
        return true;
    }

    // -----------------------------------------------------------------------------------------
    // Buffers in a GLB (§4.4.3.3): only buffers[0] may be the BIN chunk, which may be longer than
    // its byteLength by the padding to 4 bytes and no more.
    bool checkBuffers() {
        for (size_t b = 0; b < mModel.buffers.size(); ++b) {
            const tinygltf::Buffer& buffer = mModel.buffers[b];
            const std::string name = "buffers[" + str(b) + "]";
            // §5.10: a buffer's data: URI has one of these two media types; tinygltf also
            // decodes image/* and text/plain ones, whose bytes are still what they are.
            if (startsWithNoCase(buffer.uri, "data:") &&
                !startsWithNoCase(buffer.uri, "data:application/octet-stream;") &&
                !startsWithNoCase(buffer.uri, "data:application/gltf-buffer;") &&
                !recoverable(name + ".uri", "BUFFER_DATA_URI_MIME_TYPE_INVALID",
                             quoteUri(buffer.uri.substr(0, buffer.uri.find(';'))) +
                                 " is not application/octet-stream or application/gltf-buffer")) {
                return false;
            }
            if (!mGlbBinBytes || !buffer.uri.empty()) {
                continue;
            }
            if (b > 0) {
                return fail(name +
                            ": BUFFER_MISSING_GLB_DATA: has no uri, but only buffers[0] can "
                            "refer to the GLB's BIN chunk");
            }
            if (*mGlbBinBytes > buffer.data.size() + 3 &&
                !recoverable(name, "BUFFER_GLB_CHUNK_TOO_BIG",
                             "the BIN chunk is " + str(*mGlbBinBytes) +
                                 " bytes, more than byteLength " + str(buffer.data.size()) +
                                 " and up to 3 bytes of padding")) {
                return false;
            }
        }
        return true;
    }

    // -----------------------------------------------------------------------------------------
    // Extensions (§3.12): a required one that vkmorph cannot honour makes the file unreadable,
    // since its data is only meaningful through it (Draco and meshopt replace the buffers).
    bool checkExtensions() {
        mAsset.extensionsUsed = mModel.extensionsUsed;
        mAsset.extensionsRequired = mModel.extensionsRequired;
        for (const std::string& name : mModel.extensionsRequired) {
            if (name == "KHR_mesh_quantization") {
                continue;  // decoded: every integer component type is read (readComponent)
            }
            if (isIgnorableRequiredExtension(name)) {
                warn("requires extension " + name +
                     ", which only affects materials; ignored (vkmorph draws geometry only)");
                continue;
            }
            return fail("requires extension " + name + ", which vkmorph cannot decode");
        }
        for (const std::string& name : mModel.extensionsRequired) {
            if (std::find(mModel.extensionsUsed.begin(), mModel.extensionsUsed.end(), name) ==
                    mModel.extensionsUsed.end() &&
                !recoverable("extensionsRequired", "UNUSED_EXTENSION_REQUIRED",
                             name + " is required but not in extensionsUsed")) {
                return false;
            }
        }
        for (const std::string& name : mModel.extensionsUsed) {
            const bool required =
                std::find(mModel.extensionsRequired.begin(), mModel.extensionsRequired.end(),
                          name) != mModel.extensionsRequired.end();
            if (!required &&
                (name == "KHR_draco_mesh_compression" || name == "EXT_meshopt_compression")) {
                warn("uses extension " + name +
                     ", which vkmorph cannot decode; reading the uncompressed fallback data");
            }
        }
        if (!mModel.skins.empty()) {
            warn("skins are not applied");
        }
        if (!mModel.cameras.empty()) {
            warn("cameras are ignored (vkmorph frames the scene itself)");
        }
        return true;
    }

    // -----------------------------------------------------------------------------------------
    // Accessors.

    bool checkAccessorIndex(int index, const std::string& user) {
        if (index < 0 || static_cast<size_t>(index) >= mModel.accessors.size()) {
            return fail(user + ": UNRESOLVED_REFERENCE: refers to accessor " +
                        std::to_string(index) + ", but the file has " +
                        str(mModel.accessors.size()) + " accessors");
        }
        return true;
    }

    // The bytes of a buffer view, checked against its buffer.
    bool viewBytes(int viewIndex, const std::string& user, const uint8_t** data, uint64_t* length,
                   uint64_t* stride) {
        if (viewIndex < 0 || static_cast<size_t>(viewIndex) >= mModel.bufferViews.size()) {
            return fail(user + ": UNRESOLVED_REFERENCE: bufferView " + std::to_string(viewIndex) +
                        " does not exist (the file has " + str(mModel.bufferViews.size()) + ")");
        }
        const tinygltf::BufferView& view = mModel.bufferViews[static_cast<size_t>(viewIndex)];
        const std::string name = "bufferView " + std::to_string(viewIndex);
        if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= mModel.buffers.size()) {
            return fail(name + ": UNRESOLVED_REFERENCE: buffer " + std::to_string(view.buffer) +
                        " does not exist (the file has " + str(mModel.buffers.size()) + ")");
        }
        const tinygltf::Buffer& buffer = mModel.buffers[static_cast<size_t>(view.buffer)];
        uint64_t end = 0;
        if (!checkedAdd(view.byteOffset, view.byteLength, &end) || end > buffer.data.size()) {
            return fail(name + ": BUFFER_VIEW_TOO_LONG: bytes " + str(view.byteOffset) + " + " +
                        str(view.byteLength) + " do not fit in buffer " +
                        std::to_string(view.buffer) + " (" + str(buffer.data.size()) + " bytes)");
        }
        *data = buffer.data.data() + view.byteOffset;
        *length = view.byteLength;
        *stride = view.byteStride;
        return true;
    }

    // Validates accessor `index` for reading and describes where its bytes are. `maxCount`
    // bounds the element count before anything is allocated.
    bool layoutAccessor(int index, uint64_t maxCount, AccessorLayout* layout) {
        const tinygltf::Accessor& accessor = mModel.accessors[static_cast<size_t>(index)];
        const std::string name = "accessor " + std::to_string(index);
        layout->components = typeComponents(accessor.type);
        if (layout->components == 0) {
            return fail(name + ": VALUE_NOT_IN_LIST: type " + typeName(accessor.type) +
                        " is not vertex or animation data");
        }
        layout->componentType = accessor.componentType;
        layout->componentSize = gltfComponentSize(accessor.componentType);
        if (layout->componentSize == 0) {
            return fail(name + ": VALUE_NOT_IN_LIST: component type " +
                        std::to_string(accessor.componentType) +
                        " is not a glTF 2.0 component type");
        }
        // §5.1 accessor.normalized: MUST NOT be true for FLOAT or UNSIGNED_INT.
        if (accessor.normalized &&
            (accessor.componentType == kFloat || accessor.componentType == kUnsignedInt)) {
            return fail(name + ": ACCESSOR_NORMALIZED_INVALID: " +
                        componentName(accessor.componentType) + " components cannot be normalized");
        }
        layout->normalized = accessor.normalized;
        if (accessor.count == 0) {
            return fail(name + ": VALUE_NOT_IN_RANGE: count is 0 (glTF requires at least 1)");
        }
        if (accessor.count > maxCount) {
            return fail(name + ": " + str(accessor.count) + " elements, more than the limit of " +
                        str(maxCount));
        }
        layout->count = accessor.count;
        const uint64_t elementSize = uint64_t{layout->components} * layout->componentSize;

        if (accessor.bufferView >= 0) {
            const uint8_t* data = nullptr;
            uint64_t viewLength = 0;
            uint64_t viewStride = 0;
            if (!viewBytes(accessor.bufferView, name, &data, &viewLength, &viewStride)) {
                return false;
            }
            // §3.6.2.4: byteStride 0 (undefined) means tightly packed; otherwise elements must
            // not overlap and components stay aligned to their size.
            layout->stride = viewStride == 0 ? elementSize : viewStride;
            if (viewStride != 0 &&
                (viewStride < elementSize || viewStride % layout->componentSize != 0)) {
                return fail(name + ": ACCESSOR_SMALL_BYTESTRIDE: bufferView " +
                            std::to_string(accessor.bufferView) + " has byteStride " +
                            str(viewStride) + ", but " + typeName(accessor.type) + " of " +
                            componentName(accessor.componentType) + " needs a stride of at least " +
                            str(elementSize) + " that is a multiple of " +
                            str(layout->componentSize));
            }
            // §3.6.2.4: the accessor's offset, and its offset within the buffer, MUST be
            // multiples of the component size.
            const std::string accessorName = "accessors[" + std::to_string(index) + "]";
            if (accessor.byteOffset % layout->componentSize != 0) {
                return fail(accessorName +
                            ".byteOffset: ACCESSOR_OFFSET_ALIGNMENT: " + str(accessor.byteOffset) +
                            " is not a multiple of " + str(layout->componentSize) +
                            " (the size of " + componentName(accessor.componentType) + ")");
            }
            const uint64_t viewOffset =
                mModel.bufferViews[static_cast<size_t>(accessor.bufferView)].byteOffset;
            if ((viewOffset + accessor.byteOffset) % layout->componentSize != 0) {
                return fail(accessorName + ": ACCESSOR_TOTAL_OFFSET_ALIGNMENT: bufferView " +
                            std::to_string(accessor.bufferView) + " byteOffset " + str(viewOffset) +
                            " + accessor byteOffset " + str(accessor.byteOffset) +
                            " is not a multiple of " + str(layout->componentSize));
            }
            // byteOffset + (count - 1) * stride + elementSize <= byteLength, without wrapping.
            uint64_t elementsEnd = 0;
            uint64_t needed = 0;
            const bool fits =
                checkedMulAdd(accessor.count - 1, layout->stride, elementSize, &elementsEnd) &&
                checkedAdd(elementsEnd, accessor.byteOffset, &needed);
            if (!fits || needed > viewLength) {
                return fail(name + ": ACCESSOR_TOO_LONG: bufferView " +
                            std::to_string(accessor.bufferView) + " is " + str(viewLength) +
                            " bytes but the accessor needs " +
                            (fits ? str(needed) : std::string("more than 2^64")));
            }
            layout->data = data + accessor.byteOffset;
        } else {
            layout->data = nullptr;
            layout->stride = elementSize;
        }

        if (accessor.sparse.isSparse) {
            if (!layoutSparse(index, accessor, elementSize, layout)) {
                return false;
            }
        }
        return true;
    }

    bool layoutSparse(int index, const tinygltf::Accessor& accessor, uint64_t elementSize,
                      AccessorLayout* layout) {
        const std::string name = "accessor " + std::to_string(index);
        const auto& sparse = accessor.sparse;
        if (sparse.count < 1 || static_cast<uint64_t>(sparse.count) > accessor.count) {
            return fail(name + ": ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE: sparse count " +
                        std::to_string(sparse.count) +
                        " must be between 1 and the accessor's count " + str(accessor.count));
        }
        const auto sparseCount = static_cast<uint64_t>(sparse.count);
        const int indexType = sparse.indices.componentType;
        if (indexType != kUnsignedByte && indexType != kUnsignedShort &&
            indexType != kUnsignedInt) {
            return fail(
                name +
                ": VALUE_NOT_IN_LIST: sparse indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or "
                "UNSIGNED_INT, not " +
                std::string(componentName(indexType)));
        }
        if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) {
            return fail(name + ": negative sparse byteOffset");
        }
        const uint32_t indexSize = gltfComponentSize(indexType);
        const uint32_t valueSize = gltfComponentSize(accessor.componentType);
        const std::string sparseName = "accessors[" + std::to_string(index) + "].sparse";
        const auto aligned = [&](const char* part, int viewIndex, int byteOffset,
                                 uint32_t componentSize) {
            const std::string where = sparseName + "." + part;
            if (byteOffset % componentSize != 0) {
                return fail(where + ".byteOffset: ACCESSOR_OFFSET_ALIGNMENT: " +
                            std::to_string(byteOffset) + " is not a multiple of " +
                            str(componentSize));
            }
            if (viewIndex >= 0 && static_cast<size_t>(viewIndex) < mModel.bufferViews.size() &&
                (mModel.bufferViews[static_cast<size_t>(viewIndex)].byteOffset +
                 static_cast<uint64_t>(byteOffset)) %
                        componentSize !=
                    0) {
                return fail(where + ": ACCESSOR_TOTAL_OFFSET_ALIGNMENT: bufferView " +
                            std::to_string(viewIndex) + " byteOffset + byteOffset " +
                            std::to_string(byteOffset) + " is not a multiple of " +
                            str(componentSize));
            }
            return true;
        };
        if (!aligned("indices", sparse.indices.bufferView, sparse.indices.byteOffset, indexSize) ||
            !aligned("values", sparse.values.bufferView, sparse.values.byteOffset, valueSize)) {
            return false;
        }

        // Sparse index and value views are tightly packed (§3.6.2.3).
        const uint8_t* indexData = nullptr;
        uint64_t indexLength = 0;
        uint64_t ignoredStride = 0;
        if (!viewBytes(sparse.indices.bufferView, name + " sparse indices", &indexData,
                       &indexLength, &ignoredStride)) {
            return false;
        }
        uint64_t needed = 0;
        if (!checkedMulAdd(sparseCount, indexSize, static_cast<uint64_t>(sparse.indices.byteOffset),
                           &needed) ||
            needed > indexLength) {
            return fail(name + ": ACCESSOR_TOO_LONG: sparse indices bufferView " +
                        std::to_string(sparse.indices.bufferView) + " is " + str(indexLength) +
                        " bytes but the indices need " + str(needed));
        }
        indexData += sparse.indices.byteOffset;

        const uint8_t* valueData = nullptr;
        uint64_t valueLength = 0;
        if (!viewBytes(sparse.values.bufferView, name + " sparse values", &valueData, &valueLength,
                       &ignoredStride)) {
            return false;
        }
        if (!checkedMulAdd(sparseCount, elementSize,
                           static_cast<uint64_t>(sparse.values.byteOffset), &needed) ||
            needed > valueLength) {
            return fail(name + ": ACCESSOR_TOO_LONG: sparse values bufferView " +
                        std::to_string(sparse.values.bufferView) + " is " + str(valueLength) +
                        " bytes but the values need " + str(needed));
        }
        valueData += sparse.values.byteOffset;

        // §3.6.2.3: indices MUST strictly increase and be below the accessor's count.
        uint64_t previous = 0;
        for (uint64_t s = 0; s < sparseCount; ++s) {
            const uint64_t value = readUnsigned(indexData + s * indexSize, indexType);
            if (value >= accessor.count) {
                return fail(name + ": ACCESSOR_SPARSE_INDEX_OOB: sparse index " + str(s) + " is " +
                            str(value) + ", but the accessor has " + str(accessor.count) +
                            " elements");
            }
            if (s > 0 && value <= previous) {
                return fail(name +
                            ": ACCESSOR_SPARSE_INDICES_NON_INCREASING: sparse indices must "
                            "strictly increase, but index " +
                            str(s) + " is " + str(value) + " after " + str(previous));
            }
            previous = value;
        }
        layout->sparseCount = sparseCount;
        layout->sparseIndices = indexData;
        layout->sparseIndexType = indexType;
        layout->sparseValues = valueData;
        return true;
    }

    // Decodes accessor `index` (already range-checked) to floats.
    bool decodeFloats(int index, uint64_t maxCount, FloatData* out) {
        AccessorLayout layout;
        if (!layoutAccessor(index, maxCount, &layout)) {
            return false;
        }
        const int type = layout.componentType;
        const bool normalized = layout.normalized;
        readAccessor(
            layout,
            [type, normalized](const uint8_t* p) { return readComponent(p, type, normalized); },
            &out->values);
        out->components = layout.components;
        out->count = layout.count;
        // NaN or infinity would poison bounds, blending and animation alike; the glTF
        // validator reports them as errors too.
        for (size_t i = 0; i < out->values.size(); ++i) {
            if (!std::isfinite(out->values[i])) {
                return fail("accessor " + std::to_string(index) +
                            ": ACCESSOR_INVALID_FLOAT: element " + str(i / layout.components) +
                            " is not a finite number");
            }
        }
        return checkBounds(index, layout, out->values);
    }

    // accessor.min / max (§5.1) against the data, once per accessor. vkmorph computes its own
    // bounds, so a wrong declaration changes nothing it reads. Normalized accessors declare raw
    // integers, which the decoded floats no longer are; they are not compared.
    bool checkBounds(int index, const AccessorLayout& layout, const std::vector<float>& values) {
        const auto a = static_cast<size_t>(index);
        mBoundsChecked.resize(mModel.accessors.size(), 0);
        if (mBoundsChecked[a] != 0 || layout.normalized) {
            return true;
        }
        mBoundsChecked[a] = 1;
        const tinygltf::Accessor& accessor = mModel.accessors[a];
        const std::string name = "accessors[" + std::to_string(index) + "]";
        const uint32_t components = layout.components;
        for (const auto* declared : {&accessor.minValues, &accessor.maxValues}) {
            const bool isMin = declared == &accessor.minValues;
            const char* key = isMin ? ".min" : ".max";
            if (declared->empty()) {
                continue;
            }
            if (declared->size() != components) {
                if (!recoverable(name + key, "ARRAY_LENGTH_NOT_IN_LIST",
                                 "has " + str(declared->size()) + " numbers for " +
                                     str(components) + " components")) {
                    return false;
                }
                continue;
            }
            for (uint32_t c = 0; c < components; ++c) {
                float actual = values[c];
                uint64_t beyond = 0;
                const auto bound = static_cast<float>((*declared)[c]);
                for (size_t i = c; i < values.size(); i += components) {
                    actual = isMin ? std::min(actual, values[i]) : std::max(actual, values[i]);
                    beyond += isMin ? values[i] < bound : values[i] > bound;
                }
                const std::string where = name + key + "[" + str(c) + "]";
                if (beyond > 0) {
                    if (!recoverable(where,
                                     isMin ? "ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND"
                                           : "ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND",
                                     str(beyond) + " element(s) lie beyond the declared " +
                                         number((*declared)[c]))) {
                        return false;
                    }
                } else if (actual != bound &&
                           !recoverable(where,
                                        isMin ? "ACCESSOR_MIN_MISMATCH" : "ACCESSOR_MAX_MISMATCH",
                                        "declared " + number((*declared)[c]) +
                                            ", but the data's is " + number(actual))) {
                    return false;
                }
            }
        }
        return true;
    }

    // §3.6.2.4 requires 4-byte aligned vertex attributes; bytes are read one at a time here, so
    // a misaligned one is still read exactly.
    bool checkVertexAlignment(int index) {
        const tinygltf::Accessor& accessor = mModel.accessors[static_cast<size_t>(index)];
        if (accessor.bufferView < 0) {
            return true;
        }
        const tinygltf::BufferView& view =
            mModel.bufferViews[static_cast<size_t>(accessor.bufferView)];
        const uint64_t offset = view.byteOffset + accessor.byteOffset;
        const uint64_t stride = view.byteStride != 0
                                    ? view.byteStride
                                    : uint64_t{typeComponents(accessor.type)} *
                                          gltfComponentSize(accessor.componentType);
        if (offset % 4 == 0 && stride % 4 == 0) {
            return true;
        }
        return recoverable("accessors[" + std::to_string(index) + "]",
                           "MESH_PRIMITIVE_ACCESSOR_UNALIGNED",
                           "vertex data at buffer offset " + str(offset) + " with a stride of " +
                               str(stride) + " bytes is not 4-byte aligned");
    }

    // Buffer views of indices and of animation data MUST NOT have a byteStride (§5.11). The
    // stride is honoured as written, so the data still has one reading.
    bool checkNoStride(int index, const char* code) {
        const tinygltf::Accessor& accessor = mModel.accessors[static_cast<size_t>(index)];
        if (accessor.bufferView < 0 ||
            mModel.bufferViews[static_cast<size_t>(accessor.bufferView)].byteStride == 0) {
            return true;
        }
        return recoverable("bufferViews[" + std::to_string(accessor.bufferView) + "].byteStride",
                           code,
                           "accessor " + std::to_string(index) +
                               " may not use a buffer view with byteStride; the stride is used");
    }

    // Decodes an index accessor exactly (floats cannot hold every uint32).
    bool decodeIndices(int index, const std::string& user, std::vector<uint32_t>* out) {
        if (!checkAccessorIndex(index, user + " indices")) {
            return false;
        }
        const tinygltf::Accessor& accessor = mModel.accessors[static_cast<size_t>(index)];
        // §3.7.2.1: indices are SCALAR UNSIGNED_BYTE/SHORT/INT, not normalized.
        if (accessor.type != TINYGLTF_TYPE_SCALAR ||
            (accessor.componentType != kUnsignedByte && accessor.componentType != kUnsignedShort &&
             accessor.componentType != kUnsignedInt) ||
            accessor.normalized) {
            return fail(user +
                        ": MESH_PRIMITIVE_INDICES_ACCESSOR_INVALID_FORMAT: indices accessor " +
                        std::to_string(index) + " is " + typeName(accessor.type) + " of " +
                        componentName(accessor.componentType) +
                        (accessor.normalized ? " (normalized)" : "") +
                        "; expected SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
        }
        AccessorLayout layout;
        if (!layoutAccessor(index, kMaxU64, &layout) ||
            !checkNoStride(index, "MESH_PRIMITIVE_INDICES_ACCESSOR_WITH_BYTESTRIDE")) {
            return false;
        }
        const int type = layout.componentType;
        readAccessor(
            layout, [type](const uint8_t* p) { return readUnsigned(p, type); }, out);
        return true;
    }

    // A vertex attribute or target delta: checks the accessor's type (one of the vector types
    // in `shape`) and count, then decodes. Every component type is accepted: the core spec
    // allows FLOAT and some normalized types, KHR_mesh_quantization the rest, and decoding each
    // exactly as stored is never wrong, only more lenient than a validator.
    bool decodeAttribute(int index, const std::string& user, VectorShape shape,
                         uint64_t vertexCount, FloatData* out, bool isTargetDelta = false) {
        if (!checkAccessorIndex(index, user)) {
            return false;
        }
        const tinygltf::Accessor& accessor = mModel.accessors[static_cast<size_t>(index)];
        if (accessor.type != shape.type && accessor.type != shape.otherType) {
            std::string expected = typeName(shape.type);
            if (shape.otherType != shape.type) {
                expected += std::string(" or ") + typeName(shape.otherType);
            }
            return fail(user + ": MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT: accessor " +
                        std::to_string(index) + " is " + typeName(accessor.type) + "; expected " +
                        expected);
        }
        if (accessor.count != vertexCount) {
            return fail(user + ": " +
                        (isTargetDelta ? "MESH_PRIMITIVE_MORPH_TARGET_INVALID_ATTRIBUTE_COUNT"
                                       : "MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT") +
                        ": accessor " + std::to_string(index) + " has " + str(accessor.count) +
                        " elements, but POSITION has " + str(vertexCount));
        }
        return checkVertexAlignment(index) && decodeFloats(index, vertexCount, out);
    }

    // -----------------------------------------------------------------------------------------
    // Meshes (§3.7.2).

    bool convertMeshes() {
        mAsset.meshes.resize(mModel.meshes.size());
        for (size_t m = 0; m < mModel.meshes.size(); ++m) {
            if (!convertMesh(m, &mAsset.meshes[m])) {
                return false;
            }
        }
        return true;
    }

    bool convertMesh(size_t meshIndex, AssetMesh* out) {
        const tinygltf::Mesh& mesh = mModel.meshes[meshIndex];
        const std::string name = "mesh " + str(meshIndex);
        out->name = mesh.name;

        // §3.7.2.2: every primitive of a mesh MUST have the same number of targets, in the
        // same order, since mesh.weights and the animations address them by index.
        const size_t targetCount = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
        for (size_t p = 1; p < mesh.primitives.size(); ++p) {
            if (mesh.primitives[p].targets.size() != targetCount) {
                return fail(name + ": MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT: primitive " + str(p) +
                            " has " + str(mesh.primitives[p].targets.size()) +
                            " morph targets but primitive 0 has " + str(targetCount) +
                            "; every primitive of a mesh must have the same count");
            }
        }
        if (targetCount > mLimits.maxTargets) {
            return fail(name + ": " + str(targetCount) + " morph targets, more than the limit of " +
                        str(mLimits.maxTargets));
        }
        out->targetCount = static_cast<uint32_t>(targetCount);

        if (!mesh.weights.empty() && mesh.weights.size() != targetCount) {
            return fail(name + ": MESH_INVALID_WEIGHTS_COUNT: " + str(mesh.weights.size()) +
                        " weights but " + str(targetCount) + " morph targets");
        }
        if (!toFloats(mesh.weights, "meshes[" + str(meshIndex) + "].weights", &out->weights)) {
            return false;
        }
        readTargetNames(mesh, name, targetCount, &out->targetNames);

        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            const std::string where = name + " primitive " + str(p);
            const int mode = mesh.primitives[p].mode;
            const char* skipped = nullptr;
            switch (mode) {
                case TINYGLTF_MODE_POINTS:
                    skipped = "points";
                    break;
                case TINYGLTF_MODE_LINE:
                    skipped = "lines";
                    break;
                case TINYGLTF_MODE_LINE_LOOP:
                    skipped = "line loops";
                    break;
                case TINYGLTF_MODE_LINE_STRIP:
                    skipped = "line strips";
                    break;
                case TINYGLTF_MODE_TRIANGLES:
                case TINYGLTF_MODE_TRIANGLE_STRIP:
                case TINYGLTF_MODE_TRIANGLE_FAN:
                    break;
                default:
                    return fail(where + ": VALUE_NOT_IN_LIST: mode " + std::to_string(mode) +
                                " is not a glTF primitive mode");
            }
            if (skipped != nullptr) {
                warn(where + ": " + skipped + " are not drawn; skipped");
                continue;
            }
            AssetPrimitive primitive;
            if (!convertPrimitive(mesh.primitives[p], where, out->targetNames, &primitive)) {
                return false;
            }
            out->primitives.push_back(std::move(primitive));
        }
        return true;
    }

    // JSON numbers that vkmorph keeps as floats: each must fit float32 (§3.6.2.2 leaves no
    // doubt that vertex data is float; 1e39 would become infinity).
    bool toFloats(const std::vector<double>& values, const std::string& what,
                  std::vector<float>* out) {
        out->clear();
        out->reserve(values.size());
        for (size_t i = 0; i < values.size(); ++i) {
            if (!fitsFloat(values[i])) {
                return fail(what + "[" + str(i) + "]: VALUE_NOT_IN_RANGE: " + number(values[i]) +
                            " does not fit a float32");
            }
            out->push_back(static_cast<float>(values[i]));
        }
        return true;
    }

    // mesh.extras.targetNames: a common convention (Blender, three.js) rather than part of the
    // spec, so malformed names are warnings, never errors.
    void readTargetNames(const tinygltf::Mesh& mesh, const std::string& name, size_t targetCount,
                         std::vector<std::string>* out) {
        if (!mesh.extras.IsObject() || !mesh.extras.Has("targetNames")) {
            return;
        }
        const tinygltf::Value& names = mesh.extras.Get("targetNames");
        if (!names.IsArray()) {
            warn(name + ": extras.targetNames is not an array; ignored");
            return;
        }
        for (size_t i = 0; i < names.ArrayLen(); ++i) {
            const tinygltf::Value& entry = names.Get(static_cast<int>(i));
            if (entry.IsString()) {
                out->push_back(entry.Get<std::string>());
            } else {
                // Kept as "" so that the names stay aligned with the targets.
                warn(name + ": extras.targetNames[" + str(i) + "] is not a string; using \"\"");
                out->emplace_back();
            }
        }
        if (out->size() != targetCount) {
            warn(name + ": extras.targetNames has " + str(out->size()) + " names for " +
                 str(targetCount) + " morph targets");
        }
    }

    // Triangle lists from the primitive's indices (§3.7.2.1, the topology table).
    void buildTriangles(int mode, const std::vector<uint32_t>& indices, const std::string& where,
                        std::vector<uint32_t>* triangles) {
        triangles->clear();
        const size_t n = indices.size();
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (n % 3 != 0) {
                warn(where + ": " + str(n) +
                     " indices is not a multiple of 3; the last incomplete triangle is dropped");
            }
            triangles->assign(indices.begin(), indices.begin() + static_cast<ptrdiff_t>(n - n % 3));
            return;
        }
        if (n < 3) {
            return;
        }
        triangles->reserve((n - 2) * 3);
        for (size_t i = 0; i + 2 < n; ++i) {
            uint32_t a = 0;
            uint32_t b = 0;
            uint32_t c = 0;
            if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                // p_i = {v_i, v_(i+(1+i%2)), v_(i+(2-i%2))}: every odd triangle swaps its last
                // two corners so that all keep the winding of the first.
                a = indices[i];
                b = indices[i + 1 + i % 2];
                c = indices[i + 2 - i % 2];
                // Strips are stitched with repeated indices; those triangles have no area.
                if (a == b || b == c || a == c) {
                    continue;
                }
            } else {
                // TRIANGLE_FAN: p_i = {v_(i+1), v_(i+2), v_0}.
                a = indices[i + 1];
                b = indices[i + 2];
                c = indices[0];
            }
            triangles->push_back(a);
            triangles->push_back(b);
            triangles->push_back(c);
        }
    }

    // The extra attribute for `semantic`, created with the primitive's neutral values the first
    // time a target moves it; null (after a warning) when the primitive lacks that attribute.
    ExtraAttribute* extraFor(const tinygltf::Primitive& primitive, const std::string& semantic,
                             const std::string& where, size_t target, uint64_t vertexCount,
                             size_t targetCount, AssetPrimitive* out, bool* failed) {
        for (ExtraAttribute& extra : out->extras) {
            if (extra.semantic == semantic) {
                return &extra;
            }
        }
        const auto it = primitive.attributes.find(semantic);
        if (it == primitive.attributes.end()) {
            *failed = !recoverable(where, "MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR",
                                   "target " + str(target) + " moves " + semantic +
                                       ", which the primitive does not have; ignored");
            return nullptr;
        }
        VectorShape shape = kVec4;
        if (semantic.rfind("TEXCOORD_", 0) == 0) {
            shape = kVec2;
        } else if (semantic.rfind("COLOR_", 0) == 0) {
            shape = kVec3Or4;
        }
        FloatData neutral;
        if (!decodeAttribute(it->second, where + " " + semantic, shape, vertexCount, &neutral)) {
            *failed = true;
            return nullptr;
        }
        ExtraAttribute extra;
        extra.semantic = semantic;
        extra.components = neutral.components;
        extra.neutral = std::move(neutral.values);
        extra.targetDeltas.resize(targetCount);
        out->extras.push_back(std::move(extra));
        return &out->extras.back();
    }

    bool convertPrimitive(const tinygltf::Primitive& primitive, const std::string& where,
                          const std::vector<std::string>& targetNames, AssetPrimitive* out) {
        const auto positionIt = primitive.attributes.find("POSITION");
        if (positionIt == primitive.attributes.end()) {
            return fail(
                where +
                ": MESH_PRIMITIVE_NO_POSITION: no POSITION attribute (vkmorph draws triangles)");
        }
        if (!checkAccessorIndex(positionIt->second, where + " POSITION")) {
            return false;
        }
        // Limits before any allocation of that size.
        const uint64_t vertexCount =
            mModel.accessors[static_cast<size_t>(positionIt->second)].count;
        const uint64_t maxVertices = std::min(mLimits.maxVertices, kMaxIndexableVertices);
        if (vertexCount > maxVertices) {
            return fail(where + ": " + str(vertexCount) + " vertices, more than the limit of " +
                        str(maxVertices));
        }
        const size_t targetCount = primitive.targets.size();
        const uint64_t maxVertexTargets =
            std::min(mLimits.maxVertexTargets, kMaxMorphVertexTargets);
        if (targetCount > 0 && vertexCount > maxVertexTargets / targetCount) {
            return fail(where + ": " + str(vertexCount) + " vertices x " + str(targetCount) +
                        " targets is more than the limit of " + str(maxVertexTargets));
        }

        FloatData positions;
        if (!decodeAttribute(positionIt->second, where + " POSITION", kVec3, vertexCount,
                             &positions)) {
            return false;
        }
        FloatData normals;
        const auto normalIt = primitive.attributes.find("NORMAL");
        const bool hasNormals = normalIt != primitive.attributes.end();
        if (hasNormals &&
            !decodeAttribute(normalIt->second, where + " NORMAL", kVec3, vertexCount, &normals)) {
            return false;
        }

        std::vector<uint32_t> indices;
        if (primitive.indices >= 0) {
            if (!decodeIndices(primitive.indices, where, &indices)) {
                return false;
            }
            // §3.7.2.1: the largest value of the component type is the primitive restart value,
            // which indices MUST NOT contain; vkmorph draws lists, so it would be a vertex.
            const int indexType =
                mModel.accessors[static_cast<size_t>(primitive.indices)].componentType;
            const uint32_t restart = indexType == kUnsignedByte    ? 0xffu
                                     : indexType == kUnsignedShort ? 0xffffu
                                                                   : 0xffffffffu;
            bool restartReported = false;
            for (size_t i = 0; i < indices.size(); ++i) {
                if (indices[i] == restart && indices[i] < vertexCount && !restartReported) {
                    restartReported = true;
                    if (!recoverable(where, "ACCESSOR_INDEX_PRIMITIVE_RESTART",
                                     "index " + str(i) + " is the restart value " + str(restart) +
                                         "; drawn as a vertex")) {
                        return false;
                    }
                }
                if (indices[i] >= vertexCount) {
                    return fail(where + ": ACCESSOR_INDEX_OOB: index " + str(i) + " is " +
                                str(indices[i]) + ", but the primitive has " + str(vertexCount) +
                                " vertices");
                }
            }
        } else {
            // Non-indexed: vertices are used in order (§3.7.2.1).
            indices.resize(static_cast<size_t>(vertexCount));
            for (size_t i = 0; i < indices.size(); ++i) {
                indices[i] = static_cast<uint32_t>(i);
            }
        }

        MorphMesh& mesh = out->mesh;
        buildTriangles(primitive.mode, indices, where, &mesh.triangleIndices);
        mesh.faceIndices = mesh.triangleIndices;
        mesh.faceSizes.assign(mesh.triangleIndices.size() / 3, 3);
        mesh.neutral.resize(static_cast<size_t>(vertexCount));
        for (size_t v = 0; v < mesh.neutral.size(); ++v) {
            mesh.neutral[v].position = {positions.values[3 * v], positions.values[3 * v + 1],
                                        positions.values[3 * v + 2]};
        }
        if (hasNormals) {
            for (size_t v = 0; v < mesh.neutral.size(); ++v) {
                mesh.neutral[v].normal = {normals.values[3 * v], normals.values[3 * v + 1],
                                          normals.values[3 * v + 2]};
            }
        } else {
            // §3.7.2.1: without NORMAL the client MUST use flat normals. True flat shading needs
            // one vertex per triangle corner, but vertex i must stay accessor element i (export
            // writes the vertices in file order, and the targets' deltas are per element). So
            // the normals are area-weighted vertex normals: exactly the flat face normal when no
            // two triangles share a vertex (the usual non-indexed case), a smooth approximation
            // otherwise. flatNormals tells the renderer they were generated.
            Mesh normalMesh;
            normalMesh.positions.resize(mesh.neutral.size());
            for (size_t v = 0; v < mesh.neutral.size(); ++v) {
                normalMesh.positions[v] = mesh.neutral[v].position;
            }
            normalMesh.triangleIndices = mesh.triangleIndices;
            computeVertexNormals(normalMesh);
            for (size_t v = 0; v < mesh.neutral.size(); ++v) {
                mesh.neutral[v].normal = normalMesh.normals[v];
            }
            out->flatNormals = true;
        }

        // Morph targets (§3.7.2.2): deltas are added to the neutral attribute.
        mesh.targets.resize(targetCount);
        out->movedAttributes.resize(targetCount);
        for (size_t k = 0; k < targetCount; ++k) {
            MorphTarget& target = mesh.targets[k];
            if (k < targetNames.size()) {
                target.name = targetNames[k];
            }
            target.deltas.assign(static_cast<size_t>(vertexCount),
                                 VertexDelta{glm::vec3(0.0f), glm::vec3(0.0f)});
            std::vector<std::string>& moved = out->movedAttributes[k];
            const std::string targetWhere = where + " target " + str(k);
            for (const auto& [semantic, accessorIndex] : primitive.targets[k]) {
                const std::string user = targetWhere + " " + semantic;
                if (semantic == "POSITION" || semantic == "NORMAL") {
                    if (semantic == "NORMAL" && !hasNormals) {
                        if (!recoverable(where, "MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR",
                                         "target " + str(k) +
                                             " moves NORMAL, which the primitive does not have "
                                             "(its normals are generated); ignored")) {
                            return false;
                        }
                        continue;
                    }
                    FloatData deltas;
                    if (!decodeAttribute(accessorIndex, user, kVec3, vertexCount, &deltas, true)) {
                        return false;
                    }
                    for (size_t v = 0; v < target.deltas.size(); ++v) {
                        const glm::vec3 d{deltas.values[3 * v], deltas.values[3 * v + 1],
                                          deltas.values[3 * v + 2]};
                        if (semantic == "POSITION") {
                            target.deltas[v].position = d;
                        } else {
                            target.deltas[v].normal = d;
                        }
                    }
                    moved.push_back(semantic);
                    continue;
                }
                const bool isTangent = semantic == "TANGENT";
                const bool isTexcoord = semantic.rfind("TEXCOORD_", 0) == 0;
                const bool isColor = semantic.rfind("COLOR_", 0) == 0;
                if (!isTangent && !isTexcoord && !isColor) {
                    warn(where + ": target " + str(k) + " moves " + semantic +
                         ", which vkmorph does not morph; ignored");
                    continue;
                }
                bool failed = false;
                ExtraAttribute* extra =
                    extraFor(primitive, semantic, where, k, vertexCount, targetCount, out, &failed);
                if (failed) {
                    return false;
                }
                if (extra == nullptr) {
                    continue;
                }
                // TANGENT deltas are VEC3 for a VEC4 tangent (w, the handedness, never morphs);
                // COLOR deltas may be VEC3 or VEC4 whatever the neutral colour is.
                VectorShape shape = kVec3;
                if (isTexcoord) {
                    shape = kVec2;
                } else if (isColor) {
                    shape = kVec3Or4;
                }
                FloatData deltas;
                if (!decodeAttribute(accessorIndex, user, shape, vertexCount, &deltas, true)) {
                    return false;
                }
                std::vector<float>& stored = extra->targetDeltas[k];
                stored.assign(static_cast<size_t>(vertexCount) * extra->components, 0.0f);
                const uint32_t copied = std::min(extra->components, deltas.components);
                for (size_t v = 0; v < static_cast<size_t>(vertexCount); ++v) {
                    for (uint32_t c = 0; c < copied; ++c) {
                        stored[v * extra->components + c] =
                            deltas.values[v * deltas.components + c];
                    }
                }
                moved.push_back(semantic);
            }
            // POSITION, NORMAL, then the rest, so `info` reads the same for every file.
            std::stable_sort(moved.begin(), moved.end(),
                             [](const std::string& a, const std::string& b) {
                                 const auto rank = [](const std::string& s) {
                                     return s == "POSITION" ? 0 : s == "NORMAL" ? 1 : 2;
                                 };
                                 return rank(a) < rank(b);
                             });
        }
        return true;
    }

    // -----------------------------------------------------------------------------------------
    // Nodes (§3.5).

    bool convertNodes() {
        const size_t nodeCount = mModel.nodes.size();
        mAsset.nodes.resize(nodeCount);
        for (size_t i = 0; i < nodeCount; ++i) {
            const tinygltf::Node& node = mModel.nodes[i];
            AssetNode& out = mAsset.nodes[i];
            const std::string name = "node " + str(i);
            const std::string json = "nodes[" + str(i) + "]";
            out.name = node.name;
            // A matrix together with TRS (NODE_MATRIX_TRS) is refused by findGltfSchemaProblem:
            // tinygltf keeps only the matrix.
            if (!node.matrix.empty()) {
                if (node.matrix.size() != 16) {
                    return fail(name + ": ARRAY_LENGTH_NOT_IN_LIST: matrix has " +
                                str(node.matrix.size()) + " numbers; expected 16");
                }
                // Column-major (§3.5.3), as glm stores it: element c*4+r is column c, row r.
                out.hasMatrix = true;
                for (int c = 0; c < 4; ++c) {
                    for (int r = 0; r < 4; ++r) {
                        const size_t k = static_cast<size_t>(c * 4 + r);
                        const double value = node.matrix[k];
                        if (!fitsFloat(value)) {
                            return fail(json + ".matrix[" + str(k) + "]: VALUE_NOT_IN_RANGE: " +
                                        number(value) + " does not fit a float32");
                        }
                        out.matrix[c][r] = value;
                    }
                }
                // The last row of a TRS matrix is 0 0 0 1 (§3.5.3); anything else is applied as
                // it is, a projective transform.
                if (out.matrix[0][3] != 0.0 || out.matrix[1][3] != 0.0 || out.matrix[2][3] != 0.0 ||
                    out.matrix[3][3] != 1.0) {
                    if (!recoverable(json + ".matrix", "NODE_MATRIX_NON_TRS",
                                     "the last row is not 0, 0, 0, 1; used as written")) {
                        return false;
                    }
                }
            }
            if (!readVector(node.translation, 3, json + ".translation", &out.translation[0]) ||
                !readVector(node.scale, 3, json + ".scale", &out.scale[0])) {
                return false;
            }
            if (!node.rotation.empty()) {
                double xyzw[4] = {0.0, 0.0, 0.0, 1.0};
                if (!readVector(node.rotation, 4, json + ".rotation", xyzw)) {
                    return false;
                }
                // §5.25: a unit quaternion. A zero one has no direction to normalize to; one
                // slightly off is the rotation it points at, so it is normalized.
                const double length = std::sqrt(xyzw[0] * xyzw[0] + xyzw[1] * xyzw[1] +
                                                xyzw[2] * xyzw[2] + xyzw[3] * xyzw[3]);
                if (!(length > 0.0) || !std::isfinite(length)) {
                    return fail(json + ".rotation: ROTATION_NON_UNIT: the quaternion has length " +
                                number(length) + " and cannot be normalized");
                }
                if (std::abs(length - 1.0) > kUnitLengthTolerance) {
                    if (!recoverable(
                            json + ".rotation", "ROTATION_NON_UNIT",
                            "the quaternion has length " + number(length) + "; normalized")) {
                        return false;
                    }
                    for (double& component : xyzw) {
                        component /= length;
                    }
                }
                // glTF stores x, y, z, w; glm's constructor takes w first.
                out.rotation = glm::dquat(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
            }
            if (node.mesh >= 0 && static_cast<size_t>(node.mesh) >= mAsset.meshes.size()) {
                return fail(name + ": UNRESOLVED_REFERENCE: mesh " + std::to_string(node.mesh) +
                            " does not exist (the file has " + str(mAsset.meshes.size()) + ")");
            }
            out.mesh = node.mesh < 0 ? -1 : node.mesh;
            for (int child : node.children) {
                if (child < 0 || static_cast<size_t>(child) >= nodeCount) {
                    return fail(name + ": UNRESOLVED_REFERENCE: child " + std::to_string(child) +
                                " does not exist (the file has " + str(nodeCount) + " nodes)");
                }
            }
            out.children = node.children;
            if (!node.weights.empty()) {
                // §3.7.2.2: node.weights override mesh.weights, one per target.
                if (out.mesh < 0) {
                    return fail(name + ": NODE_WEIGHTS_INVALID: has weights but no mesh");
                }
                const uint32_t targets = mAsset.meshes[static_cast<size_t>(out.mesh)].targetCount;
                if (node.weights.size() != targets) {
                    return fail(name + ": NODE_WEIGHTS_INVALID: " + str(node.weights.size()) +
                                " weights but mesh " + std::to_string(out.mesh) + " has " +
                                str(targets) + " morph targets");
                }
                if (!toFloats(node.weights, json + ".weights", &out.weights)) {
                    return false;
                }
            }
        }
        return checkHierarchy();
    }

    bool readVector(const std::vector<double>& values, size_t size, const std::string& what,
                    double* out) {
        if (values.empty()) {
            return true;  // the default stays
        }
        if (values.size() != size) {
            return fail(what + ": ARRAY_LENGTH_NOT_IN_LIST: has " + str(values.size()) +
                        " numbers; expected " + str(size));
        }
        for (size_t i = 0; i < size; ++i) {
            if (!fitsFloat(values[i])) {
                return fail(what + "[" + str(i) + "]: VALUE_NOT_IN_RANGE: " + number(values[i]) +
                            " does not fit a float32");
            }
            out[i] = values[i];
        }
        return true;
    }

    // §3.5.2: the node hierarchy MUST be a set of disjoint strict trees: no node has two
    // parents and there is no cycle. With at most one parent each, a node is in (or hangs below)
    // a cycle exactly when walking down from the parentless nodes never reaches it.
    bool checkHierarchy() {
        const size_t nodeCount = mAsset.nodes.size();
        std::vector<int> parent(nodeCount, -1);
        for (size_t i = 0; i < nodeCount; ++i) {
            for (int child : mAsset.nodes[i].children) {
                const auto c = static_cast<size_t>(child);
                if (child == static_cast<int>(i)) {
                    return fail("nodes[" + str(i) + "].children: NODE_LOOP: node " + str(i) +
                                " is its own child");
                }
                if (parent[c] >= 0) {
                    return fail("nodes[" + str(i) + "].children: NODE_PARENT_OVERRIDE: node " +
                                str(c) + " is a child of more than one parent (node " +
                                std::to_string(parent[c]) + " and node " + str(i) + ")");
                }
                parent[c] = static_cast<int>(i);
            }
        }
        std::vector<char> reached(nodeCount, 0);
        std::vector<size_t> stack;
        for (size_t i = 0; i < nodeCount; ++i) {
            if (parent[i] < 0) {
                stack.push_back(i);
            }
        }
        while (!stack.empty()) {
            const size_t n = stack.back();
            stack.pop_back();
            reached[n] = 1;
            for (int child : mAsset.nodes[n].children) {
                stack.push_back(static_cast<size_t>(child));
            }
        }
        for (size_t i = 0; i < nodeCount; ++i) {
            if (!reached[i]) {
                return fail("nodes[" + str(i) + "]: NODE_LOOP: node " + str(i) +
                            " is part of a cycle");
            }
        }
        return true;
    }

    // -----------------------------------------------------------------------------------------
    // Scenes (§3.5.1).

    bool convertScenes() {
        std::vector<char> hasParent(mAsset.nodes.size(), 0);
        for (const AssetNode& node : mAsset.nodes) {
            for (int child : node.children) {
                hasParent[static_cast<size_t>(child)] = 1;
            }
        }
        for (size_t s = 0; s < mModel.scenes.size(); ++s) {
            const std::vector<int>& roots = mModel.scenes[s].nodes;
            for (size_t r = 0; r < roots.size(); ++r) {
                const int root = roots[r];
                const std::string where = "scenes[" + str(s) + "].nodes[" + str(r) + "]";
                if (root >= 0 && static_cast<size_t>(root) < mAsset.nodes.size()) {
                    // A child listed as a root would be drawn twice, once without its parent's
                    // transform (glTF 2.0 §3.5.1: scene nodes MUST be root nodes).
                    if (hasParent[static_cast<size_t>(root)] != 0) {
                        return fail(where + ": SCENE_NON_ROOT_NODE: node " + std::to_string(root) +
                                    " has a parent");
                    }
                    if (std::find(roots.begin(), roots.begin() + static_cast<ptrdiff_t>(r), root) !=
                        roots.begin() + static_cast<ptrdiff_t>(r)) {
                        return fail(where + ": DUPLICATE_ELEMENTS: node " + std::to_string(root) +
                                    " is listed twice");
                    }
                }
                if (root < 0 || static_cast<size_t>(root) >= mAsset.nodes.size()) {
                    return fail("scene " + str(s) + ": UNRESOLVED_REFERENCE: node " +
                                std::to_string(root) + " does not exist (the file has " +
                                str(mAsset.nodes.size()) + " nodes)");
                }
            }
            mAsset.scenes.push_back(mModel.scenes[s].nodes);
        }
        if (mModel.scenes.empty() && !mAsset.nodes.empty()) {
            // The spec leaves a scene-less file's display to the client; showing every tree is
            // the useful reading.
            std::vector<char> isChild(mAsset.nodes.size(), 0);
            for (const AssetNode& node : mAsset.nodes) {
                for (int child : node.children) {
                    isChild[static_cast<size_t>(child)] = 1;
                }
            }
            std::vector<int> roots;
            for (size_t i = 0; i < mAsset.nodes.size(); ++i) {
                if (!isChild[i]) {
                    roots.push_back(static_cast<int>(i));
                }
            }
            warn("the file has no scenes; using one scene of its " + str(roots.size()) +
                 " root nodes");
            mAsset.scenes.push_back(std::move(roots));
        }
        if (mModel.defaultScene >= 0) {
            if (static_cast<size_t>(mModel.defaultScene) >= mAsset.scenes.size()) {
                return fail("scene: UNRESOLVED_REFERENCE: scene " +
                            std::to_string(mModel.defaultScene) +
                            " (the default) does not exist (the file has " +
                            str(mAsset.scenes.size()) + " scenes)");
            }
            mAsset.defaultScene = mModel.defaultScene;
        } else {
            mAsset.defaultScene = 0;
        }
        return true;
    }

    // -----------------------------------------------------------------------------------------
    // Animations (§3.11). Decoded and validated only; core/asset.cpp evaluates them.

    bool convertAnimations() {
        mAsset.animations.resize(mModel.animations.size());
        for (size_t a = 0; a < mModel.animations.size(); ++a) {
            if (!convertAnimation(a, &mAsset.animations[a])) {
                return false;
            }
        }
        return true;
    }

    bool convertAnimation(size_t animationIndex, AssetAnimation* out) {
        const tinygltf::Animation& animation = mModel.animations[animationIndex];
        const std::string name = "animation " + str(animationIndex);
        out->name = animation.name;
        const size_t samplerCount = animation.samplers.size();

        // The components of a sampler's output follow from the channels that use it: 3 for
        // translation and scale, 4 for rotation, the mesh's target count for weights.
        constexpr uint32_t kUnused = std::numeric_limits<uint32_t>::max();
        std::vector<uint32_t> components(samplerCount, kUnused);
        std::vector<AnimationPath> paths(samplerCount, AnimationPath::Translation);
        const bool pointerUsed =
            std::find(mModel.extensionsUsed.begin(), mModel.extensionsUsed.end(),
                      "KHR_animation_pointer") != mModel.extensionsUsed.end();
        std::map<std::pair<int, AnimationPath>, size_t> targets;  // (node, path) -> channel
        for (size_t c = 0; c < animation.channels.size(); ++c) {
            const tinygltf::AnimationChannel& channel = animation.channels[c];
            const std::string where = name + " channel " + str(c);
            const std::string json =
                "animations[" + str(animationIndex) + "].channels[" + str(c) + "].target";
            AnimationPath path = AnimationPath::Translation;
            uint32_t needed = 3;
            if (channel.target_path == "translation") {
                path = AnimationPath::Translation;
            } else if (channel.target_path == "rotation") {
                path = AnimationPath::Rotation;
                needed = 4;
            } else if (channel.target_path == "scale") {
                path = AnimationPath::Scale;
            } else if (channel.target_path == "weights") {
                path = AnimationPath::Weights;
            } else if (channel.target_path == "pointer" && pointerUsed) {
                // KHR_animation_pointer, used but not required (checkExtensions refuses it
                // required): its channels animate properties vkmorph has no model of, and a
                // client without the extension ignores them.
                warn(where + ": path 'pointer' (KHR_animation_pointer) is not supported; skipped");
                continue;
            } else {
                // An unknown path: the file means something that no reading can honour.
                return fail(json + ".path: VALUE_NOT_IN_LIST: " + quoteUri(channel.target_path) +
                            " is not translation, rotation, scale or weights");
            }
            if (channel.sampler < 0 || static_cast<size_t>(channel.sampler) >= samplerCount) {
                return fail(where + ": UNRESOLVED_REFERENCE: sampler " +
                            std::to_string(channel.sampler) +
                            " does not exist (the animation has " + str(samplerCount) + ")");
            }
            if (channel.target_node < 0 ||
                static_cast<size_t>(channel.target_node) >= mAsset.nodes.size()) {
                return fail(where + ": UNRESOLVED_REFERENCE: node " +
                            std::to_string(channel.target_node) + " does not exist (the file has " +
                            str(mAsset.nodes.size()) + " nodes)");
            }
            const AssetNode& node = mAsset.nodes[static_cast<size_t>(channel.target_node)];
            if (path == AnimationPath::Weights) {
                const int mesh = node.mesh;
                needed = mesh < 0 ? 0 : mAsset.meshes[static_cast<size_t>(mesh)].targetCount;
                if (needed == 0) {
                    return fail(
                        json + ": ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS: " +
                        "animates the weights of node " + std::to_string(channel.target_node) +
                        (mesh < 0
                             ? ", which has no mesh"
                             : ", whose mesh " + std::to_string(mesh) + " has no morph targets"));
                }
            } else if (node.hasMatrix) {
                // §3.11: TRS channels MUST NOT target a node with a matrix; neither replacing
                // the matrix nor ignoring the channel is what the file says.
                return fail(json + ": ANIMATION_CHANNEL_TARGET_NODE_MATRIX: animates the " +
                            channel.target_path + " of node " +
                            std::to_string(channel.target_node) + ", which has a matrix");
            }
            const auto [previous, fresh] =
                targets.emplace(std::make_pair(channel.target_node, path), c);
            if (!fresh) {
                return fail(json + ": ANIMATION_DUPLICATE_TARGETS: channel " +
                            str(previous->second) + " already animates the " + channel.target_path +
                            " of node " + std::to_string(channel.target_node));
            }
            const auto s = static_cast<size_t>(channel.sampler);
            if (components[s] != kUnused && (components[s] != needed || paths[s] != path)) {
                return fail(where + ": sampler " + str(s) +
                            " is shared by channels that need different outputs");
            }
            components[s] = needed;
            paths[s] = path;
            out->channels.push_back(AnimationChannel{channel.sampler, channel.target_node, path});
        }

        out->samplers.resize(samplerCount);
        for (size_t s = 0; s < samplerCount; ++s) {
            if (!convertSampler(animation.samplers[s], name + " sampler " + str(s), components[s],
                                components[s] == kUnused ? nullptr : &paths[s],
                                &out->samplers[s])) {
                return false;
            }
        }
        return true;
    }

    bool convertSampler(const tinygltf::AnimationSampler& sampler, const std::string& where,
                        uint32_t components, const AnimationPath* path, AnimationSampler* out) {
        if (sampler.interpolation == "LINEAR") {
            out->interpolation = Interpolation::Linear;
        } else if (sampler.interpolation == "STEP") {
            out->interpolation = Interpolation::Step;
        } else if (sampler.interpolation == "CUBICSPLINE") {
            out->interpolation = Interpolation::CubicSpline;
        } else {
            return fail(where + ": VALUE_NOT_IN_LIST: interpolation '" + sampler.interpolation +
                        "' is not LINEAR, STEP or CUBICSPLINE");
        }
        const uint64_t maxCount = std::min(mLimits.maxVertexTargets, kMaxMorphVertexTargets);

        // Input: SCALAR FLOAT key times, strictly increasing (§3.11).
        if (!checkAccessorIndex(sampler.input, where + " input")) {
            return false;
        }
        const tinygltf::Accessor& input = mModel.accessors[static_cast<size_t>(sampler.input)];
        if (input.type != TINYGLTF_TYPE_SCALAR || input.componentType != kFloat) {
            return fail(where +
                        ": ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT: input accessor " +
                        std::to_string(sampler.input) + " is " + typeName(input.type) + " of " +
                        componentName(input.componentType) + "; expected SCALAR FLOAT");
        }
        FloatData times;
        if (!decodeFloats(sampler.input, maxCount, &times) ||
            !checkNoStride(sampler.input, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE")) {
            return false;
        }
        if (times.values[0] < 0.0f &&
            !recoverable(where, "ACCESSOR_ANIMATION_INPUT_NEGATIVE",
                         "the first key time is " + number(times.values[0]) +
                             "; the animation starts there")) {
            return false;
        }
        for (size_t i = 1; i < times.values.size(); ++i) {
            if (!(times.values[i] > times.values[i - 1])) {
                return fail(where +
                            ": ACCESSOR_ANIMATION_INPUT_NON_INCREASING: input times must strictly "
                            "increase, but key " +
                            str(i) + " (" + std::to_string(times.values[i]) + ") follows " +
                            std::to_string(times.values[i - 1]));
            }
        }
        out->input = std::move(times.values);

        // Output: float for translation and scale; float or a normalized integer type for
        // rotation and weights (§3.11, the accessor table).
        if (!checkAccessorIndex(sampler.output, where + " output")) {
            return false;
        }
        const tinygltf::Accessor& output = mModel.accessors[static_cast<size_t>(sampler.output)];
        if (path != nullptr) {
            int expectedType = TINYGLTF_TYPE_VEC3;
            bool integersAllowed = false;
            switch (*path) {
                case AnimationPath::Translation:
                case AnimationPath::Scale:
                    break;
                case AnimationPath::Rotation:
                    expectedType = TINYGLTF_TYPE_VEC4;
                    integersAllowed = true;
                    break;
                case AnimationPath::Weights:
                    expectedType = TINYGLTF_TYPE_SCALAR;
                    integersAllowed = true;
                    break;
            }
            const bool integerOk = integersAllowed && output.normalized &&
                                   output.componentType != kUnsignedInt &&
                                   output.componentType != kFloat;
            if (output.type != expectedType || (output.componentType != kFloat && !integerOk)) {
                return fail(where +
                            ": ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT: output accessor " +
                            std::to_string(sampler.output) + " is " + typeName(output.type) +
                            " of " + componentName(output.componentType) +
                            (output.normalized ? " (normalized)" : "") + "; expected " +
                            typeName(expectedType) + " of FLOAT" +
                            (integersAllowed ? " or a normalized integer type" : ""));
            }
        }
        FloatData values;
        if (!decodeFloats(sampler.output, maxCount, &values) ||
            !checkNoStride(sampler.output, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE")) {
            return false;
        }
        if (path == nullptr) {
            // No channel uses this sampler: keep it decoded as stored, for `info`.
            out->components = values.components;
            out->output = std::move(values.values);
            return true;
        }
        // Weights are SCALAR accessors holding `components` values per key.
        const uint64_t perKey = out->interpolation == Interpolation::CubicSpline ? 3 : 1;
        const uint64_t elementsPerValue = *path == AnimationPath::Weights ? components : 1;
        const uint64_t expected = out->input.size() * perKey * elementsPerValue;
        if (values.count != expected) {
            return fail(
                where + ": ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT: output accessor " +
                std::to_string(sampler.output) + " has " + str(values.count) + " elements, but " +
                str(out->input.size()) + " keys need " + str(expected) +
                (perKey == 3 ? " (CUBICSPLINE stores in-tangent, value, out-tangent)" : ""));
        }
        if (*path == AnimationPath::Rotation &&
            !checkQuaternions(where, out->interpolation, values.values)) {
            return false;
        }
        out->components = components;
        out->output = std::move(values.values);
        return true;
    }

    // Rotation keys are unit quaternions (§3.11). The sampler renormalizes what it interpolates,
    // so a key slightly off unit has one reading; a zero key has none (normalizing it is 0/0).
    // CUBICSPLINE tangents (elements 0 and 2 of each key) are not rotations.
    bool checkQuaternions(const std::string& where, Interpolation interpolation,
                          const std::vector<float>& values) {
        const size_t step = interpolation == Interpolation::CubicSpline ? 3 : 1;
        const size_t first = interpolation == Interpolation::CubicSpline ? 1 : 0;
        bool reported = false;
        for (size_t e = first; 4 * e + 3 < values.size(); e += step) {
            const float* q = &values[4 * e];
            const double length = std::sqrt(double{q[0]} * q[0] + double{q[1]} * q[1] +
                                            double{q[2]} * q[2] + double{q[3]} * q[3]);
            if (!(length > 0.0)) {
                return fail(where + ": ROTATION_NON_UNIT: key " + str(e / step) +
                            " is a zero quaternion, which is no rotation");
            }
            if (!reported && std::abs(length - 1.0) > kUnitLengthTolerance) {
                reported = true;
                if (!recoverable(where,
                                 "ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION",
                                 "key " + str(e / step) + " has length " + number(length) +
                                     "; normalized when sampled")) {
                    return false;
                }
            }
        }
        return true;
    }

    const tinygltf::Model& mModel;
    const GltfLimits& mLimits;
    std::optional<uint64_t> mGlbBinBytes;
    Asset& mAsset;
    std::string mProblem;
    std::vector<char> mBoundsChecked;  // per accessor: min/max compared already
};

// tinygltf takes 32-bit lengths (and GLB's length field is 32 bits, §4.3.2), hence the second
// bound on top of the caller's.
uint64_t maxInputBytes(const GltfLimits& limits) {
    return std::min<uint64_t>(limits.maxFileBytes, std::numeric_limits<uint32_t>::max());
}

// Parses the file's bytes; `path` names it in messages and anchors external resources. On
// failure returns false with *error set to the whole message (the file name, then the problem).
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

    ResourceGuard guard;
    fs::path parent = path.parent_path();
    if (parent.empty()) {
        parent = ".";
    }
    std::error_code ec;
    guard.folder = fs::weakly_canonical(fs::absolute(parent, ec), ec);
    if (ec) {
        return fail("cannot resolve its folder: " + ec.message());
    }
    const std::string baseDir = guard.folder.string();
    guard.prefix = !baseDir.empty() && baseDir.back() == '/' ? baseDir : baseDir + "/";
    guard.maxFileBytes = limits.maxFileBytes;

    tinygltf::TinyGLTF gltf;
    tinygltf::FsCallbacks callbacks{};
    callbacks.FileExists = &guardedFileExists;
    callbacks.ExpandFilePath = &guardedExpandFilePath;
    callbacks.ReadWholeFile = &guardedReadWholeFile;
    callbacks.WriteWholeFile = &refuseWriteWholeFile;
    callbacks.user_data = &guard;
    gltf.SetFsCallbacks(callbacks);
    gltf.SetImageLoader(&skipImage, nullptr);

    // The file is read once (size-checked above) and handed to tinygltf from memory, instead of
    // through LoadBinaryFromFile / LoadASCIIFromFile: the GLB magic decides the format (§4.4),
    // which is more robust than the extension. A GLB's container is checked first, and tinygltf
    // gets it in the canonical layout (header, JSON, BIN) that it understands.
    tinygltf::Model model;
    std::string err;
    std::string warn;
    const bool binary = size >= 4 && std::memcmp(bytes, "glTF", 4) == 0;
    std::string_view json = text;
    size_t jsonOffset = 0;
    std::optional<GlbChunks> chunks;
    std::string repacked;
    if (binary) {
        std::string problem;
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
    // What tinygltf reads without a word: negative or fractional offsets, counts and indices
    // (it keeps the default instead).
    if (const auto bad = findGltfSchemaProblem(json)) {
        return fail(*bad);
    }
    const std::string_view container = repacked.empty() ? text : std::string_view(repacked);
    const auto length = static_cast<unsigned int>(binary ? container.size() : size);
    const bool ok =
        binary ? gltf.LoadBinaryFromMemory(&model, &err, &warn,
                                           reinterpret_cast<const unsigned char*>(container.data()),
                                           length, baseDir)
               : gltf.LoadASCIIFromString(&model, &err, &warn, text.data(), length, baseDir);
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
            ": UNKNOWN_ASSET_MAJOR_VERSION: " + quoteUri(version) + "; vkmorph reads glTF 2.x");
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
    Converter converter(model, limits, glbBinBytes, asset);
    if (!converter.run()) {
        return fail(converter.problem());
    }
    return true;
}

// Reads the file (the shared bounded reader checks the size before reading), then parses it.
bool loadFile(const fs::path& path, const GltfLimits& limits, Asset* asset, std::string* error) {
    const std::optional<std::string> text = readFileBounded(path, maxInputBytes(limits), error);
    if (!text) {
        return false;
    }
    return parseBytes(*text, path, limits, asset, error);
}

// loadGltf and parseGltf share this: `load` fills the asset or the message, and whatever it
// throws (tinygltf and the standard library may throw, bad_alloc above all) becomes an error, so
// nothing escapes.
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
