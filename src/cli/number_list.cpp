#include "cli/number_list.h"

#include <cmath>

#include <CLI/CLI.hpp>

namespace morph::cli {

std::vector<std::string_view> splitList(std::string_view text) {
    std::vector<std::string_view> items;
    size_t start = 0;
    while (true) {
        const size_t comma = text.find(',', start);
        items.push_back(
            text.substr(start, comma == std::string_view::npos ? text.npos : comma - start));
        if (comma == std::string_view::npos) {
            return items;
        }
        start = comma + 1;
    }
}

bool parseSize(std::string_view text, uint32_t maxSide, uint32_t* width, uint32_t* height,
               std::string* error) {
    const size_t x = text.find_first_of("xX");
    const std::optional<uint32_t> w =
        x == std::string_view::npos ? std::nullopt : parseNumber<uint32_t>(text.substr(0, x));
    const std::optional<uint32_t> h =
        x == std::string_view::npos ? std::nullopt : parseNumber<uint32_t>(text.substr(x + 1));
    if (!w || !h) {
        *error = "--size '" + std::string(text) + "': expected WIDTHxHEIGHT, e.g. 512x512";
        return false;
    }
    if (*w == 0 || *h == 0 || *w > maxSide || *h > maxSide) {
        *error =
            "--size '" + std::string(text) + "': each side must be 1.." + std::to_string(maxSide);
        return false;
    }
    *width = *w;
    *height = *h;
    return true;
}

namespace {

// The value as CLI11 converts it (the same reader, so what is checked is what is stored): an
// empty message when it is finite, or when it is no number at all (CLI11's conversion then says
// so itself).
template <typename T>
CLI::Validator finiteNumber() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            T value{};
            if (!CLI::detail::lexical_cast(text, value) || std::isfinite(value)) {
                return {};
            }
            return "'" + text + "' is not a finite number";
        },
        "");
}

template <typename T>
CLI::Option* addFinite(CLI::App* command, const std::string& name, T& value,
                       const std::string& help) {
    return command->add_option(name, value, help)->check(finiteNumber<T>());
}

}  // namespace

CLI::Option* addNumberOption(CLI::App* command, const std::string& name, double& value,
                             const std::string& help) {
    return addFinite(command, name, value, help);
}

CLI::Option* addNumberOption(CLI::App* command, const std::string& name, float& value,
                             const std::string& help) {
    return addFinite(command, name, value, help);
}

}  // namespace morph::cli
