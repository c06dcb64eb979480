#include "io/scene_loader.h"

#include "core/morph.h"
#include "io/file_read.h"
#include "io/json_depth.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <memory>
#include <set>
#include <system_error>
#include <utility>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

namespace morph::io {
namespace {

using Json = nlohmann::json;

// Limits, all checked before anything of that size is allocated. A scene is hand-written text
// of a few kilobytes; these leave room for generated ones and stop hostile ones early.
constexpr uintmax_t kMaxFileBytes = uintmax_t{16} << 20;
constexpr size_t kMaxKeyframes = 100000;  // per track
constexpr size_t kMaxTargets = 4096;
// The deepest real scene is 5 levels (bezier_controls[i][j][k] inside the root); the limit only
// keeps a file of 16 MiB of '[' from building a 16-million-level document.
constexpr size_t kMaxDepth = 32;
constexpr double kMaxFrameRate = 1000.0;
// Keeps duration · frame_rate <= 10^9, so a frame count always fits a uint32_t.
constexpr double kMaxDuration = 1e6;
constexpr double kMaxAbsTime = 1e6;
// Far beyond any scene (the bundled body has radius 1), and small enough that squared lengths,
// arc lengths and finite differences cannot overflow.
constexpr double kMaxAbsCoordinate = 1e6;
// Weights are bounded as the CLI's --weights are (core/morph.h).
constexpr double kMaxAbsWeight = morph::kMaxAbsWeight;
// Longest part of a user's text (a key, a token) that a one-line message repeats.
constexpr size_t kMaxQuoted = 40;
constexpr size_t kMaxJsonMessage = 200;

// Shortest round-trip form: "0.5", "1e+07", "inf".
std::string formatNumber(double value) {
    char buffer[32];
    const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
    return std::string(buffer, result.ec == std::errc() ? result.ptr : buffer);
}

// Text from the file made safe for a one-line message: cut short, control characters replaced.
std::string sanitize(std::string_view text, size_t maxLength) {
    std::string out;
    for (size_t i = 0; i < text.size() && i < maxLength; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
    }
    if (text.size() > maxLength) {
        out += "...";
    }
    return out;
}

std::string quote(std::string_view text) {
    return "'" + sanitize(text, kMaxQuoted) + "'";
}

std::string member(const std::string& location, std::string_view key) {
    return location.empty() ? std::string(key) : location + "." + std::string(key);
}

std::string element(const std::string& location, size_t index) {
    return location + "[" + std::to_string(index) + "]";
}

// The root has the empty path; messages call it "top level".
std::string shown(const std::string& location) {
    return location.empty() ? "top level" : location;
}

std::string plural(size_t count, const char* singular, const char* pluralForm) {
    return std::to_string(count) + " " + (count == 1 ? singular : pluralForm);
}

// What a value is, for "expected ..., got ..." messages: scalars show themselves.
std::string describe(const Json& value) {
    if (value.is_number_float()) {
        return formatNumber(value.get<double>());
    }
    if (value.is_number_integer() || value.is_boolean() || value.is_null()) {
        return value.dump();
    }
    if (value.is_string()) {
        return "the string " + quote(value.get_ref<const std::string&>());
    }
    if (value.is_array()) {
        return "an array of " + plural(value.size(), "element", "elements");
    }
    return std::string("an ") + value.type_name();  // object (binary never comes from JSON)
}

// nlohmann's own message without its "[json.exception.parse_error.101] " tag, on one line and
// short enough to read (an unterminated string would otherwise repeat the rest of the file).
std::string jsonMessage(const char* what) {
    std::string_view text(what);
    if (!text.empty() && text.front() == '[') {
        const size_t end = text.find("] ");
        if (end != std::string_view::npos) {
            text.remove_prefix(end + 2);
        }
    }
    return sanitize(text, kMaxJsonMessage);
}

// Builds the document like nlohmann's own parser, and also knows where it is: so an error names
// the JSON location (an overflowing number is reported at keyframes[2].position[0], not just
// "number overflow") and a duplicate key is an error instead of silently replacing the first.
// Nesting is bounded before it runs (findJsonTooDeep).
class DocumentBuilder final : public Json::json_sax_t {
public:
    Json root;
    std::string error;  // "<location>: <problem>" or "not valid JSON: ..."

