#include "io/scene_loader.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <glm/geometric.hpp>

#include "io/file_read.h"
#include "io/scene_parser.h"

namespace morph::io {
namespace scene {

using namespace json;  // the location and message helpers

std::optional<SceneFile> SceneParser::parse(std::string_view text) {
    std::string problem;
    const std::optional<Json> root = json::parseDocument(text, kMaxDepth, &problem);
    if (!root) {
        fileFail(problem);
        return std::nullopt;
    }
    try {
        if (!parseDocument(*root)) {
            return std::nullopt;
        }
    } catch (const Json::exception& ex) {
        // Every access is type-checked first; this is a backstop, not a code path.
        fileFail("internal error reading the scene: " + jsonMessage(ex.what()));
        return std::nullopt;
    }
    return std::move(mScene);
}

bool SceneParser::readVec3(const Json& value, const std::string& location, glm::dvec3* out) {
    double xyz[3];
    if (!readNumbers(value, location, 3, "[x, y, z]", kMaxAbsCoordinate, xyz)) {
        return false;
    }
    *out = glm::dvec3(xyz[0], xyz[1], xyz[2]);
    return true;
}

bool SceneParser::readQuat(const Json& value, const std::string& location, glm::dquat* out) {
    double xyzw[4];
    // Any scale is fine (the track normalizes), so the bound is only against overflow.
    if (!readNumbers(value, location, 4, "[x, y, z, w]", kMaxAbsCoordinate, xyzw)) {
        return false;
    }
    // The file writes x, y, z, w (as glTF does); glm's constructor takes w first.
    const glm::dquat q(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
    if (!(glm::length(q) > 1e-12)) {
        return fail(location, "a zero-length quaternion is not a rotation");
    }
    *out = q;
    return true;
}

bool SceneParser::readEaseName(const Json& value, const std::string& location, Ease* out) {
    if (!value.is_string()) {
        return fail(location, std::string("expected an ease name (") + kEaseNames + "), got " +
                                  describe(value));
    }
    const std::optional<Ease> ease = parseEase(value.get_ref<const std::string&>());
    if (!ease) {
        return fail(location, "unknown ease " + quote(value.get_ref<const std::string&>()) +
                                  " (expected " + kEaseNames + ")");
    }
    *out = *ease;
    return true;
}

// One name for every segment, or a list of one per segment.
bool SceneParser::readEases(const Json& value, const std::string& location, size_t segments,
                            std::vector<Ease>* out) {
    out->clear();
    if (value.is_string()) {
        Ease ease = Ease::Linear;
        if (!readEaseName(value, location, &ease)) {
            return false;
        }
        out->push_back(ease);
        return true;
    }
    if (!value.is_array()) {
        return fail(location, std::string("expected an ease name (") + kEaseNames +
                                  ") or a list of one per segment, got " + describe(value));
    }
    if (value.size() != segments) {
        return fail(location, "expected " + plural(segments, "ease", "eases") +
                                  " (one per segment), got " + std::to_string(value.size()));
    }
    out->resize(segments);
    for (size_t i = 0; i < segments; ++i) {
        if (!readEaseName(value[i], element(location, i), &(*out)[i])) {
            return false;
        }
    }
    return true;
}

// A key time: seconds, or a fraction of the duration in [0, 1].
bool SceneParser::readTime(const Json& value, const std::string& location, double* out) {
    if (mTimeUnits == TimeUnits::Fraction) {
        if (!value.is_number()) {
            return fail(location, "expected a number, got " + describe(value));
        }
        const double t = value.get<double>();
        if (!(t >= 0.0 && t <= 1.0)) {
            return fail(location,
                        formatNumber(t) + " is out of range [0, 1] (time_units is \"fraction\")");
        }
        *out = t;
        return true;
    }
    return readNumber(value, location, -kMaxAbsTime, kMaxAbsTime, out);
}

bool SceneParser::checkIncreasing(double t, double previous, const std::string& location) {
    if (!(t > previous)) {
        return fail(location, "times must increase (" + formatNumber(t) + " after " +
                                  formatNumber(previous) + ")");
    }
    return true;
}

// A path relative to the scene's folder, resolved. Kept inside that folder so that a scene
// from elsewhere cannot make the renderer read arbitrary files.
bool SceneParser::readMeshPath(const Json& value, const std::string& location, std::string* out) {
    std::string text;
    if (!readString(value, location, &text)) {
        return false;
    }
    if (text.empty()) {
        return fail(location, "expected a file name, got an empty string");
    }
    if (text.find('\0') != std::string::npos) {
        return fail(location, "a file name cannot contain a NUL character");
    }
    const std::filesystem::path relative(text);
    const bool escapes =
        relative.has_root_name() || relative.has_root_directory() ||
        std::any_of(relative.begin(), relative.end(),
                    [](const std::filesystem::path& part) { return part == ".."; });
    if (escapes) {
        return fail(location, quote(text) +
                                  " must be a relative path inside the scene file's folder "
                                  "(no absolute paths, no '..')");
    }
    *out = (mFolder / relative).lexically_normal().string();
    return true;
}

bool SceneParser::parseMesh(const Json& root) {
    const Json* mesh = nullptr;
    if (!require(root, "mesh", "", &mesh)) {
        return false;
    }
    const char* shape =
        "{\"neutral\": \"file.obj\", \"targets\": [...]} or "
        "{\"gltf\": \"file.gltf\"}";
    if (!expectObject(*mesh, "mesh", shape) ||
        !checkKeys(*mesh, "mesh", {"neutral", "targets", "gltf"})) {
        return false;
    }
    const Json* neutral = find(*mesh, "neutral");
    const Json* targets = find(*mesh, "targets");
    const Json* gltf = find(*mesh, "gltf");
    if (neutral != nullptr && gltf != nullptr) {
        return fail("mesh", "give either \"neutral\" (with \"targets\") or \"gltf\", not both");
    }
    if (gltf != nullptr) {
        if (targets != nullptr) {
            return fail("mesh.targets",
                        "a glTF file brings its own targets; \"targets\" goes with \"neutral\"");
        }
        mHasTargetCount = false;
        return readMeshPath(*gltf, "mesh.gltf", &mScene.gltfPath);
    }
    if (neutral == nullptr) {
        return fail("mesh", "missing key 'neutral' (an OBJ file) or 'gltf'");
    }
    if (!readMeshPath(*neutral, "mesh.neutral", &mScene.neutralPath)) {
        return false;
    }
    if (targets == nullptr) {
        return true;
    }
    if (!targets->is_array()) {
        return fail("mesh.targets", "expected a list of OBJ file names, got " + describe(*targets));
    }
    if (targets->size() > kMaxTargets) {
        return fail("mesh.targets", std::to_string(targets->size()) +
                                        " targets, over the limit of " +
                                        std::to_string(kMaxTargets));
    }
    mScene.targetPaths.resize(targets->size());
    for (size_t i = 0; i < targets->size(); ++i) {
        if (!readMeshPath((*targets)[i], element("mesh.targets", i), &mScene.targetPaths[i])) {
            return false;
        }
    }
    return true;
}

bool SceneParser::parseSettings(const Json& root) {
    if (const Json* v = find(root, "frame_rate")) {
        if (!readPositive(*v, "frame_rate", kMaxFrameRate, &mFrameRate)) {
            return false;
        }
    }
    if (const Json* v = find(root, "time_units")) {
        std::string units;
        if (!readString(*v, "time_units", &units)) {
            return false;
        }
        if (units == "seconds") {
            mTimeUnits = TimeUnits::Seconds;
        } else if (units == "fraction") {
            mTimeUnits = TimeUnits::Fraction;
        } else {
            return fail("time_units", "expected \"seconds\" or \"fraction\", got " + quote(units));
        }
    }
    if (const Json* v = find(root, "duration")) {
        double duration = 0.0;
        if (!readPositive(*v, "duration", kMaxDuration, &duration)) {
            return false;
        }
        mDuration = duration;
    }
    if (const Json* v = find(root, "loop"); v != nullptr && !readBool(*v, "loop", &mLoop)) {
        return false;
    }
    if (const Json* v = find(root, "constant_speed");
        v != nullptr && !readBool(*v, "constant_speed", &mSettings.constantSpeed)) {
        return false;
    }
    if (const Json* v = find(root, "path")) {
        std::string name;
        if (!readString(*v, "path", &name)) {
            return false;
        }
        const std::optional<PathKind> kind = parsePathKind(name);
        if (!kind) {
            return fail("path", "unknown path " + quote(name) +
                                    " (expected linear, catmull-rom or bezier)");
        }
        mSettings.path = *kind;
    }
    if (const Json* v = find(root, "squash_stretch")) {
        if (!parseSquashStretch(*v)) {
            return false;
        }
    }
    return true;
}

bool SceneParser::parseSquashStretch(const Json& value) {
    SquashStretchSettings& settings = mSettings.squashStretch;
    if (value.is_boolean()) {
        settings.enabled = value.get<bool>();
        return true;
    }
    if (!value.is_object()) {
        return fail("squash_stretch",
                    "expected true, false or an object {\"enabled\": true, \"strength\": "
                    "0.5, \"max_stretch\": 1.8}, got " +
                        describe(value));
    }
    if (!checkKeys(value, "squash_stretch", {"enabled", "strength", "max_stretch"})) {
        return false;
    }
    // Writing the object at all asks for the effect; "enabled": false turns it off again.
    settings.enabled = true;
    if (const Json* v = find(value, "enabled");
        v != nullptr && !readBool(*v, "squash_stretch.enabled", &settings.enabled)) {
        return false;
    }
    if (const Json* v = find(value, "strength");
        v != nullptr &&
        !readNumber(*v, "squash_stretch.strength", 0.0, 100.0, &settings.strength)) {
        return false;
    }
    if (const Json* v = find(value, "max_stretch");
        v != nullptr &&
        !readNumber(*v, "squash_stretch.max_stretch", 1.0, 100.0, &settings.maxStretch)) {
        return false;
    }
    return true;
}

bool SceneParser::parseDocument(const Json& root) {
    static constexpr std::initializer_list<const char*> kTopLevelKeys = {
        "mesh",      "duration", "frame_rate",      "time_units",
        "keyframes", "path",     "bezier_controls", "constant_speed",
        "ease",      "loop",     "squash_stretch",  "weights"};
    if (!expectObject(root, "", "{\"mesh\": ..., \"keyframes\": [...]}") ||
        !checkKeys(root, "", kTopLevelKeys) || !parseMesh(root) || !parseSettings(root) ||
        !parseKeyframes(root) || !parseBezierControls(root) || !parseWeights(root)) {
        return false;
    }
    if (!mHasKeyframes && mWeightTracks.empty()) {
        return fail("", "a scene needs \"keyframes\" (at least 2) or \"weights\", or both");
    }
    if (!resolveDuration()) {
        return false;
    }
    toSeconds();
    if (!checkLoop() || !buildTracks(root)) {
        return false;
    }
    mScene.path = mPath;
    return true;
}

}  // namespace scene

std::optional<SceneFile> parseScene(std::string_view json, const std::filesystem::path& path,
                                    std::string* error) {
    scene::SceneParser parser(path, error);
    try {
        return parser.parse(json);
    } catch (const std::bad_alloc&) {
        if (error != nullptr) {
            *error = path.string() + ": out of memory reading the scene";
        }
        return std::nullopt;
    }
}

std::optional<SceneFile> loadScene(const std::filesystem::path& path, std::string* error) {
    const std::optional<std::string> text = readFileBounded(path, scene::kMaxFileBytes, error);
    if (!text) {
        return std::nullopt;
    }
    return parseScene(*text, path, error);
}

}  // namespace morph::io
