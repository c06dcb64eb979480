#include "io/gltf_schema.h"

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/messages.h"

namespace morph::io {
namespace {

using Json = nlohmann::json;

// What the schema requires of an integer property (glTF 2.0 §5, the property tables).
enum class Rule {
    None,
    Index,   // glTFid: integer >= 0 (and an int32 for tinygltf)
    Offset,  // integer >= 0
    Count,   // integer >= 1
    Stride,  // integer in [4, 252], multiple of 4
    Enum,    // an integer; the loader checks the value
};

// Paths with "[]" for any array index; keys as written.
struct Property {
    const char* path;
    Rule rule;
};
constexpr Property kProperties[] = {
    {"scene", Rule::Index},
    {"scenes[].nodes[]", Rule::Index},
    {"nodes[].children[]", Rule::Index},
    {"nodes[].mesh", Rule::Index},
    {"nodes[].skin", Rule::Index},
    {"nodes[].camera", Rule::Index},
    {"meshes[].primitives[].indices", Rule::Index},
    {"meshes[].primitives[].material", Rule::Index},
    {"meshes[].primitives[].mode", Rule::Enum},
    {"accessors[].bufferView", Rule::Index},
    {"accessors[].byteOffset", Rule::Offset},
    {"accessors[].componentType", Rule::Enum},
    {"accessors[].count", Rule::Count},
    {"accessors[].sparse.count", Rule::Count},
    {"accessors[].sparse.indices.bufferView", Rule::Index},
    {"accessors[].sparse.indices.byteOffset", Rule::Offset},
    {"accessors[].sparse.indices.componentType", Rule::Enum},
    {"accessors[].sparse.values.bufferView", Rule::Index},
    {"accessors[].sparse.values.byteOffset", Rule::Offset},
    {"bufferViews[].buffer", Rule::Index},
    {"bufferViews[].byteOffset", Rule::Offset},
    {"bufferViews[].byteLength", Rule::Count},
    {"bufferViews[].byteStride", Rule::Stride},
    {"buffers[].byteLength", Rule::Count},
    {"animations[].channels[].sampler", Rule::Index},
    {"animations[].channels[].target.node", Rule::Index},
    {"animations[].samplers[].input", Rule::Index},
    {"animations[].samplers[].output", Rule::Index},
    {"skins[].joints[]", Rule::Index},
    {"skins[].skeleton", Rule::Index},
    {"skins[].inverseBindMatrices", Rule::Index},
};
// Objects whose every member is an accessor index: attribute semantics are open-ended.
constexpr const char* kIndexMaps[] = {
    "meshes[].primitives[].attributes",
    "meshes[].primitives[].targets[]",
};

constexpr size_t kMaxKeyInPattern = 64;   // longer keys match nothing
constexpr int64_t kMaxIndex = INT32_MAX;  // tinygltf stores indices as int

class SchemaScanner final : public Json::json_sax_t {
public:
    std::optional<std::string> problem;

    bool null() override { return other("null"); }
    bool boolean(bool value) override { return other(value ? "true" : "false"); }
    bool number_integer(number_integer_t value) override { return integer(value); }
    bool number_unsigned(number_unsigned_t value) override {
        return value > static_cast<uint64_t>(INT64_MAX) ? integer(INT64_MAX)
                                                        : integer(static_cast<int64_t>(value));
    }
    bool number_float(number_float_t, const string_t& text) override {
        return other(sanitize(text, kMaxQuoted));
    }
    bool string(string_t&) override { return other("a string"); }
    bool binary(binary_t&) override { return other("binary data"); }
    bool start_object(std::size_t) override { return open(false); }
    bool start_array(std::size_t) override { return open(true); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }
    bool key(string_t& name) override {
        Frame& frame = mStack.back();
        if (frame.pattern == "nodes[]") {
            if (name == "matrix") {
                frame.nodeHasMatrix = true;
            } else if (name == "translation" || name == "rotation" || name == "scale") {
                frame.nodeTrs = name;
            }
        }
        frame.key = std::move(name);
        return true;
    }
    bool parse_error(std::size_t, const std::string&, const Json::exception&) override {
        return false;
    }

private:
    struct Frame {
        bool isArray = false;
        size_t nextIndex = 0;
        std::string key;
        std::string pattern;  // this container's path with "[]" for indices
        std::string shown;    // this container's path as written
        // nodes[i]: §5.25 allows a matrix or TRS, and tinygltf silently keeps only the matrix.
        bool nodeHasMatrix = false;
        std::string nodeTrs;  // the first of translation, rotation, scale seen
    };

