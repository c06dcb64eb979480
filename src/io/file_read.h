// Reading a whole file with its size checked before anything is allocated, so a huge or hostile
// file costs nothing. Shared by every loader.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace morph::io {

// The file's bytes, or nullopt with *error set to one line: "<file>: cannot open: <reason>",
// "<file>: the file is N bytes, over the limit of M", or "<file>: cannot read: <reason>".
std::optional<std::string> readFileBounded(const std::filesystem::path& path, uint64_t maxBytes,
                                           std::string* error);

}  // namespace morph::io
