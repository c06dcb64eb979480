// Every command's options on the command line (CLI11), and the checks of their values. Each
// XOptions declares its command's options on a CLI::App, bound to the fields of the plain
// app::XCommand it holds, and finish() turns what was parsed into that struct: the numbers
// read, the names looked up, the combinations checked, each with its message. The run functions
// (app/*_command.h, bench/bench_command.h) see only the struct.
#pragma once

#include <string>

#include "app/diff_command.h"
#include "app/export_command.h"
#include "app/info_command.h"
#include "app/plan_command.h"
#include "app/render_command.h"
#include "app/view/view_command.h"
#include "app/view_settings.h"
#include "bench/bench_command.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace morph::cli {

// Bound by address: an options object stays where it was declared.
struct Pinned {
    Pinned() = default;
    Pinned(const Pinned&) = delete;
    Pinned& operator=(const Pinned&) = delete;
};

// The input and its timing, as every command takes them: INPUT, --target, --scene,
// --animation, --loop, --weights, --ping-pong, --period, and --time and/or --frames where the
// command has a use for them. Every command takes the same ones, so an option means the same
// thing everywhere and is rejected, with the reason, only where the input kind has no use for it
// (app::openSource).
class SourceOptions : Pinned {
public:
    enum class Timing { TimeOnly, FramesOnly, TimeOrFrames };
    // `bench` measures generated meshes when no INPUT is given, so its INPUT is optional.
    enum class Input { Required, Optional };
    void add(CLI::App* command, app::SourceArgs* args, Timing timing,
             Input input = Input::Required);
    // Moves the parsed values into the args (weights parsed and bounded). False with *error set
    // on a bad value.
    bool finish(std::string* error);

private:
    app::SourceArgs* mArgs = nullptr;
    std::string mWeightsText;
    double mTime = 0.0;
    uint32_t mFrameCount = 0;
    double mPeriodSeconds = 0.0;
    CLI::Option* mWeights = nullptr;
    CLI::Option* mTimeOption = nullptr;
    CLI::Option* mFrames = nullptr;
    CLI::Option* mPeriod = nullptr;
};

// How `render` and `view` see their input (core/camera.h does the math): --up, --camera,
// --look-at, --fov, --background, --gltf-camera, --shading (render::Shading), and the lit
// picture's --tone-map and --exposure (core/tone_map.h). Every number is checked: finite, yaw any
// angle, pitch in [-90, 90], distance > 0, fov in (0, 180), colour components in [0, 1],
// EYE != TARGET, |EV| <= 16.
class ViewOptions : Pinned {
public:
    void add(CLI::App* command);
    // Moves the parsed values into *view and the source's up axis and camera.
    bool finish(app::SourceArgs& source, app::ViewSettings* view, std::string* error);

private:
    std::string mUpText = "y";
    std::string mCameraText;
    std::string mLookAtText;
    std::string mBackgroundText;
    std::string mShadingText = "lit";
    std::string mToneMapText = "neutral";
    float mFovDegrees = kDefaultFovDegrees;
    float mExposureEv = 0.0f;
    int mGltfCamera = -1;
    CLI::Option* mCamera = nullptr;
    CLI::Option* mLookAt = nullptr;
    CLI::Option* mBackground = nullptr;
    CLI::Option* mGltfCameraOption = nullptr;
};

// --path vertex|compute|cpu, for render, export and view: the names are render's own
// (render::toString), so the list cannot drift.
void addPathOption(CLI::App* command, std::string& pathText, const std::string& help);

// --no-materials, for the commands that draw (render, view): every mesh in the classic single
// colour with both sides lit, whatever materials its file gives.
void addNoMaterialsOption(CLI::App* command, bool& noMaterials);

class RenderOptions : Pinned {
public:
    app::RenderCommand command;
    void add(CLI::App* app);
    bool finish(std::string* error);

private:
    SourceOptions mSource;
    ViewOptions mView;
    std::string mSizeText = "512x512";
    std::string mPathText = "vertex";
    std::string mFrameRangeText;
    double mFps = 0.0;
    bool mNoMsaa = false;
    bool mNoMaterials = false;
    bool mNoFrames = false;
    CLI::Option* mFpsOption = nullptr;
};

class ExportOptions : Pinned {
public:
    app::ExportCommand command;
    void add(CLI::App* app);
    bool finish(std::string* error);

private:
    SourceOptions mSource;
    std::string mPathText = "vertex";
};

class PlanOptions : Pinned {
public:
    app::PlanCommand command;
    void add(CLI::App* app);
    bool finish(std::string* error);

private:
    SourceOptions mSource;
    std::string mFormatText = "csv";
};

class InfoOptions : Pinned {
public:
    app::InfoCommand command;
    void add(CLI::App* app);
    bool finish(std::string* error);

private:
    SourceOptions mSource;
};

class DiffOptions : Pinned {
public:
    app::DiffCommand command;
    void add(CLI::App* app);
    bool finish(std::string* error);
};

class ViewCommandOptions : Pinned {
public:
    app::ViewCommand command;
    void add(CLI::App* app);
    bool finish(std::string* error);

private:
    SourceOptions mSource;
    ViewOptions mView;
    std::string mSizeText = "960x640";
    std::string mPathText = "vertex";
    bool mNoMsaa = false;
    bool mNoMaterials = false;
    bool mNoVsync = false;
    bool mNoUi = false;
    uint32_t mFrameCount = 0;
    CLI::Option* mFrames = nullptr;
};

class BenchOptions : Pinned {
public:
    bench::BenchCommand command;
    void add(CLI::App* app);
    bool finish(std::string* error);

private:
    // The checks of the input options against the sweep: the generated meshes' options need
    // no FILE, the input's own need one.
    bool checkInputAgainstSweep(std::string* error) const;

    SourceOptions mSource;
    std::string mVerticesText = "1e4,1e5,1e6,4e6";
    std::string mTargetsText = "1,8,64";
    std::string mActiveText;
    std::string mDensityText = "1";
    std::string mJointsText;
    std::string mDeltaFormatText = "f32";
    std::string mPathsText = "seed,cpu,vertex,compute,unmorphed";
    std::string mSizeText = "64x64";
    CLI::Option* mVertices = nullptr;
    CLI::Option* mTargets = nullptr;
    CLI::Option* mActive = nullptr;
    CLI::Option* mDensity = nullptr;
    CLI::Option* mJoints = nullptr;
    CLI::Option* mDeltaFormat = nullptr;
};

}  // namespace morph::cli
