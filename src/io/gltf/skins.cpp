#include "io/gltf/skins.h"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include "io/gltf/accessors.h"
#include "io/gltf/meshes.h"

namespace morph::io::gltf {
namespace {

// n for an attribute named PREFIX + n ("JOINTS_1" -> 1), -1 for any other name.
int setIndex(const std::string& name, std::string_view prefix) {
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) {
        return -1;
    }
    int value = 0;
    for (size_t i = prefix.size(); i < name.size(); ++i) {
        if (name[i] < '0' || name[i] > '9' || value > 1000) {
            return -1;
        }
        value = value * 10 + (name[i] - '0');
    }
    return value;
}

// §3.7.3.2 and the attribute table of §3.7.2.1: JOINTS_n is VEC4 of UNSIGNED_BYTE or
// UNSIGNED_SHORT; WEIGHTS_n is VEC4 of FLOAT or of normalized UNSIGNED_BYTE / UNSIGNED_SHORT.
bool checkInfluenceFormat(Context& ctx, int index, const std::string& user, bool joints) {
    if (!checkAccessorIndex(ctx, index, user)) {
        return false;
    }
    const tinygltf::Accessor& accessor = ctx.model.accessors[static_cast<size_t>(index)];
    const int type = accessor.componentType;
    const bool integer = type == kUnsignedByte || type == kUnsignedShort;
    const bool valid = joints ? integer && !accessor.normalized
                              : type == kFloat || (integer && accessor.normalized);
    if (valid) {
        return true;
    }
    return ctx.fail(user + ": MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT: accessor " +
                    std::to_string(index) + " is " + componentName(type) +
                    (accessor.normalized ? " (normalized)" : "") + "; expected " +
                    (joints ? "UNSIGNED_BYTE or UNSIGNED_SHORT"
                            : "FLOAT, or normalized UNSIGNED_BYTE or UNSIGNED_SHORT"));
}

// The sets the primitive names (JOINTS_0 .. JOINTS_{n-1} with as many WEIGHTS_n), or false.
bool countInfluenceSets(Context& ctx, const tinygltf::Primitive& primitive,
                        const std::string& where, uint32_t* setCount) {
    std::vector<int> joints;
    std::vector<int> weights;
    for (const auto& [name, accessor] : primitive.attributes) {
        if (const int j = setIndex(name, "JOINTS_"); j >= 0) {
            joints.push_back(j);
        } else if (const int w = setIndex(name, "WEIGHTS_"); w >= 0) {
            weights.push_back(w);
        }
    }
    std::sort(joints.begin(), joints.end());
    std::sort(weights.begin(), weights.end());
    if (joints != weights) {
        // The first set that only one of them names.
        std::vector<int> unpaired;
        std::set_symmetric_difference(joints.begin(), joints.end(), weights.begin(), weights.end(),
                                      std::back_inserter(unpaired));
        const int set = unpaired.front();
        const bool hasJoints = std::binary_search(joints.begin(), joints.end(), set);
        return ctx.fail(where + ": MESH_PRIMITIVE_JOINTS_WEIGHTS_MISMATCH: " + str(joints.size()) +
                        " JOINTS_n and " + str(weights.size()) + " WEIGHTS_n attributes; " +
                        (hasJoints ? "JOINTS_" : "WEIGHTS_") + std::to_string(set) + " has no " +
                        (hasJoints ? "WEIGHTS_" : "JOINTS_") + std::to_string(set));
    }
    for (size_t s = 0; s < joints.size(); ++s) {
        if (joints[s] != static_cast<int>(s)) {
            return ctx.fail(where + ": MESH_PRIMITIVE_INDEXED_SEMANTIC_CONTINUITY: JOINTS_" +
                            std::to_string(joints[s]) + " without JOINTS_" + str(s));
        }
    }
    if (joints.size() * 4 > kMaxSkinInfluences) {
        return ctx.fail(where + ": " + str(joints.size()) + " JOINTS_n sets give " +
                        str(joints.size() * 4) + " influences per vertex, more than the " +
                        str(kMaxSkinInfluences) + " vkmorph reads (JOINTS_0 and JOINTS_1)");
    }
    *setCount = static_cast<uint32_t>(joints.size());
    return true;
}

// Weights MUST be non-negative and SHOULD sum to 1 (§3.7.3.2). A sum off by more than float
// rounding (2e-7 per weight, the validator's margin) has one reading left, the proportions:
// each weight is divided by the sum; a vertex whose weights are all 0 follows its first joint
// alone. Then records the largest joint a weight reaches.
bool checkWeights(Context& ctx, const std::string& where, SkinInfluences* skin) {
    const uint32_t n = skin->influencesPerVertex;
    const size_t vertexCount = skin->weights.size() / n;
    uint64_t renormalized = 0;
    size_t firstVertex = 0;
    double firstSum = 0.0;
    for (size_t v = 0; v < vertexCount; ++v) {
        float* w = skin->weights.data() + v * n;
        double sum = 0.0;
        uint32_t nonZero = 0;
        for (uint32_t i = 0; i < n; ++i) {
            if (w[i] < 0.0f) {
                return ctx.fail(where + " WEIGHTS_" + str(i / 4) +
                                ": ACCESSOR_WEIGHTS_NEGATIVE: vertex " + str(v) + " component " +
                                str(i % 4) + " has weight " + formatNumber(w[i]));
            }
            sum += w[i];
            nonZero += w[i] != 0.0f;
        }
        if (std::abs(sum - 1.0) <= 2e-7 * std::max(nonZero, 1u)) {
            continue;
        }
        if (renormalized++ == 0) {
            firstVertex = v;
            firstSum = sum;
        }
        for (uint32_t i = 0; i < n; ++i) {
            w[i] = sum > 0.0 ? static_cast<float>(w[i] / sum) : (i == 0 ? 1.0f : 0.0f);
        }
    }
    skin->largestJoint = 0;
    for (size_t i = 0; i < skin->weights.size(); ++i) {
        if (skin->weights[i] != 0.0f) {
            skin->largestJoint = std::max<uint32_t>(skin->largestJoint, skin->joints[i]);
        }
    }
    if (renormalized == 0) {
        return true;
    }
    return ctx.recoverable(where + " WEIGHTS_0", "ACCESSOR_WEIGHTS_NON_NORMALIZED",
                           str(renormalized) + " vertices' weights do not sum to 1 (vertex " +
                               str(firstVertex) + ": " + formatNumber(firstSum) +
                               "); each is divided by its sum, and a vertex of zero weights "
                               "follows its first joint");
}

// The inverse bind matrices of skin `s` (§3.7.3.1): MAT4 FLOAT, at least one per joint, identity
// without an accessor.
bool readInverseBindMatrices(Context& ctx, size_t s, AssetSkin* out) {
    const tinygltf::Skin& skin = ctx.model.skins[s];
    const std::string where = "skins[" + str(s) + "].inverseBindMatrices";
    const size_t jointCount = skin.joints.size();
    if (skin.inverseBindMatrices < 0) {
        out->inverseBindMatrices.assign(jointCount, glm::dmat4(1.0));
        return true;
    }
    if (!checkAccessorIndex(ctx, skin.inverseBindMatrices, where)) {
        return false;
    }
    const tinygltf::Accessor& accessor =
        ctx.model.accessors[static_cast<size_t>(skin.inverseBindMatrices)];
    if (accessor.type != TINYGLTF_TYPE_MAT4 || accessor.componentType != kFloat) {
        return ctx.fail(where + ": SKIN_IBM_INVALID_FORMAT: accessor " +
                        std::to_string(skin.inverseBindMatrices) + " is " +
                        typeName(accessor.type) + " of " + componentName(accessor.componentType) +
                        "; expected MAT4 of FLOAT");
    }
    if (accessor.count < jointCount) {
        return ctx.fail(where + ": INVALID_IBM_ACCESSOR_COUNT: accessor " +
                        std::to_string(skin.inverseBindMatrices) + " has " + str(accessor.count) +
                        " matrices for " + str(jointCount) + " joints");
    }
    FloatData matrices;
    if (!decodeFloats(ctx, skin.inverseBindMatrices, ctx.limits.maxSkinJoints, &matrices) ||
        !checkNoStride(ctx, skin.inverseBindMatrices, "SKIN_IBM_ACCESSOR_WITH_BYTESTRIDE")) {
        return false;
    }
    out->inverseBindMatrices.resize(jointCount);
    bool projective = false;
    for (size_t j = 0; j < jointCount; ++j) {
        glm::dmat4& m = out->inverseBindMatrices[j];
        // Column-major, as glm stores it: element c * 4 + r is column c, row r.
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r) {
                m[c][r] = matrices.values[j * 16 + static_cast<size_t>(c * 4 + r)];
            }
        }
        projective =
            projective || m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0;
    }
    return !projective ||
           ctx.recoverable(where, "ACCESSOR_INVALID_IBM",
                           "a matrix's last row is not 0, 0, 0, 1; used as written (a joint "
                           "matrix moves vertices by its upper 3 x 4 part)");
}

