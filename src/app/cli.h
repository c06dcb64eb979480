// Command-line front end: parses with CLI11 and hands the options to app/commands.h.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace morph::app {

int runCli(int argc, char** argv);

// "WxH" with both sides in 1..maxSide; on failure returns false and sets *error.
bool parseSize(std::string_view text, uint32_t maxSide, uint32_t* width, uint32_t* height,
               std::string* error);

// A comma-separated list of finite floats, e.g. "0.5,0.25,1".
std::optional<std::vector<float>> parseWeights(std::string_view text, std::string* error);

}  // namespace morph::app