    // The pattern and shown path of the value that starts now; counts it in its array.
    void childPaths(std::string* pattern, std::string* shown) {
        if (mStack.empty()) {
            pattern->clear();
            shown->clear();
            return;
        }
        Frame& frame = mStack.back();
        if (frame.isArray) {
            *pattern = frame.pattern + "[]";
            *shown = frame.shown + "[" + std::to_string(frame.nextIndex++) + "]";
            return;
        }
        const std::string dot = frame.pattern.empty() && frame.shown.empty() ? "" : ".";
        *pattern = frame.pattern + dot + (frame.key.size() > kMaxKeyInPattern ? "?" : frame.key);
        *shown = frame.shown + dot + sanitize(frame.key, kMaxQuoted);
    }

    Rule ruleOf(const std::string& pattern) const {
        if (!mStack.empty() && !mStack.back().isArray) {
            for (const char* map : kIndexMaps) {
                if (mStack.back().pattern == map) {
                    return Rule::Index;
                }
            }
        }
        for (const Property& property : kProperties) {
            if (pattern == property.path) {
                return property.rule;
            }
        }
        return Rule::None;
    }

    bool report(const std::string& shown, const char* code, const std::string& text) {
        problem = shown + ": " + code + ": " + text;
        return false;
    }

    bool integer(int64_t value) {
        std::string pattern;
        std::string shown;
        childPaths(&pattern, &shown);
        const std::string v = std::to_string(value);
        switch (ruleOf(pattern)) {
            case Rule::None:
            case Rule::Enum:
                return true;
            case Rule::Index:
                if (value < 0) {
                    return report(shown, "INVALID_INDEX", v + " is negative");
                }
                if (value > kMaxIndex) {
                    return report(shown, "INVALID_INDEX", v + " is over 2^31 - 1");
                }
                return true;
            case Rule::Offset:
                return value >= 0 || report(shown, "VALUE_NOT_IN_RANGE", v + " is negative");
            case Rule::Count:
                return value >= 1 || report(shown, "VALUE_NOT_IN_RANGE", v + " is less than 1");
            case Rule::Stride:
                if (value < 4 || value > 252) {
                    return report(shown, "VALUE_NOT_IN_RANGE", v + " is outside [4, 252]");
                }
                return value % 4 == 0 ||
                       report(shown, "VALUE_MULTIPLE_OF", v + " is not a multiple of 4");
        }
        return true;
    }

    // A value that is not an integer where the schema wants one.
    bool other(const std::string& what) {
        std::string pattern;
        std::string shown;
        childPaths(&pattern, &shown);
        if (ruleOf(pattern) == Rule::None) {
            return true;
        }
        return report(shown, "TYPE_MISMATCH", what + " is not an integer");
    }

    bool open(bool isArray) {
        Frame frame;
        frame.isArray = isArray;
        childPaths(&frame.pattern, &frame.shown);
        if (ruleOf(frame.pattern) != Rule::None) {
            return report(frame.shown, "TYPE_MISMATCH",
                          std::string(isArray ? "an array" : "an object") + " is not an integer");
        }
        mStack.push_back(std::move(frame));
        return true;
    }

    bool close() {
        const Frame& frame = mStack.back();
        if (frame.nodeHasMatrix && !frame.nodeTrs.empty()) {
            return report(
                frame.shown, "NODE_MATRIX_TRS",
                "has both a matrix and a " + frame.nodeTrs + "; which one applies is undefined");
        }
        mStack.pop_back();
        return true;
    }

    std::vector<Frame> mStack;
};

}  // namespace

std::optional<std::string> findGltfSchemaProblem(std::string_view json) {
    SchemaScanner scanner;
    try {
        Json::sax_parse(json.data(), json.data() + json.size(), &scanner);
    } catch (const Json::exception&) {
        // Syntax errors are the parser's to report.
    }
    return scanner.problem;
}

}  // namespace morph::io
