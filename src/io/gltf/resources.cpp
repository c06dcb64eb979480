#include "io/gltf/resources.h"

#include "io/confined_path.h"

#include <cctype>
#include <fstream>
#include <system_error>
#include <vector>

namespace morph::io::gltf {

namespace fs = std::filesystem;

void ResourceGuard::reject(std::string_view uri, std::string_view why) {
    if (rejection.empty()) {
        rejection = "external resource " + quoteEscaped(uri) + ": " + std::string(why) +
                    "; resources must lie in the asset's folder";
    }
}

namespace {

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
    // Before the path rule: a URI scheme would otherwise be read as a relative file name.
    if (startsWithNoCase(uri, "file:")) {
        guard.reject(uri, "file: URIs are not allowed (use a relative path)");
        return false;
    }
    if (hasUriScheme(uri)) {
        guard.reject(uri, "only relative paths and base64 data: URIs are supported");
        return false;
    }
    std::string why;
    if (!confinedPath(guard.folder, guard.folder, uri, resolved, &why)) {
        guard.reject(uri, why);
        return false;
    }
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
                              quoteEscaped(std::string_view(path).substr(guard.prefix.size())) +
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

// tinygltf calls this for images in data: URIs (bytes already base64-decoded) and in buffer
// views. Nothing is decoded here: materials.cpp decodes only the images that drawn primitives
// use. A data: URI's bytes exist nowhere else afterwards, so they are kept; a buffer view's
// are read again after the views have been checked (tinygltf hands them over unchecked).
bool keepEmbeddedImage(tinygltf::Image* image, const int index, std::string*, std::string*, int,
                       int, const unsigned char* bytes, int size, void* userData) {
    if (image->bufferView >= 0 || bytes == nullptr || size <= 0) {
        return true;
    }
    auto& guard = *static_cast<ResourceGuard*>(userData);
    ResourceGuard::EmbeddedImage& kept = guard.embeddedImages[index];
    kept.bytes.assign(bytes, bytes + size);
    kept.mimeType = image->mimeType;
    return true;
}

int hexDigit(char c) {
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    const int lower = std::tolower(static_cast<unsigned char>(c));
    return lower >= 'a' && lower <= 'f' ? lower - 'a' + 10 : -1;
}

// RFC 3986 §2.1: "%XY" is the byte 0xXY; anything else is kept as written.
std::string percentDecoded(std::string_view uri) {
    std::string out;
    out.reserve(uri.size());
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && hexDigit(uri[i + 1]) >= 0 &&
            hexDigit(uri[i + 2]) >= 0) {
            out.push_back(static_cast<char>(hexDigit(uri[i + 1]) * 16 + hexDigit(uri[i + 2])));
            i += 2;
        } else {
            out.push_back(uri[i]);
        }
    }
    return out;
}

}  // namespace

bool guardResources(const fs::path& path, uint64_t maxFileBytes, ResourceGuard* guard,
                    tinygltf::TinyGLTF* loader, std::string* problem) {
    if (!canonicalFolderOf(path, &guard->folder, problem)) {
        return false;
    }
    const std::string baseDir = guard->folder.string();
    guard->prefix = !baseDir.empty() && baseDir.back() == '/' ? baseDir : baseDir + "/";
    guard->maxFileBytes = maxFileBytes;

    tinygltf::FsCallbacks callbacks{};
    callbacks.FileExists = &guardedFileExists;
    callbacks.ExpandFilePath = &guardedExpandFilePath;
    callbacks.ReadWholeFile = &guardedReadWholeFile;
    callbacks.WriteWholeFile = &refuseWriteWholeFile;
    callbacks.user_data = guard;
    loader->SetFsCallbacks(callbacks);
    loader->SetImageLoader(&keepEmbeddedImage, guard);
    return true;
}

bool readResource(ResourceGuard& guard, std::string_view uri, std::vector<uint8_t>* bytes,
                  std::string* problem) {
    const std::string joined = guard.prefix + percentDecoded(uri);
    std::string err;
    if (guardedReadWholeFile(bytes, &err, joined, &guard)) {
        return true;
    }
    if (!guard.rejection.empty()) {
        *problem = guard.rejection;
    } else {
        std::error_code ec;
        *problem = quoteEscaped(uri) + ": " +
                   (fs::exists(guard.folder / fs::path(joined.substr(guard.prefix.size())), ec)
                        ? "cannot be read (" + err + ")"
                        : std::string("no such file in the asset's folder"));
    }
    return false;
}

// In a GLB (§4.4.3.3) only buffers[0] may be the BIN chunk, which may be longer than its
// byteLength by the padding to 4 bytes and no more.
bool checkBuffers(Context& ctx, std::optional<uint64_t> glbBinBytes) {
    for (size_t b = 0; b < ctx.model.buffers.size(); ++b) {
        const tinygltf::Buffer& buffer = ctx.model.buffers[b];
        const std::string name = "buffers[" + str(b) + "]";
        // §5.10: a buffer's data: URI has one of these two media types; tinygltf also
        // decodes image/* and text/plain ones, whose bytes are still what they are.
        if (startsWithNoCase(buffer.uri, "data:") &&
            !startsWithNoCase(buffer.uri, "data:application/octet-stream;") &&
            !startsWithNoCase(buffer.uri, "data:application/gltf-buffer;") &&
            !ctx.recoverable(name + ".uri", "BUFFER_DATA_URI_MIME_TYPE_INVALID",
                             quoteEscaped(buffer.uri.substr(0, buffer.uri.find(';'))) +
                                 " is not application/octet-stream or application/gltf-buffer")) {
            return false;
        }
        if (!glbBinBytes || !buffer.uri.empty()) {
            continue;
        }
        if (b > 0) {
            return ctx.fail(name +
                            ": BUFFER_MISSING_GLB_DATA: has no uri, but only buffers[0] can "
                            "refer to the GLB's BIN chunk");
        }
        if (*glbBinBytes > buffer.data.size() + 3 &&
            !ctx.recoverable(name, "BUFFER_GLB_CHUNK_TOO_BIG",
                             "the BIN chunk is " + str(*glbBinBytes) +
                                 " bytes, more than byteLength " + str(buffer.data.size()) +
                                 " and up to 3 bytes of padding")) {
            return false;
        }
    }
    return true;
}

}  // namespace morph::io::gltf
