// `vkmorph plan`: the per-frame timing of --frames frames, as CSV or JSON, optionally plotted.
#pragma once

#include <string>

#include "app/morph_source.h"

namespace morph::app {

enum class PlanFormat { Csv, Json };

struct PlanCommand {
    SourceArgs source;
    PlanFormat format = PlanFormat::Csv;
    std::string plotPath;  // optional PNG
};

int runPlan(const PlanCommand& command);

}  // namespace morph::app