// The root of each node's tree and whether `ancestor` is `node` or above it.
int rootOf(const std::vector<int>& parents, int node) {
    while (parents[static_cast<size_t>(node)] != -1) {
        node = parents[static_cast<size_t>(node)];
    }
    return node;
}

bool isAncestorOrSelf(const std::vector<int>& parents, int ancestor, int node) {
    for (int at = node; at != -1; at = parents[static_cast<size_t>(at)]) {
        if (at == ancestor) {
            return true;
        }
    }
    return false;
}

bool convertSkin(Context& ctx, size_t s, const std::vector<int>& parents, AssetSkin* out) {
    const tinygltf::Skin& skin = ctx.model.skins[s];
    const std::string where = "skins[" + str(s) + "]";
    const size_t nodeCount = ctx.asset.nodes.size();
    out->name = skin.name;
    if (skin.joints.empty()) {
        return ctx.fail(where + ".joints: the skin has no joints (glTF requires at least one)");
    }
    if (skin.joints.size() > ctx.limits.maxSkinJoints) {
        return ctx.fail(where + ".joints: " + str(skin.joints.size()) +
                        " joints, more than the limit of " + str(ctx.limits.maxSkinJoints));
    }
    for (size_t j = 0; j < skin.joints.size(); ++j) {
        const int joint = skin.joints[j];
        if (joint < 0 || static_cast<size_t>(joint) >= nodeCount) {
            return ctx.fail(where + ".joints[" + str(j) + "]: UNRESOLVED_REFERENCE: node " +
                            std::to_string(joint) + " does not exist (the file has " +
                            str(nodeCount) + " nodes)");
        }
    }
    out->joints = skin.joints;
    std::vector<int> sorted = skin.joints;
    std::sort(sorted.begin(), sorted.end());
    if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
        twice != sorted.end() &&
        !ctx.recoverable(where + ".joints", "DUPLICATE_ELEMENTS",
                         "node " + std::to_string(*twice) +
                             " is listed twice; each entry is a joint of its own")) {
        return false;
    }
    if (skin.skeleton >= 0 && static_cast<size_t>(skin.skeleton) >= nodeCount) {
        return ctx.fail(where + ".skeleton: UNRESOLVED_REFERENCE: node " +
                        std::to_string(skin.skeleton) + " does not exist (the file has " +
                        str(nodeCount) + " nodes)");
    }
    out->skeleton = skin.skeleton;
    if (!readInverseBindMatrices(ctx, s, out)) {
        return false;
    }
    // Joint matrices take each joint's own global transform, so neither rule below changes what
    // is drawn; the validator reports both as errors.
    const int root = rootOf(parents, skin.joints.front());
    for (const int joint : skin.joints) {
        if (rootOf(parents, joint) != root) {
            if (!ctx.recoverable(where + ".joints", "SKIN_NO_COMMON_ROOT",
                                 "node " + std::to_string(joint) + " and node " +
                                     std::to_string(skin.joints.front()) +
                                     " are in different trees; each joint keeps its own parents")) {
                return false;
            }
            break;
        }
    }
    if (skin.skeleton >= 0) {
        for (const int joint : skin.joints) {
            if (!isAncestorOrSelf(parents, skin.skeleton, joint)) {
                if (!ctx.recoverable(where + ".skeleton", "SKIN_SKELETON_INVALID",
                                     "node " + std::to_string(skin.skeleton) +
                                         " is not above joint node " + std::to_string(joint) +
                                         "; the skeleton is not used")) {
                    return false;
                }
                break;
            }
        }
    }
    return true;
}

