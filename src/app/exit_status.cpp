#include "app/exit_status.h"

#include <cstdio>

namespace morph::app {

void printError(const std::string& message) {
    std::fprintf(stderr, "vkmorph: error: %s\n", message.c_str());
}

}  // namespace morph::app