    bool null() override { return place(Json(nullptr)); }
    bool boolean(bool value) override { return place(Json(value)); }
    bool number_integer(number_integer_t value) override { return place(Json(value)); }
    bool number_unsigned(number_unsigned_t value) override { return place(Json(value)); }
    bool number_float(number_float_t value, const string_t& /*text*/) override {
        return place(Json(value));
    }
    bool string(string_t& value) override { return place(Json(std::move(value))); }
    bool binary(binary_t& value) override { return place(Json::binary(std::move(value))); }

    bool start_object(std::size_t /*elements*/) override { return open(Json::object()); }
    bool start_array(std::size_t /*elements*/) override { return open(Json::array()); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }

    bool key(string_t& name) override {
        Frame& frame = mStack.back();
        if (!frame.keys.insert(name).second) {
            return fail(shown(frame.path), "duplicate key " + quote(name));
        }
        frame.key = std::move(name);
        return true;
    }

    bool parse_error(std::size_t /*position*/, const std::string& lastToken,
                     const Json::exception& ex) override {
        // 406: a number too large for a double (1e999). JSON has no inf or NaN, and nlohmann
        // rejects the overflow rather than storing inf.
        if (ex.id == 406) {
            return fail(shown(nextPath()),
                        "not a finite number: " + quote(lastToken) + " overflows a double");
        }
        error = "not valid JSON: " + jsonMessage(ex.what());
        return false;
    }

private:
    struct Frame {
        Json* value;
        std::string path;
        size_t count = 0;            // elements so far (arrays)
        std::string key;             // the key of the next value (objects)
        std::set<std::string> keys;  // every key so far (objects)
    };

    bool fail(const std::string& location, const std::string& problem) {
        error = location + ": " + problem;
        return false;
    }

    std::string nextPath() const {
        if (mStack.empty()) {
            return "";
        }
        const Frame& frame = mStack.back();
        if (frame.value->is_array()) {
            return element(frame.path, frame.count);
        }
        // Keys are the user's text; keep them printable in a path.
        return member(frame.path, sanitize(frame.key, kMaxQuoted));
    }

    Json* insert(Json value) {
        if (mStack.empty()) {
            root = std::move(value);
            return &root;
        }
        Frame& frame = mStack.back();
        if (frame.value->is_array()) {
            frame.value->push_back(std::move(value));
            ++frame.count;
            // Stays valid: the array grows again only after this child is closed.
            return &frame.value->back();
        }
        Json& slot = (*frame.value)[frame.key];
        slot = std::move(value);
        return &slot;
    }

    bool place(Json value) {
        insert(std::move(value));
        return true;
    }

    bool open(Json container) {
        std::string path = nextPath();
        Json* value = insert(std::move(container));
        mStack.push_back(Frame{value, std::move(path), 0, {}, {}});
        return true;
    }

    bool close() {
        mStack.pop_back();
        return true;
    }