// The first vertex of `primitive` whose weighted joint is at or past `jointCount`.
size_t firstVertexPast(const SkinInfluences& skin, size_t jointCount, uint32_t* jointOut) {
    for (size_t i = 0; i < skin.weights.size(); ++i) {
        if (skin.weights[i] != 0.0f && skin.joints[i] >= jointCount) {
            *jointOut = skin.joints[i];
            return i / skin.influencesPerVertex;
        }
    }
    return 0;
}

// Node n's skin (§3.7.3): a mesh to move, of which some primitive has JOINTS_0, and every joint
// that a weight reaches within the skin.
bool assignSkin(Context& ctx, size_t n) {
    const tinygltf::Node& node = ctx.model.nodes[n];
    const std::string where = "nodes[" + str(n) + "]";
    AssetNode& out = ctx.asset.nodes[n];
    const AssetMesh* mesh =
        out.mesh >= 0 ? &ctx.asset.meshes[static_cast<size_t>(out.mesh)] : nullptr;
    const bool meshSkinned =
        mesh != nullptr &&
        std::any_of(mesh->primitives.begin(), mesh->primitives.end(),
                    [](const AssetPrimitive& p) { return !p.mesh.skin.empty(); });
    if (node.skin < 0) {
        if (meshSkinned) {
            // A validator warning, not an error: the mesh is drawn as it is, by the node.
            ctx.warn(where + ": NODE_SKINNED_MESH_WITHOUT_SKIN: mesh " + std::to_string(out.mesh) +
                     " has JOINTS_0 but the node has no skin; drawn unskinned");
        }
        return true;
    }
    if (static_cast<size_t>(node.skin) >= ctx.asset.skins.size()) {
        return ctx.fail(where + ".skin: UNRESOLVED_REFERENCE: skin " + std::to_string(node.skin) +
                        " does not exist (the file has " + str(ctx.asset.skins.size()) + ")");
    }
    if (mesh == nullptr) {
        return ctx.recoverable(where + ".skin", "UNSATISFIED_DEPENDENCY",
                               "a skin without a mesh moves nothing; ignored");
    }
    if (!meshSkinned) {
        return ctx.fail(where + ": NODE_SKIN_WITH_NON_SKINNED_MESH: the node has skin " +
                        std::to_string(node.skin) + ", but no primitive of mesh " +
                        std::to_string(out.mesh) + " has JOINTS_0");
    }
    const size_t jointCount = ctx.asset.skins[static_cast<size_t>(node.skin)].joints.size();
    for (size_t p = 0; p < mesh->primitives.size(); ++p) {
        const SkinInfluences& influences = mesh->primitives[p].mesh.skin;
        if (!influences.empty() && influences.largestJoint >= jointCount) {
            uint32_t joint = 0;
            const size_t vertex = firstVertexPast(influences, jointCount, &joint);
            return ctx.fail(where + ": ACCESSOR_JOINTS_INDEX_OOB: mesh " +
                            std::to_string(out.mesh) + " primitive " + str(p) + " vertex " +
                            str(vertex) + " has joint " + str(joint) +
                            " (with a weight), but skin " + std::to_string(node.skin) + " has " +
                            str(jointCount) + " joints");
        }
    }
    out.skin = node.skin;
    return true;
}

}  // namespace

