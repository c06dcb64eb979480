// The one reader of the command line's number lists and sizes: comma-separated items ("0.5,1",
// "1e4,1e5"), each read whole by std::from_chars (no spaces, no '+'), and WIDTHxHEIGHT. What a
// value means, and the message that says it is wrong, is the caller's. Also the one declaration
// of a floating-point option, which owns the check that its value is finite.
#pragma once

#include <charconv>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace morph::cli {

// Every item of the list, empty ones included: "1,,2" is {"1", "", "2"} and "" is {""}.
std::vector<std::string_view> splitList(std::string_view text);

// The item as one number of type T (float, double, an integer type), or nullopt when it is empty
// or anything of it is left over. Floating-point results may be infinite or NaN ("inf", "nan"):
// the caller bounds them.
template <typename T>
std::optional<T> parseNumber(std::string_view item) {
    T value{};
    const char* end = item.data() + item.size();
    const auto [ptr, ec] = std::from_chars(item.data(), end, value);
    if (item.empty() || ec != std::errc() || ptr != end) {
        return std::nullopt;
    }
    return value;
}

// --size "WxH" (or "WXH") with both sides in 1..maxSide; false with *error naming the option.
bool parseSize(std::string_view text, uint32_t maxSide, uint32_t* width, uint32_t* height,
               std::string* error);

// Declares a floating-point option on `command` (every double or float option is declared so)
// with the check every such value gets before the option's own range: what CLI11 reads must be
// a finite number of the option's type. "nan", "inf" and "1e39" for a float are a usage error,
// "--time: 'nan' is not a finite number", exit 2. The caller chains its range check after it.
CLI::Option* addNumberOption(CLI::App* command, const std::string& name, double& value,
                             const std::string& help);
CLI::Option* addNumberOption(CLI::App* command, const std::string& name, float& value,
                             const std::string& help);

}  // namespace morph::cli
