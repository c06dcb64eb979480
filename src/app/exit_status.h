// How every command ends: its exit status, and the one error line on stderr that a failure
// ends with. 0 success, 1 runtime failure (Vulkan, I/O), 2 bad input or usage.
#pragma once

#include <string>

namespace morph::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// Prints "vkmorph: error: <message>" on stderr.
void printError(const std::string& message);

}  // namespace morph::app
