// The options every command shares: the input and its timing (SourceOptions), and for the
// commands that draw, the view (ViewOptions), the morph path and --no-materials. Only parsing and
// range checks live here; app::openSource checks the options against the input's kind, and
// core/camera.h places the camera.
#include <array>
#include <cmath>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "cli/command_options.h"
#include "cli/number_list.h"
#include "core/tone_map.h"
#include "io/input_limits.h"

namespace morph::cli {

namespace {

// A comma-separated list of finite floats within +-kMaxAbsWeight, e.g. "0.5,0.25,1".
std::optional<std::vector<float>> parseWeights(std::string_view text, std::string* error) {
    std::vector<float> weights;
    char bound[32];
    std::snprintf(bound, sizeof(bound), "%g", static_cast<double>(io::kMaxAbsWeight));
    for (std::string_view item : splitList(text)) {
        const std::optional<float> value = parseNumber<float>(item);
        if (!value) {
            *error = "--weights '" + std::string(text) + "': '" + std::string(item) +
                     "' is not a number";
            return std::nullopt;
        }
        if (!std::isfinite(*value) || std::abs(*value) > io::kMaxAbsWeight) {
            *error = "--weights '" + std::string(text) + "': '" + std::string(item) +
                     "' is outside [-" + bound + ", " + bound + "]";
            return std::nullopt;
        }
        weights.push_back(*value);
    }
    return weights;
}

// Finite numbers separated by commas, `minCount`..`maxCount` of them; *error names the option
// and quotes the text otherwise.
std::optional<std::vector<double>> parseNumbers(std::string_view text, const std::string& option,
                                                size_t minCount, size_t maxCount,
                                                const char* expected, std::string* error) {
    std::vector<double> values;
    const std::string quoted = option + " '" + std::string(text) + "'";
    for (std::string_view item : splitList(text)) {
        const std::optional<double> value = parseNumber<double>(item);
        if (!value || !std::isfinite(*value)) {
            *error = quoted + ": '" + std::string(item) + "' is not a finite number (expected " +
                     expected + ")";
            return std::nullopt;
        }
        values.push_back(*value);
    }
    if (values.size() < minCount || values.size() > maxCount) {
        *error = quoted + ": expected " + expected;
        return std::nullopt;
    }
    return values;
}

// Beyond this a coordinate or distance is a typo, and float32 view matrices lose every digit.
constexpr double kMaxCoordinate = 1e15;

std::string formatted(double value) {
    char text[32];
    std::snprintf(text, sizeof(text), "%g", value);
    return text;
}

}  // namespace

void SourceOptions::add(CLI::App* command, app::SourceArgs* args, Timing timing, Input input) {
    mArgs = args;
    command
        ->add_option("input", args->path,
                     "The input, detected by content: a neutral OBJ mesh (its poses given with "
                     "--target), a scene file (JSON, docs/SCENES.md), or a glTF 2.0 asset "
                     "(.gltf or .glb)")
        ->required(input == Input::Required)
        ->type_name("NEUTRAL.obj|SCENE.json|FILE.gltf|FILE.glb");
    command
        ->add_option("--target", args->targetPaths,
                     "OBJ input: a morph target pose with the neutral's vertex order; repeat for "
                     "more (none: the mesh as it is)")
        ->type_name("POSE.obj")
        ->take_all();
    command->add_option("--scene", args->gltfScene, "glTF input: scene N (default: the asset's)")
        ->check(CLI::Range(0, 1 << 20))
        ->type_name("N");
    command
        ->add_option("--animation", args->animation,
                     "glTF input: the animation by index or name (default: the first), or all: "
                     "every animation at once, on one clock")
        ->type_name("N|NAME|all");
    command->add_flag("--loop", args->loop,
                      "glTF input: wrap time by the animation's duration instead of clamping");
    mWeights = command
                   ->add_option("--weights", mWeightsText,
                                "One weight per target, e.g. 0.5,0.25, for every drawn mesh and "
                                "every frame (overrides the input's own weights)")
                   ->type_name("w1,w2,..");
    command->add_flag("--ping-pong", args->pingPong,
                      "OBJ input: animate 0 -> 1 -> 0 instead of 0 -> 1 (a seamless loop)");
    mPeriod = addNumberOption(command, "--period", mPeriodSeconds,
                              "OBJ input: the period of the pose sequence in seconds (default 2)")
                  ->check(CLI::Range(1e-3, 1e6))
                  ->type_name("SECONDS");
    if (timing != Timing::FramesOnly) {
        mTimeOption = addNumberOption(command, "--time", mTime, "The pose at time T seconds")
                          ->check(CLI::Range(-1e9, 1e9))
                          ->type_name("T");
    }
    if (timing != Timing::TimeOnly) {
        mFrames = command
                      ->add_option("--frames", mFrameCount,
                                   "N frames over the input's time range: one period of an OBJ "
                                   "sequence, a scene's duration, a glTF animation")
                      ->check(CLI::Range(1u, app::kMaxFrames))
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
        mArgs->weights = parseWeights(mWeightsText, error);
        if (!mArgs->weights) {
            return false;
        }
    }
    if (mPeriod->count() > 0) {
        mArgs->periodSeconds = mPeriodSeconds;
    }
    if (mTimeOption != nullptr && mTimeOption->count() > 0) {
        mArgs->time = mTime;
    }
    if (mFrames != nullptr && mFrames->count() > 0) {
        mArgs->frameCount = mFrameCount;
    }
    return true;
}

void ViewOptions::add(CLI::App* command) {
    command
        ->add_option("--up", mUpText,
                     "The model's up axis; the picture is turned so that it points up")
        ->check(CLI::IsMember({"y", "z", "-y", "-z"}))
        ->capture_default_str();
    mCamera = command
                  ->add_option("--camera", mCameraText,
                               "Orbit the centre of what is drawn: YAW degrees about the up axis "
                               "(0 looks from +Z, 90 from +X), PITCH degrees above the horizon "
                               "(-90..90), and DISTANCE (> 0) from the centre; without DISTANCE "
                               "the camera is fitted to what is drawn (default 30,20)")
                  ->type_name("YAW,PITCH[,DISTANCE]");
    mLookAt = command
                  ->add_option("--look-at", mLookAtText,
                               "Place the eye at EYE looking at TARGET, each x,y,z in the "
                               "(turned) world, e.g. 0,1,5:0,0,0")
                  ->type_name("EYE:TARGET");
    mLookAt->excludes(mCamera);
    CLI::Option* fov = addNumberOption(command, "--fov", mFovDegrees,
                                       "Vertical field of view in degrees, in (0, 180)")
                           ->type_name("DEGREES")
                           ->capture_default_str();
    mBackground =
        command
            ->add_option("--background", mBackgroundText,
                         "Background colour, components in 0..1 as written to the PNG "
                         "(0.5 is 128); A = 0 writes a transparent PNG (default 0.11,0.12,0.15,1)")
            ->type_name("R,G,B[,A]");
    mGltfCameraOption =
        command
            ->add_option("--gltf-camera", mGltfCamera,
                         "glTF input: view through the file's camera N (perspective or "
                         "orthographic, placed by its node)")
            ->type_name("N");
    mGltfCameraOption->excludes(mCamera)->excludes(mLookAt)->excludes(fov);
    std::vector<std::string> shadings;
    for (render::Shading each : render::kShadings) {
        shadings.emplace_back(render::toString(each));
    }
    command
        ->add_option("--shading", mShadingText,
                     "What the surface shows: lit; normals (the morphed world normal as "
                     "0.5 + 0.5 n); wireframe (the triangle edges); uv (TEXCOORD_0: fract(u, v) "
                     "in red, green, a checker in blue; flat grey without one); weights (each "
                     "vertex's displacement |sum w_k d_k|, black where no target moves to pale "
                     "yellow at the largest over the frames drawn)")
        ->check(CLI::IsMember(shadings))
        ->capture_default_str();
    std::vector<std::string> toneMaps;
    for (ToneMap each : kToneMaps) {
        toneMaps.emplace_back(toString(each));
    }
    command
        ->add_option("--tone-map", mToneMapText,
                     "How the lit picture's light becomes a display value, after --exposure: "
                     "neutral (Khronos PBR Neutral: base colours kept, highlights rolled off), "
                     "aces (Hill's ACES fit), none (clamped at 1, the picture before tone "
                     "mapping); the shading views are never tone mapped")
        ->check(CLI::IsMember(toneMaps))
        ->capture_default_str();
    addNumberOption(command, "--exposure", mExposureEv,
                    "Lit picture: multiply the light by 2^EV before the tone map, EV in " +
                        std::string("[-") + formatted(kMaxAbsExposureEv) + ", " +
                        formatted(kMaxAbsExposureEv) + "]")
        ->type_name("EV")
        ->capture_default_str();
}

bool ViewOptions::finish(app::SourceArgs& source, app::ViewSettings* settings, std::string* error) {
    app::ViewArgs& view = settings->view;
    std::array<float, 4>& background = settings->background;
    source.up = mUpText == "z"    ? UpAxis::PositiveZ
                : mUpText == "-z" ? UpAxis::NegativeZ
                : mUpText == "-y" ? UpAxis::NegativeY
                                  : UpAxis::PositiveY;
    if (mCamera->count() > 0) {
        const auto values =
            parseNumbers(mCameraText, "--camera", 2, 3, "YAW,PITCH or YAW,PITCH,DISTANCE", error);
        if (!values) {
            return false;
        }
        const double yaw = (*values)[0];
        const double pitch = (*values)[1];
        if (std::abs(yaw) > 1e6) {
            *error = "--camera '" + mCameraText + "': YAW " + formatted(yaw) +
                     " is outside [-1e6, 1e6] degrees";
            return false;
        }
        if (pitch < -90.0 || pitch > 90.0) {
            *error = "--camera '" + mCameraText + "': PITCH " + formatted(pitch) +
                     " is outside [-90, 90] degrees";
            return false;
        }
        if (values->size() == 3) {
            const double distance = (*values)[2];
            if (!(distance > 0.0) || distance > kMaxCoordinate) {
                *error = "--camera '" + mCameraText + "': DISTANCE " + formatted(distance) +
                         " must be > 0 and at most " + formatted(kMaxCoordinate);
                return false;
            }
            view.distance = static_cast<float>(distance);
        }
        view.yawDegrees = yaw;
        view.pitchDegrees = pitch;
    }
    if (mLookAt->count() > 0) {
        const size_t colon = mLookAtText.find(':');
        if (colon == std::string::npos || mLookAtText.find(':', colon + 1) != std::string::npos) {
            *error = "--look-at '" + mLookAtText + "': expected EYE:TARGET, each x,y,z";
            return false;
        }
        glm::dvec3 points[2];
        for (int i = 0; i < 2; ++i) {
            const std::string_view part =
                std::string_view(mLookAtText)
                    .substr(i == 0 ? 0 : colon + 1, i == 0 ? colon : std::string::npos);
            const auto values = parseNumbers(part, "--look-at", 3, 3,
                                             i == 0 ? "EYE as x,y,z" : "TARGET as x,y,z", error);
            if (!values) {
                return false;
            }
            for (int c = 0; c < 3; ++c) {
                if (std::abs((*values)[c]) > kMaxCoordinate) {
                    *error = "--look-at '" + mLookAtText + "': " + formatted((*values)[c]) +
                             " is outside [-1e15, 1e15]";
                    return false;
                }
                points[i][c] = (*values)[c];
            }
        }
        if (points[0] == points[1]) {
            *error = "--look-at '" + mLookAtText + "': EYE and TARGET are the same point";
            return false;
        }
        view.lookAt = std::make_pair(points[0], points[1]);
    }
    if (!(mFovDegrees > 0.0f && mFovDegrees < 180.0f)) {
        *error = "--fov " + formatted(static_cast<double>(mFovDegrees)) +
                 ": the field of view must be in (0, 180) degrees";
        return false;
    }
    view.fovDegrees = mFovDegrees;
    if (mBackground->count() > 0) {
        const auto values = parseNumbers(mBackgroundText, "--background", 3, 4,
                                         "R,G,B or R,G,B,A, each in 0..1", error);
        if (!values) {
            return false;
        }
        for (size_t c = 0; c < values->size(); ++c) {
            if ((*values)[c] < 0.0 || (*values)[c] > 1.0) {
                *error = "--background '" + mBackgroundText + "': " + formatted((*values)[c]) +
                         " is outside 0..1";
                return false;
            }
            background[c] = static_cast<float>((*values)[c]);
        }
        background[3] = values->size() == 4 ? static_cast<float>((*values)[3]) : 1.0f;
    }
    settings->shading = *render::parseShading(mShadingText);
    settings->toneMap = *parseToneMap(mToneMapText);
    if (std::abs(mExposureEv) > kMaxAbsExposureEv) {
        *error = "--exposure " + formatted(static_cast<double>(mExposureEv)) +
                 ": EV must be in [-" + formatted(kMaxAbsExposureEv) + ", " +
                 formatted(kMaxAbsExposureEv) + "]";
        return false;
    }
    settings->exposureEv = mExposureEv;
    if (mGltfCameraOption->count() > 0) {
        if (mGltfCamera < 0) {
            *error =
                "--gltf-camera " + std::to_string(mGltfCamera) + ": a camera index is 0 or more";
            return false;
        }
        source.gltfCamera = mGltfCamera;
    }
    return true;
}

void addPathOption(CLI::App* command, std::string& pathText, const std::string& help) {
    using render::MorphPath;
    command->add_option("--path", pathText, help)
        ->check(
            CLI::IsMember({render::toString(MorphPath::Vertex),
                           render::toString(MorphPath::Compute), render::toString(MorphPath::Cpu)}))
        ->capture_default_str();
}

void addNoMaterialsOption(CLI::App* command, bool& noMaterials) {
    command->add_flag("--no-materials", noMaterials,
                      "Ignore the files' materials: draw every mesh in the classic single colour, "
                      "both sides lit");
}

}  // namespace morph::cli