    std::vector<Frame> mStack;
};

const Json* find(const Json& object, const char* key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

constexpr const char* kEaseNames = "linear, in, out, inout, smoothstep or cubic";

enum class TimeUnits { Seconds, Fraction };

// A key's time as read, before time_units turns fractions into seconds.
struct RawWeightTrack {
    size_t entry;  // index in "weights"
    uint32_t target;
    std::vector<WeightKey> keys;
    std::optional<std::vector<Ease>> ease;  // nullopt: the scene's default
};

class SceneParser {
public:
    SceneParser(const std::filesystem::path& path, std::string* error)
        : mPath(path), mFileName(path.string()), mFolder(path.parent_path()), mError(error) {}

    std::optional<SceneFile> parse(std::string_view text) {
        // The depth first, by the check every JSON reader shares, so that the builder's stack
        // and the document it builds stay small.
        if (const auto deep = findJsonTooDeep(text, kMaxDepth)) {
            fileFail(shown(deep->location) + ": nested more than " + std::to_string(kMaxDepth) +
                     " levels deep");
            return std::nullopt;
        }
        DocumentBuilder builder;
        bool parsed = false;
        try {
            parsed = Json::sax_parse(text.data(), text.data() + text.size(), &builder);
        } catch (const Json::exception& ex) {
            builder.error = "not valid JSON: " + jsonMessage(ex.what());
        }
        if (!parsed) {
            fileFail(builder.error.empty() ? "not valid JSON" : builder.error);
            return std::nullopt;
        }
        try {
            if (!parseDocument(builder.root)) {
                return std::nullopt;
            }
        } catch (const Json::exception& ex) {
            // Every access is type-checked first; this is a backstop, not a code path.
            fileFail("internal error reading the scene: " + jsonMessage(ex.what()));
            return std::nullopt;
        }
        return std::move(mScene);
    }

private:
    // ---- messages

    bool fileFail(const std::string& message) {
        if (mError != nullptr) {
            *mError = mFileName + ": " + message;
        }
        return false;
    }

    bool fail(const std::string& location, const std::string& problem) {
        return fileFail(shown(location) + ": " + problem);
    }

    // ---- typed values

    bool checkKeys(const Json& object, const std::string& location,
                   std::initializer_list<const char*> known) {
        for (const auto& item : object.items()) {
            const std::string& name = item.key();
            const bool isKnown =
                std::any_of(known.begin(), known.end(), [&](const char* k) { return name == k; });
            if (!isKnown) {
                std::string list;
                for (const char* k : known) {
                    list += (list.empty() ? "" : ", ") + std::string(k);
                }
                return fail(location, "unknown key " + quote(name) + " (known keys: " + list + ")");
            }
        }
        return true;
    }

    bool expectObject(const Json& value, const std::string& location, const char* shape) {
        if (!value.is_object()) {
            return fail(location,
                        std::string("expected an object ") + shape + ", got " + describe(value));
        }
        return true;
    }

    bool require(const Json& object, const char* key, const std::string& location,
                 const Json** out) {
        *out = find(object, key);
        if (*out == nullptr) {
            return fail(location, std::string("missing key '") + key + "'");
        }
        return true;
    }

    bool readBool(const Json& value, const std::string& location, bool* out) {
        if (!value.is_boolean()) {
            return fail(location, "expected true or false, got " + describe(value));
        }
        *out = value.get<bool>();
        return true;
    }

    bool readString(const Json& value, const std::string& location, std::string* out) {
        if (!value.is_string()) {
            return fail(location, "expected a string, got " + describe(value));
        }
        *out = value.get<std::string>();
        return true;
    }

    // A finite number in [lo, hi].
    bool readNumber(const Json& value, const std::string& location, double lo, double hi,
                    double* out) {
        if (!value.is_number()) {
            return fail(location, "expected a number, got " + describe(value));
        }
        const double number = value.get<double>();
        if (!std::isfinite(number)) {
            return fail(location, "expected a finite number, got " + formatNumber(number));
        }
        if (number < lo || number > hi) {
            return fail(location, formatNumber(number) + " is out of range [" + formatNumber(lo) +
                                      ", " + formatNumber(hi) + "]");
        }
        *out = number;
        return true;
    }

    // A finite number in (0, hi].
    bool readPositive(const Json& value, const std::string& location, double hi, double* out) {
        double number = 0.0;
        const double largest = std::numeric_limits<double>::max();
        if (!readNumber(value, location, -largest, largest, &number)) {
            return false;
        }
        if (!(number > 0.0) || number > hi) {
            return fail(location,
                        formatNumber(number) +
                            " is out of range: it must be > 0 and <= " + formatNumber(hi));
        }
        *out = number;
        return true;
    }

    bool readNumbers(const Json& value, const std::string& location, size_t count,
                     const char* shape, double limit, double* out) {
        const bool allNumbers =
            value.is_array() && value.size() == count &&
            std::all_of(value.begin(), value.end(), [](const Json& v) { return v.is_number(); });
        if (!allNumbers) {
            return fail(location, "expected " + std::to_string(count) + " numbers " + shape +
                                      ", got " + describe(value));
        }
        for (size_t i = 0; i < count; ++i) {
            if (!readNumber(value[i], element(location, i), -limit, limit, &out[i])) {
                return false;
            }
        }
        return true;
    }

    bool readVec3(const Json& value, const std::string& location, glm::dvec3* out) {
        double xyz[3];
        if (!readNumbers(value, location, 3, "[x, y, z]", kMaxAbsCoordinate, xyz)) {
            return false;
        }
        *out = glm::dvec3(xyz[0], xyz[1], xyz[2]);
        return true;
    }

    bool readQuat(const Json& value, const std::string& location, glm::dquat* out) {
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

    bool readEaseName(const Json& value, const std::string& location, Ease* out) {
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
    bool readEases(const Json& value, const std::string& location, size_t segments,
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
    bool readTime(const Json& value, const std::string& location, double* out) {
        if (mTimeUnits == TimeUnits::Fraction) {
            if (!value.is_number()) {
                return fail(location, "expected a number, got " + describe(value));
            }
            const double t = value.get<double>();
            if (!(t >= 0.0 && t <= 1.0)) {
                return fail(location, formatNumber(t) +
                                          " is out of range [0, 1] (time_units is \"fraction\")");
            }
            *out = t;
            return true;
        }
        return readNumber(value, location, -kMaxAbsTime, kMaxAbsTime, out);
    }

    bool checkIncreasing(double t, double previous, const std::string& location) {
        if (!(t > previous)) {
            return fail(location, "times must increase (" + formatNumber(t) + " after " +
                                      formatNumber(previous) + ")");
        }
        return true;
    }

    // A path relative to the scene's folder, resolved. Kept inside that folder so that a scene
    // from elsewhere cannot make the renderer read arbitrary files.
    bool readMeshPath(const Json& value, const std::string& location, std::string* out) {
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

    // ---- sections

    bool parseMesh(const Json& root) {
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
                return fail(
                    "mesh.targets",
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
            return fail("mesh.targets",
                        "expected a list of OBJ file names, got " + describe(*targets));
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

    bool parseSettings(const Json& root) {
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
                return fail("time_units",
                            "expected \"seconds\" or \"fraction\", got " + quote(units));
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

    bool parseSquashStretch(const Json& value) {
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

    bool parseKeyframes(const Json& root) {
        const Json* keyframes = find(root, "keyframes");
        if (keyframes == nullptr) {
            return true;
        }
        if (!keyframes->is_array()) {
            return fail("keyframes",
                        "expected a list of keyframes {\"t\": ..., \"position\": "
                        "[x, y, z]}, got " +
                            describe(*keyframes));
        }
        if (keyframes->size() < 2) {
            return fail("keyframes",
                        "expected at least 2 keyframes, got " + std::to_string(keyframes->size()));
        }
        if (keyframes->size() > kMaxKeyframes) {
            return fail("keyframes", std::to_string(keyframes->size()) +
                                         " keyframes, over the limit of " +
                                         std::to_string(kMaxKeyframes));
        }
        mKeyframes.resize(keyframes->size());
        for (size_t i = 0; i < keyframes->size(); ++i) {
            const Json& key = (*keyframes)[i];
            const std::string location = element("keyframes", i);
            const Json* t = nullptr;
            const Json* position = nullptr;
            Keyframe& out = mKeyframes[i];
            if (!expectObject(key, location,
                              "{\"t\": ..., \"position\": [x, y, z], \"orientation\": "
                              "[x, y, z, w]}") ||
                !checkKeys(key, location, {"t", "position", "orientation"}) ||
                !require(key, "t", location, &t) ||
                !require(key, "position", location, &position) ||
                !readTime(*t, member(location, "t"), &out.time) ||
                !readVec3(*position, member(location, "position"), &out.position)) {
                return false;
            }
            if (const Json* q = find(key, "orientation");
                q != nullptr && !readQuat(*q, member(location, "orientation"), &out.orientation)) {
                return false;
            }
            if (i > 0 &&
                !checkIncreasing(out.time, mKeyframes[i - 1].time, member(location, "t"))) {
                return false;
            }
        }
        mHasKeyframes = true;
        return true;
    }

    bool parseBezierControls(const Json& root) {
        const Json* controls = find(root, "bezier_controls");
        if (controls == nullptr) {
            return true;
        }
        if (mSettings.path != PathKind::Bezier) {
            return fail("bezier_controls", "only used with \"path\": \"bezier\"");
        }
        if (!mHasKeyframes) {
            return fail("bezier_controls", "one pair per segment, but there are no keyframes");
        }
        const size_t segments = mKeyframes.size() - 1;
        if (!controls->is_array()) {
            return fail("bezier_controls",
                        "expected a list of pairs [[ox, oy, oz], [ix, iy, iz]], got " +
                            describe(*controls));
        }
        if (controls->size() != segments) {
            return fail("bezier_controls", "expected " + plural(segments, "pair", "pairs") +
                                               " (one per segment), got " +
                                               std::to_string(controls->size()));
        }
        mSettings.bezierControls.resize(segments);
        for (size_t i = 0; i < segments; ++i) {
            const Json& pair = (*controls)[i];
            const std::string location = element("bezier_controls", i);
            if (!pair.is_array() || pair.size() != 2) {
                return fail(location,
                            "expected a pair [[ox, oy, oz], [ix, iy, iz]], got " + describe(pair));
            }
            if (!readVec3(pair[0], element(location, 0), &mSettings.bezierControls[i].out) ||
                !readVec3(pair[1], element(location, 1), &mSettings.bezierControls[i].in)) {
                return false;
            }
        }
        return true;
    }

    bool parseWeights(const Json& root) {
        const Json* weights = find(root, "weights");
        if (weights == nullptr) {
            return true;
        }
        if (!weights->is_array()) {
            return fail("weights",
                        "expected a list of weight tracks {\"target\": 0, "
                        "\"keyframes\": [{\"t\": 0, \"w\": 0}, ...]}, got " +
                            describe(*weights));
        }
        // Each track names a different target, so no valid scene has more tracks than that.
        if (weights->size() > kMaxTargets) {
            return fail("weights", std::to_string(weights->size()) + " tracks, over the limit of " +
                                       std::to_string(kMaxTargets));
        }
        const size_t targetLimit = mHasTargetCount ? mScene.targetPaths.size() : kMaxTargets;
        std::vector<bool> seen(targetLimit, false);
        for (size_t i = 0; i < weights->size(); ++i) {
            const Json& entry = (*weights)[i];
            const std::string location = element("weights", i);
            const Json* target = nullptr;
            const Json* keys = nullptr;
            if (!expectObject(entry, location,
                              "{\"target\": 0, \"keyframes\": [{\"t\": 0, \"w\": 0}, ...]}") ||
                !checkKeys(entry, location, {"target", "keyframes", "ease"}) ||
                !require(entry, "target", location, &target) ||
                !require(entry, "keyframes", location, &keys)) {
                return false;
            }
            RawWeightTrack track;
            track.entry = i;
            if (!readTarget(*target, member(location, "target"), targetLimit, &track.target)) {
                return false;
            }
            if (seen[track.target]) {
                return fail(member(location, "target"),
                            "target " + std::to_string(track.target) +
                                " already has a weight track (each target takes one)");
            }
            seen[track.target] = true;
            if (!parseWeightKeys(*keys, member(location, "keyframes"), &track.keys)) {
                return false;
            }
            if (const Json* ease = find(entry, "ease")) {
                std::vector<Ease> eases;
                if (!readEases(*ease, member(location, "ease"), track.keys.size() - 1, &eases)) {
                    return false;
                }
                track.ease = std::move(eases);
            }
            mWeightTracks.push_back(std::move(track));
        }
        return true;
    }

    bool readTarget(const Json& value, const std::string& location, size_t limit, uint32_t* out) {
        if (!value.is_number_integer()) {
            return fail(location,
                        "expected a target index (a whole number), got " + describe(value));
        }
        const std::string range = mHasTargetCount
                                      ? "the mesh has " + plural(limit, "target", "targets")
                                      : "a scene has at most " + std::to_string(limit) + " targets";
        if (!value.is_number_unsigned() || value.get<uint64_t>() >= limit) {
            return fail(location, value.dump() + " is out of range (" + range + ")");
        }
        *out = static_cast<uint32_t>(value.get<uint64_t>());
        return true;
    }

    bool parseWeightKeys(const Json& value, const std::string& location,
                         std::vector<WeightKey>* out) {
        if (!value.is_array()) {
            return fail(location,
                        "expected a list of keys {\"t\": ..., \"w\": ...}, got " + describe(value));
        }
        if (value.empty()) {
            return fail(location, "expected at least 1 key, got 0");
        }
        if (value.size() > kMaxKeyframes) {
            return fail(location, std::to_string(value.size()) + " keys, over the limit of " +
                                      std::to_string(kMaxKeyframes));
        }
        out->resize(value.size());
        for (size_t i = 0; i < value.size(); ++i) {
            const Json& key = value[i];
            const std::string keyLocation = element(location, i);
            const Json* t = nullptr;
            const Json* w = nullptr;
            WeightKey& k = (*out)[i];
            if (!expectObject(key, keyLocation, "{\"t\": ..., \"w\": ...}") ||
                !checkKeys(key, keyLocation, {"t", "w"}) || !require(key, "t", keyLocation, &t) ||
                !require(key, "w", keyLocation, &w) ||
                !readTime(*t, member(keyLocation, "t"), &k.time) ||
                !readNumber(*w, member(keyLocation, "w"), -kMaxAbsWeight, kMaxAbsWeight,
                            &k.weight)) {
                return false;
            }
            if (i > 0 && !checkIncreasing(k.time, (*out)[i - 1].time, member(keyLocation, "t"))) {
                return false;
            }
        }
        return true;
    }

    // ---- putting it together

    // The duration when the file leaves it out: the keyframes' span; without keyframes, up to
    // the last weight key; with fractions (or nothing else to go by), 1 second.
    bool resolveDuration() {
        if (mDuration) {
            return true;
        }
        double duration = 1.0;
        if (mTimeUnits == TimeUnits::Seconds) {
            if (mHasKeyframes) {
                duration = mKeyframes.back().time - mKeyframes.front().time;
            } else {
                double end = 0.0;
                for (const RawWeightTrack& track : mWeightTracks) {
                    end = std::max(end, track.keys.back().time);
                }
                if (end > 0.0) {
                    duration = end;
                }
            }
        }
        if (duration > kMaxDuration) {
            return fail(mHasKeyframes ? "keyframes" : "weights",
                        "the keys span " + formatNumber(duration) + " s, over the limit of " +
                            formatNumber(kMaxDuration) + " s for a scene");
        }
        mDuration = duration;
        return true;
    }

    void toSeconds() {
        if (mTimeUnits != TimeUnits::Fraction) {
            return;
        }
        for (Keyframe& key : mKeyframes) {
            key.time *= *mDuration;
        }
        for (RawWeightTrack& track : mWeightTracks) {
            for (WeightKey& key : track.keys) {
                key.time *= *mDuration;
            }
        }
    }

    std::string timeText(double seconds) const {
        if (mTimeUnits == TimeUnits::Fraction) {
            return "t = " + formatNumber(seconds / *mDuration);
        }
        return "t = " + formatNumber(seconds);
    }

    // A loop repeats one period without a jump: the keyframes span exactly the duration and end
    // where they start, and every weight track covers the same period and ends where it starts.
    bool checkLoop() {
        if (!mLoop) {
            return true;
        }
        const double duration = *mDuration;
        const double tolerance = 1e-9 * std::max(1.0, duration);
        const double start = mHasKeyframes ? mKeyframes.front().time : 0.0;
        if (mHasKeyframes) {
            const Keyframe& first = mKeyframes.front();
            const Keyframe& last = mKeyframes.back();
            const double span = last.time - first.time;
            if (std::abs(span - duration) > tolerance) {
                if (mTimeUnits == TimeUnits::Fraction) {
                    return fail("keyframes",
                                "a looping scene's keyframes must run from t = 0 to "
                                "t = 1 (time_units \"fraction\"); these run from " +
                                    timeText(first.time) + " to " + timeText(last.time));
                }
                return fail("duration",
                            formatNumber(duration) + " s does not match the keyframes' span of " +
                                formatNumber(span) +
                                " s; a looping scene's keyframes define its period (leave "
                                "\"duration\" out, or make them agree)");
            }
            // That the last keyframe repeats the first is TransformTrack::create's check: it
            // knows the path's tolerance, and its message names the key.
        }
        for (const RawWeightTrack& track : mWeightTracks) {
            const std::string location = member(element("weights", track.entry), "keyframes");
            const WeightKey& first = track.keys.front();
            const WeightKey& last = track.keys.back();
            if (std::abs(first.time - start) > tolerance ||
                std::abs(last.time - (start + duration)) > tolerance) {
                return fail(location, "in a looping scene a weight track covers one period, from " +
                                          timeText(start) + " to " + timeText(start + duration) +
                                          "; this one runs from " + timeText(first.time) + " to " +
                                          timeText(last.time));
            }
            // The tolerance WeightTrack::create uses, so the two checks cannot disagree.
            const double scale = std::max({1.0, std::abs(first.weight), std::abs(last.weight)});
            if (std::abs(last.weight - first.weight) > 1e-9 * scale) {
                return fail(member(element(location, track.keys.size() - 1), "w"),
                            "a looping scene's weight track must end where it starts (w = " +
                                formatNumber(first.weight) + " at the start, " +
                                formatNumber(last.weight) + " at the end)");
            }
        }
        return true;
    }

    bool buildTracks(const Json& root) {
        // The top-level ease: for the keyframe segments, and the default of the weight tracks
        // when it is a single name.
        std::vector<Ease> defaultWeightEase{Ease::Linear};
        if (const Json* ease = find(root, "ease")) {
            if (ease->is_array() && !mHasKeyframes) {
                return fail("ease", "a list of eases needs keyframes (one ease per segment)");
            }
            const size_t segments = mHasKeyframes ? mKeyframes.size() - 1 : 0;
            if (!readEases(*ease, "ease", segments, &mSettings.ease)) {
                return false;
            }
            if (ease->is_string()) {
                defaultWeightEase = mSettings.ease;
            }
        }

        mScene.animation.duration = *mDuration;
        mScene.animation.frameRate = mFrameRate;
        mScene.animation.loop = mLoop;
        if (mHasKeyframes) {
            mSettings.loop = mLoop;
            mSettings.frameRate = mFrameRate;
            std::string trackError;
            mScene.animation.transform =
                TransformTrack::create(std::move(mKeyframes), mSettings, &trackError);
            if (!mScene.animation.transform) {
                return fileFail(trackError);
            }
        }

        size_t targetCount = mScene.targetPaths.size();
        if (!mHasTargetCount) {
            // A glTF mesh's targets are unknown here: size the list by the highest target named.
            targetCount = 0;
            for (const RawWeightTrack& track : mWeightTracks) {
                targetCount = std::max<size_t>(targetCount, size_t{track.target} + 1);
            }
        }
        mScene.animation.weights.resize(targetCount);
        for (RawWeightTrack& track : mWeightTracks) {
            std::string trackError;
            std::optional<WeightTrack> weightTrack = WeightTrack::create(
                std::move(track.keys), track.ease ? std::move(*track.ease) : defaultWeightEase,
                mLoop, &trackError);
            if (!weightTrack) {
                // Its messages start at the track's own location ("keyframes[2].t: ...").
                const bool located =
                    trackError.rfind("keyframes", 0) == 0 || trackError.rfind("ease", 0) == 0;
                return fileFail(element("weights", track.entry) + (located ? "." : ": ") +
                                trackError);
            }
            mScene.animation.weights[track.target] = std::move(weightTrack);
        }
        return true;
    }

    bool parseDocument(const Json& root) {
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

    std::filesystem::path mPath;
    std::string mFileName;
    std::filesystem::path mFolder;
    std::string* mError;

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

}  // namespace

std::optional<SceneFile> parseScene(std::string_view json, const std::filesystem::path& path,
                                    std::string* error) {
    SceneParser parser(path, error);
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
    const std::optional<std::string> text = readFileBounded(path, kMaxFileBytes, error);
    if (!text) {
        return std::nullopt;
    }
    return parseScene(*text, path, error);
}

}  // namespace morph::io
