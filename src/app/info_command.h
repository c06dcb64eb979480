// `vkmorph info`: what the input holds, and with --time the weights and transforms at T.
#pragma once

#include "app/morph_source.h"

namespace morph::app {

struct InfoCommand {
    SourceArgs source;
};

int runInfo(const InfoCommand& command);

}  // namespace morph::app
