// The text both Wavefront formats share (OBJ geometry, MTL material libraries): whitespace
// separated tokens on lines, numbers written as C's strtof reads them.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string_view>
#include <system_error>

namespace morph::io::obj_text {

inline bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// Splits a line into whitespace-separated tokens without allocating.
class Tokens {
public:
    explicit Tokens(std::string_view line) : mRest(line) {}

    bool next(std::string_view* token) {
        size_t begin = 0;
        while (begin < mRest.size() && isSpace(mRest[begin])) {
            ++begin;
        }
        if (begin == mRest.size()) {
            mRest = {};
            return false;
        }
        size_t end = begin;
        while (end < mRest.size() && !isSpace(mRest[end])) {
            ++end;
        }
        *token = mRest.substr(begin, end - begin);
        mRest.remove_prefix(end);
        return true;
    }

    // What is left of the line, without surrounding whitespace: a file name may hold spaces.
    std::string_view rest() const {
        std::string_view text = mRest;
        while (!text.empty() && isSpace(text.front())) {
            text.remove_prefix(1);
        }
        while (!text.empty() && isSpace(text.back())) {
            text.remove_suffix(1);
        }
        return text;
    }

private:
    std::string_view mRest;
};

enum class NumberStatus { Ok, Garbage, NonFinite };

inline NumberStatus parseFloat(std::string_view token, float* value) {
    // from_chars rejects a leading '+', which some exporters write.
    if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') {
        token.remove_prefix(1);
    }
    const char* first = token.data();
    const char* last = token.data() + token.size();
    if (first == last) {
        return NumberStatus::Garbage;
    }
    auto [ptr, ec] = std::from_chars(first, last, *value);
    if (ec == std::errc::result_out_of_range && ptr == last) {
        // Out of float range: a tiny value is an honest zero, a huge one cannot be stored.
        double wide = 0.0;
        auto [widePtr, wideEc] = std::from_chars(first, last, wide);
        if (wideEc != std::errc() || widePtr != last) {
            return NumberStatus::NonFinite;
        }
        *value = static_cast<float>(wide);
        return std::isfinite(*value) ? NumberStatus::Ok : NumberStatus::NonFinite;
    }
    if (ec != std::errc() || ptr != last) {
        return NumberStatus::Garbage;
    }
    return std::isfinite(*value) ? NumberStatus::Ok : NumberStatus::NonFinite;
}

}  // namespace morph::io::obj_text
