// What an output file's name says it is, for the checks of output options before anything runs.
#pragma once

#include <string>

namespace morph::app {

// Whether the name ends in .png or .PNG.
bool isPngPath(const std::string& path);

// Whether the name's extension is `extension` (".gif"), in any case.
bool hasExtension(const std::string& path, const char* extension);

}  // namespace morph::app
