#include "io/file_read.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace morph::io {

std::optional<std::string> readFileBounded(const std::filesystem::path& path, uint64_t maxBytes,
                                           std::string* error) {
    const std::string name = path.string();
    auto failWith = [&](const std::string& problem) -> std::optional<std::string> {
        if (error != nullptr) {
            *error = name + ": " + problem;
        }
        return std::nullopt;
    };
    std::FILE* file = std::fopen(name.c_str(), "rb");
    if (file == nullptr) {
        return failWith(std::string("cannot open: ") + std::strerror(errno));
    }
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(file, &std::fclose);
    std::error_code ec;
    const uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) {
        return failWith("cannot read: " + ec.message());
    }
    if (size > maxBytes) {
        return failWith("the file is " + std::to_string(size) + " bytes, over the limit of " +
                        std::to_string(maxBytes));
    }
    std::string bytes(static_cast<size_t>(size), '\0');
    const size_t read = std::fread(bytes.data(), 1, bytes.size(), file);
    if (read != bytes.size() || std::ferror(file) != 0) {
        return failWith(std::string("cannot read: ") +
                        (std::ferror(file) != 0 ? std::strerror(errno) : "the file shrank"));
    }
    return bytes;
}

}  // namespace morph::io
