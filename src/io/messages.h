// Text taken from a file, made fit for a one-line error message, on top of core's counts and
// numbers (core/messages.h). Every reader quotes through here, so a hostile token, key or URI
// can neither break the line nor turn it into a megabyte.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/messages.h"

namespace morph::io {

using morph::formatNumber;
using morph::plural;

// How much of a quoted token is shown before "...".
inline constexpr size_t kMaxQuoted = 40;

// The first maxLength characters of `text`, control characters replaced by '?', "..." when cut.
std::string sanitize(std::string_view text, size_t maxLength);

// A token, key or name from the file: 'text', sanitized to kMaxQuoted characters.
std::string quote(std::string_view text);

// A URI or other string whose exact bytes matter (the user must find that file or fix that
// string): 'text', up to 80 characters, control characters as \xNN.
std::string quoteEscaped(std::string_view text);

// A count, offset or index in a message.
inline std::string str(uint64_t value) {
    return std::to_string(value);
}

}  // namespace morph::io
