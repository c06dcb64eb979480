#include "io/confined_path.h"

#include <system_error>

namespace morph::io {

namespace fs = std::filesystem;

namespace {

bool hasDotDotComponent(std::string_view path) {
    size_t begin = 0;
    while (begin <= path.size()) {
        size_t end = path.find_first_of("/\\", begin);
        if (end == std::string_view::npos) {
            end = path.size();
        }
        if (path.substr(begin, end - begin) == "..") {
            return true;
        }
        begin = end + 1;
    }
    return false;
}

}  // namespace

bool canonicalFolderOf(const fs::path& file, fs::path* folder, std::string* problem) {
    fs::path parent = file.parent_path();
    if (parent.empty()) {
        parent = ".";
    }
    std::error_code ec;
    *folder = fs::weakly_canonical(fs::absolute(parent, ec), ec);
    if (ec) {
        *problem = "cannot resolve its folder: " + ec.message();
        return false;
    }
    return true;
}

bool isInsideFolder(const fs::path& folder, const fs::path& path) {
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

bool confinedPath(const fs::path& folder, const fs::path& base, std::string_view relative,
                  fs::path* resolved, std::string* why) {
    if (relative.find('\0') != std::string_view::npos) {
        *why = "a NUL byte is not allowed";
        return false;
    }
    if (relative.empty()) {
        *why = "the path is empty";
        return false;
    }
    // A drive letter ("C:") or a backslash root is absolute on Windows, where the file was
    // probably written.
    if (relative[0] == '/' || relative[0] == '\\' || (relative.size() >= 2 && relative[1] == ':')) {
        *why = "absolute paths are not allowed";
        return false;
    }
    if (hasDotDotComponent(relative)) {
        *why = "'..' path components are not allowed";
        return false;
    }
    std::error_code ec;
    const fs::path candidate = fs::weakly_canonical(base / fs::path(std::string(relative)), ec);
    if (ec) {
        *why = "cannot resolve it: " + ec.message();
        return false;
    }
    if (!isInsideFolder(folder, candidate)) {
        *why = "it resolves (through a symbolic link) outside the asset's folder";
        return false;
    }
    *resolved = candidate;
    return true;
}

}  // namespace morph::io
