// One-line message text shared by every layer: counts with their noun and numbers in their
// shortest form. These live in core, not io, because core writes messages too (evaluateAsset,
// the tracks) and may not depend on io; io/messages.h builds on them with what quotes text taken
// from a file, which only readers need.
#pragma once

#include <charconv>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace morph {

// "1 vertex", "38 vertices": error messages read as sentences.
inline std::string plural(uint64_t count, std::string_view singular, std::string_view pluralForm) {
    return std::to_string(count) + " " + std::string(count == 1 ? singular : pluralForm);
}

// Shortest round-trip form of a double: "3.5e+38", "0.25".
inline std::string formatNumber(double value) {
    char buffer[32];
    const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
    return std::string(buffer, result.ec == std::errc() ? result.ptr : buffer);
}

// The expected-failure convention (STYLE.md, Errors): sets *error when given, returns false.
inline bool fail(std::string* error, std::string message) {
    if (error != nullptr) {
        *error = std::move(message);
    }
    return false;
}

// The optimal-string-alignment edit distance: the fewest single-character insertions,
// deletions, substitutions and swaps of two adjacent characters that turn a into b, with no
// substring edited twice ("wieghts" -> "weights" is 1). O(|a|·|b|) time.
size_t editDistance(std::string_view a, std::string_view b);

// The candidate nearest `word` by editDistance, if it is near enough to be a likely typo: at
// most 2 edits, and at most a third of the longer word's length rounded up (so "ab" is not taken
// for "cd"), leading dashes left out of both. Ties go to the first candidate. Empty when none
// qualifies.
std::string closestMatch(std::string_view word, std::span<const std::string> candidates);

// Help text wrapped to `width` columns, at spaces. A line longer than that keeps its own hanging
// indent on the lines it continues on: where its text resumes after its first run of two or
// more spaces (the description column of "  --out FILE    Output ..." or "  render    Render
// ..."), else its leading spaces. A word longer than a line stands alone on its line. Short lines
// are kept as they are.
std::string wrapColumns(std::string_view text, size_t width);

}  // namespace morph
