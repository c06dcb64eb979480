// The scene file reader (docs/SCENES.md), section by section: scene_loader.cpp reads the
// document, the mesh and the settings; scene_keyframes.cpp the keyframes, the Bezier controls,
// the duration and the loop rules; scene_weights.cpp the weight tracks, and builds the tracks.
// Internal to the io library; the interface is io/scene_loader.h.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/animation.h"
#include "core/easing.h"
#include "core/morph.h"
#include "io/input_limits.h"
#include "io/json_document.h"
#include "io/scene_loader.h"

namespace morph::io::scene {

using json::Json;

using namespace scene_limits;  // the limits of io/input_limits.h, weights as the CLI's
inline constexpr const char* kEaseNames = "linear, in, out, inout, smoothstep or cubic";

enum class TimeUnits { Seconds, Fraction };

// A key's time as read, before time_units turns fractions into seconds.
struct RawWeightTrack {
    size_t entry;  // index in "weights"
    uint32_t target;
    std::vector<WeightKey> keys;
    std::optional<std::vector<Ease>> ease;  // nullopt: the scene's default
};

class SceneParser : public json::JsonReader {
public:
    SceneParser(const std::filesystem::path& path, std::string* error)
        : JsonReader(path.string(), error), mPath(path), mFolder(path.parent_path()) {}

    std::optional<SceneFile> parse(std::string_view text);

private:
    // Values of the scene's own kinds (scene_loader.cpp).
    bool readVec3(const Json& value, const std::string& location, glm::dvec3* out);
    bool readQuat(const Json& value, const std::string& location, glm::dquat* out);
    bool readEaseName(const Json& value, const std::string& location, Ease* out);
    bool readEases(const Json& value, const std::string& location, size_t segments,
                   std::vector<Ease>* out);
    bool readTime(const Json& value, const std::string& location, double* out);
    bool checkIncreasing(double t, double previous, const std::string& location);
    bool readMeshPath(const Json& value, const std::string& location, std::string* out);

    // Sections, in the order parseDocument reads them.
    bool parseDocument(const Json& root);
    bool parseMesh(const Json& root);
    bool parseSettings(const Json& root);
    bool parseSquashStretch(const Json& value);
    bool parseKeyframes(const Json& root);
    bool parseBezierControls(const Json& root);
    bool resolveDuration();
    void toSeconds();
    std::string timeText(double seconds) const;
    bool checkLoop();
    bool parseWeights(const Json& root);
    bool readTarget(const Json& value, const std::string& location, size_t limit, uint32_t* out);
    bool parseWeightKeys(const Json& value, const std::string& location,
                         std::vector<WeightKey>* out);
    bool buildTracks(const Json& root);

    std::filesystem::path mPath;
    std::filesystem::path mFolder;

    SceneFile mScene;
    bool mHasTargetCount = true;  // false for a glTF mesh
    TimeUnits mTimeUnits = TimeUnits::Seconds;
    double mFrameRate = 30.0;
    std::optional<double> mDuration;
    bool mLoop = false;
    TrackSettings mSettings;
    bool mHasKeyframes = false;
    std::vector<Keyframe> mKeyframes;
    std::vector<RawWeightTrack> mWeightTracks;
};

}  // namespace morph::io::scene