bool decodeSkinInfluences(Context& ctx, const tinygltf::Primitive& primitive,
                          const std::string& where, uint64_t vertexCount, SkinInfluences* out) {
    uint32_t sets = 0;
    if (!countInfluenceSets(ctx, primitive, where, &sets)) {
        return false;
    }
    *out = {};
    if (sets == 0) {
        return true;
    }
    const uint32_t n = 4 * sets;
    out->influencesPerVertex = n;
    out->joints.resize(static_cast<size_t>(vertexCount) * n);
    out->weights.resize(static_cast<size_t>(vertexCount) * n);
    for (uint32_t s = 0; s < sets; ++s) {
        for (const bool joints : {true, false}) {
            const std::string semantic = (joints ? "JOINTS_" : "WEIGHTS_") + str(s);
            const int index = primitive.attributes.at(semantic);
            FloatData data;
            if (!checkInfluenceFormat(ctx, index, where + " " + semantic, joints) ||
                !decodeAttribute(ctx, index, where + " " + semantic, kVec4, vertexCount, &data)) {
                return false;
            }
            for (size_t v = 0; v < vertexCount; ++v) {
                for (uint32_t c = 0; c < 4; ++c) {
                    const float value = data.values[v * 4 + c];
                    const size_t at = v * n + 4 * s + c;
                    if (joints) {
                        // Integers up to 65535 are exact as floats.
                        out->joints[at] = static_cast<uint16_t>(value);
                    } else {
                        out->weights[at] = value;
                    }
                }
            }
        }
    }
    return checkWeights(ctx, where, out);
}

bool convertSkins(Context& ctx) {
    const size_t nodeCount = ctx.asset.nodes.size();
    std::vector<int> parents(nodeCount, -1);
    for (size_t n = 0; n < nodeCount; ++n) {
        for (const int child : ctx.asset.nodes[n].children) {
            parents[static_cast<size_t>(child)] = static_cast<int>(n);
        }
    }
    ctx.asset.skins.resize(ctx.model.skins.size());
    for (size_t s = 0; s < ctx.model.skins.size(); ++s) {
        if (!convertSkin(ctx, s, parents, &ctx.asset.skins[s])) {
            return false;
        }
    }
    for (size_t n = 0; n < nodeCount; ++n) {
        if (!assignSkin(ctx, n)) {
            return false;
        }
    }
    return true;
}

}  // namespace morph::io::gltf
