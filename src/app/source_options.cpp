// The input options every subcommand shares, and the small helpers of the command layer.
#include <charconv>
#include <cmath>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "io/input_limits.h"

namespace morph::app {

void printError(const std::string& message) {
    std::fprintf(stderr, "vkmorph: error: %s\n", message.c_str());
}

namespace {

// A comma-separated list of finite floats within +-kMaxAbsWeight, e.g. "0.5,0.25,1".
std::optional<std::vector<float>> parseWeights(std::string_view text, std::string* error) {
    std::vector<float> weights;
    size_t start = 0;
    char bound[32];
    std::snprintf(bound, sizeof(bound), "%g", static_cast<double>(io::kMaxAbsWeight));
    while (true) {
        const size_t comma = text.find(',', start);
        const std::string_view item =
            text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
        float value = 0.0f;
        const char* end = item.data() + item.size();
        const auto [ptr, ec] = std::from_chars(item.data(), end, value);
        if (item.empty() || ec != std::errc() || ptr != end) {
            *error = "--weights '" + std::string(text) + "': '" + std::string(item) +
                     "' is not a number";
            return std::nullopt;
        }
        if (!std::isfinite(value) || std::abs(value) > io::kMaxAbsWeight) {
            *error = "--weights '" + std::string(text) + "': '" + std::string(item) +
                     "' is outside [-" + bound + ", " + bound + "]";
            return std::nullopt;
        }
        weights.push_back(value);
        if (comma == std::string_view::npos) {
            break;
        }
        start = comma + 1;
    }
    return weights;
}

}  // namespace

void SourceOptions::add(CLI::App* command, Timing timing, Input input) {
    command
        ->add_option("input", args.path,
                     "The input, detected by content: a neutral OBJ mesh (its poses given with "
                     "--target), a scene file (JSON, docs/SCENES.md), or a glTF 2.0 asset "
                     "(.gltf or .glb)")
        ->required(input == Input::Required)
        ->type_name("NEUTRAL.obj|SCENE.json|FILE.gltf|FILE.glb");
    command
        ->add_option("--target", args.targetPaths,
                     "OBJ input: a morph target pose with the neutral's vertex order; repeat for "
                     "more (none: the mesh as it is)")
        ->type_name("POSE.obj")
        ->take_all();
    command->add_option("--scene", args.gltfScene, "glTF input: scene N (default: the asset's)")
        ->check(CLI::Range(0, 1 << 20))
        ->type_name("N");
    command
        ->add_option("--animation", args.animation,
                     "glTF input: the animation by index or name (default: the first)")
        ->type_name("N|NAME");
    command->add_flag("--loop", args.loop,
                      "glTF input: wrap time by the animation's duration instead of clamping");
    mWeights = command
                   ->add_option("--weights", mWeightsText,
                                "One weight per target, e.g. 0.5,0.25, for every drawn mesh and "
                                "every frame (overrides the input's own weights)")
                   ->type_name("w1,w2,..");
    command->add_flag("--ping-pong", args.pingPong,
                      "OBJ input: animate 0 -> 1 -> 0 instead of 0 -> 1 (a seamless loop)");
    mPeriod = command
                  ->add_option("--period", mPeriodSeconds,
                               "OBJ input: the period of the pose sequence in seconds (default 2)")
                  ->check(CLI::Range(1e-3, 1e6))
                  ->type_name("SECONDS");
    if (timing != Timing::FramesOnly) {
        mTimeOption = command->add_option("--time", mTime, "The pose at time T seconds")
                          ->check(CLI::Range(-1e9, 1e9))
                          ->type_name("T");
    }
    if (timing != Timing::TimeOnly) {
        mFrames = command
                      ->add_option("--frames", mFrameCount,
                                   "N frames over the input's time range: one period of an OBJ "
                                   "sequence, a scene's duration, a glTF animation")
                      ->check(CLI::Range(1u, kMaxFrames))
                      ->type_name("N");
        if (timing == Timing::FramesOnly) {
            mFrames->required();
        }
    }
    if (mTimeOption != nullptr && mFrames != nullptr) {
        mTimeOption->excludes(mFrames);
    }
}

bool SourceOptions::finish(std::string* error) {
    if (mWeights->count() > 0) {
        args.weights = parseWeights(mWeightsText, error);
        if (!args.weights) {
            return false;
        }
    }
    if (mPeriod->count() > 0) {
        args.periodSeconds = mPeriodSeconds;
    }
    if (mTimeOption != nullptr && mTimeOption->count() > 0) {
        args.time = mTime;
    }
    if (mFrames != nullptr && mFrames->count() > 0) {
        args.frameCount = mFrameCount;
    }
    return true;
}

}  // namespace morph::app
