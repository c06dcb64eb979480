#include "app/file_names.h"

#include <cctype>
#include <filesystem>

namespace morph::app {

bool isPngPath(const std::string& path) {
    const std::string ext = std::filesystem::path(path).extension().string();
    return ext == ".png" || ext == ".PNG";
}

bool hasExtension(const std::string& path, const char* extension) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return ext == extension;
}

}  // namespace morph::app
