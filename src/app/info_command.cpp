// `vkmorph info`: what an input holds (any kind), and with --time the weights and world
// transform of every drawn instance at that time.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "app/commands.h"

namespace morph::app {

void InfoCommand::addOptions(CLI::App* command) {
    source.add(command, SourceOptions::Timing::TimeOnly);
}

bool InfoCommand::finish(std::string* error) {
    return source.finish(error);
}

int runInfo(const InfoCommand& command) {
    const SourceArgs& args = command.source.args;
    const std::unique_ptr<MorphSource> source = openSource(args);
    if (!source) {
        return kExitUsage;
    }
    const double t = args.time.value_or(source->startTime());
    if ((args.time || args.weights) && !source->framesStayFinite({&t, 1})) {
        return kExitUsage;
    }
    std::printf("%s\n", args.path.c_str());
    for (const std::string& line : source->describeLines()) {
        std::printf("%s\n", line.c_str());
    }
    if (source->animated()) {
        std::printf("time range: %.6g s to %.6g s%s\n", source->startTime(),
                    source->startTime() + source->duration(), source->loops() ? ", looping" : "");
    }
    std::printf("instances: %zu\n", source->instances().size());
    if (args.time || args.weights) {
        const FrameInput frame = source->frameAt(t);
        std::printf("at t = %.9g s:\n", t);
        const std::vector<std::string>& names = source->instanceNames();
        for (size_t i = 0; i < frame.models.size(); ++i) {
            std::string weights;
            for (float w : frame.weights[i]) {
                char value[32];
                std::snprintf(value, sizeof(value), "%s%.6g", weights.empty() ? "" : ",",
                              static_cast<double>(w));
                weights += value;
            }
            const glm::vec3 origin(frame.models[i][3]);
            std::printf("  instance %zu%s: weights [%s], origin (%.6g, %.6g, %.6g)\n", i,
                        i < names.size() ? (" " + names[i]).c_str() : "", weights.c_str(),
                        static_cast<double>(origin.x), static_cast<double>(origin.y),
                        static_cast<double>(origin.z));
        }
    }
    return kExitOk;
}

}  // namespace morph::app
