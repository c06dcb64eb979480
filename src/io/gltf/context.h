// What every part of the glTF reader shares while it turns one tinygltf::Model into an Asset:
// the model, the limits, the asset being filled, the first fatal problem and the rule for
// recoverable validator errors. Passed explicitly to the free functions of accessors, meshes,
// nodes and animation, in the order gltf_loader.cpp calls them.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

// tinygltf's implementation lives in tinygltf_impl.cpp; this is only its interface.
#include "io/tinygltf_include.h"

#include "core/asset.h"
#include "io/gltf_loader.h"
#include "io/messages.h"

namespace morph::io::gltf {

// Component types, glTF 2.0 spec §3.6.2.2 "Accessor Data Types".
inline constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE;
inline constexpr int kUnsignedByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
inline constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT;
inline constexpr int kUnsignedShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
inline constexpr int kUnsignedInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
inline constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

// How far a quaternion's length may be from 1 before it is a validator error: well above the
// rounding of a float quaternion written with 6 or more digits, well below any real mistake.
inline constexpr double kUnitLengthTolerance = 0.005;

struct ResourceGuard;

struct Context {
    const tinygltf::Model& model;
    const GltfLimits& limits;
    Asset& asset;
    std::string problem;              // the fatal problem, once a step has failed
    std::vector<char> boundsChecked;  // per accessor: min/max compared already
    // Where images come from (io/gltf/resources.h): external files through the sandbox, and the
    // bytes of data: URIs. Null: the asset's images cannot be read (every texture is ignored).
    ResourceGuard* resources = nullptr;
    // Per image: decoded once, on its first use by a drawn primitive, then shared.
    std::vector<std::shared_ptr<const Image>> decodedImages;

    // Records the problem; returns false so that a step can `return ctx.fail(...)`.
    bool fail(std::string text) {
        problem = std::move(text);
        return false;
    }

    void warn(std::string warning) { asset.warnings.push_back(std::move(warning)); }

    // A validator error that still leaves exactly one reading of the file (docs/GLTF.md,
    // "recoverable"): a warning naming the code, or with GltfLimits::strict a fatal error.
    // Returns false when it failed.
    bool recoverable(const std::string& where, const char* code, const std::string& text) {
        std::string line = where + ": " + code + ": " + text;
        if (limits.strict) {
            return fail(std::move(line) + " (an error with strict)");
        }
        warn(std::move(line));
        return true;
    }
};

// True when `value` survives the cast to float: finite, and within float32's range (a double
// such as 3.5e38 is finite but becomes infinity as a float).
inline bool fitsFloat(double value) {
    return std::isfinite(value) && std::abs(value) <= std::numeric_limits<float>::max();
}

// JSON numbers that vkmorph keeps as floats (mesh and node weights): each must fit float32
// (§3.6.2.2 leaves no doubt that vertex data is float; 1e39 would become infinity).
inline bool toFloats(Context& ctx, const std::vector<double>& values, const std::string& what,
                     std::vector<float>* out) {
    out->clear();
    out->reserve(values.size());
    for (size_t i = 0; i < values.size(); ++i) {
        if (!fitsFloat(values[i])) {
            return ctx.fail(what + "[" + str(i) + "]: VALUE_NOT_IN_RANGE: " +
                            formatNumber(values[i]) + " does not fit a float32");
        }
        out->push_back(static_cast<float>(values[i]));
    }
    return true;
}

}  // namespace morph::io::gltf
