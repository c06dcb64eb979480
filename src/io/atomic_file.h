// Writing files so that readers (and users whose run failed) never see a partial file: the data
// goes to a temporary name beside the target, is flushed, then renamed over the target.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace morph::io {

// Writes `bytes` to `path` atomically. On failure removes the temporary file, leaves `path` as it
// was, and sets *error to one line naming the file and the reason.
bool writeFileAtomically(const std::filesystem::path& path, std::string_view bytes,
                         std::string* error);

}  // namespace morph::io
