#include "io/messages.h"

namespace morph::io {

std::string sanitize(std::string_view text, size_t maxLength) {
    std::string out;
    for (size_t i = 0; i < text.size() && i < maxLength; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
    }
    if (text.size() > maxLength) {
        out += "...";
    }
    return out;
}

std::string quote(std::string_view text) {
    return "'" + sanitize(text, kMaxQuoted) + "'";
}

std::string quoteEscaped(std::string_view text) {
    constexpr size_t kMaxShown = 80;
    std::string out = "'";
    for (size_t i = 0; i < text.size() && i < kMaxShown; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c < 0x20 || c == 0x7f) {
            static constexpr char kHex[] = "0123456789abcdef";
            out += "\\x";
            out += kHex[c >> 4];
            out += kHex[c & 0xf];
        } else {
            out += static_cast<char>(c);
        }
    }
    if (text.size() > kMaxShown) {
        out += "...";
    }
    out += "'";
    return out;
}

}  // namespace morph::io
