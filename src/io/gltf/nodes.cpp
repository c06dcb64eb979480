#include "io/gltf/nodes.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace morph::io::gltf {
namespace {

bool readVector(Context& ctx, const std::vector<double>& values, size_t size,
                const std::string& what, double* out) {
    if (values.empty()) {
        return true;  // the default stays
    }
    if (values.size() != size) {
        return ctx.fail(what + ": ARRAY_LENGTH_NOT_IN_LIST: has " + str(values.size()) +
                        " numbers; expected " + str(size));
    }
    for (size_t i = 0; i < size; ++i) {
        if (!fitsFloat(values[i])) {
            return ctx.fail(what + "[" + str(i) + "]: VALUE_NOT_IN_RANGE: " +
                            formatNumber(values[i]) + " does not fit a float32");
        }
        out[i] = values[i];
    }
    return true;
}

// §3.5.2: the node hierarchy MUST be a set of disjoint strict trees: no node has two
// parents and there is no cycle. With at most one parent each, a node is in (or hangs below)
// a cycle exactly when walking down from the parentless nodes never reaches it.
bool checkHierarchy(Context& ctx) {
    const size_t nodeCount = ctx.asset.nodes.size();
    std::vector<int> parent(nodeCount, -1);
    for (size_t i = 0; i < nodeCount; ++i) {
        for (int child : ctx.asset.nodes[i].children) {
            const auto c = static_cast<size_t>(child);
            if (child == static_cast<int>(i)) {
                return ctx.fail("nodes[" + str(i) + "].children: NODE_LOOP: node " + str(i) +
                                " is its own child");
            }
            if (parent[c] >= 0) {
                return ctx.fail("nodes[" + str(i) + "].children: NODE_PARENT_OVERRIDE: node " +
                                str(c) + " is a child of more than one parent (node " +
                                std::to_string(parent[c]) + " and node " + str(i) + ")");
            }
            parent[c] = static_cast<int>(i);
        }
    }
    std::vector<char> reached(nodeCount, 0);
    std::vector<size_t> stack;
    for (size_t i = 0; i < nodeCount; ++i) {
        if (parent[i] < 0) {
            stack.push_back(i);
        }
    }
    while (!stack.empty()) {
        const size_t n = stack.back();
        stack.pop_back();
        reached[n] = 1;
        for (int child : ctx.asset.nodes[n].children) {
            stack.push_back(static_cast<size_t>(child));
        }
    }
    for (size_t i = 0; i < nodeCount; ++i) {
        if (!reached[i]) {
            return ctx.fail("nodes[" + str(i) + "]: NODE_LOOP: node " + str(i) +
                            " is part of a cycle");
        }
    }
    return true;
}

}  // namespace

// Cameras (§3.10, §5.12-5.14): what a renderer needs to use one, each value checked.

bool convertCameras(Context& ctx) {
    for (size_t i = 0; i < ctx.model.cameras.size(); ++i) {
        const tinygltf::Camera& camera = ctx.model.cameras[i];
        const std::string json = "cameras[" + str(i) + "]";
        AssetCamera out;
        out.name = camera.name;
        const auto bad = [&](const std::string& field, double value, const char* expected) {
            return ctx.fail(json + "." + field + ": VALUE_NOT_IN_RANGE: " + formatNumber(value) +
                            "; expected " + expected);
        };
        if (camera.type == "perspective") {
            const tinygltf::PerspectiveCamera& p = camera.perspective;
            if (!(p.yfov > 0.0 && p.yfov < 3.14159265358979)) {
                return bad("perspective.yfov", p.yfov, "a field of view in (0, pi) radians");
            }
            if (!(p.znear > 0.0) || !std::isfinite(p.znear)) {
                return bad("perspective.znear", p.znear, "a positive distance");
            }
            // tinygltf reads an absent zfar as 0: an infinite projection (§3.10.2).
            if (p.zfar != 0.0 && !(p.zfar > p.znear && std::isfinite(p.zfar))) {
                return bad("perspective.zfar", p.zfar, "a distance beyond znear");
            }
            out.yfov = p.yfov;
            out.znear = p.znear;
            if (p.zfar != 0.0) {
                out.zfar = p.zfar;
            }
        } else if (camera.type == "orthographic") {
            const tinygltf::OrthographicCamera& o = camera.orthographic;
            if (!(o.xmag != 0.0 && std::isfinite(o.xmag))) {
                return bad("orthographic.xmag", o.xmag, "a non-zero magnification");
            }
            if (!(o.ymag != 0.0 && std::isfinite(o.ymag))) {
                return bad("orthographic.ymag", o.ymag, "a non-zero magnification");
            }
            if (!(o.znear >= 0.0 && std::isfinite(o.znear))) {
                return bad("orthographic.znear", o.znear, "a distance of 0 or more");
            }
            if (!(o.zfar > o.znear && std::isfinite(o.zfar))) {
                return bad("orthographic.zfar", o.zfar, "a distance beyond znear");
            }
            out.orthographic = true;
            out.xmag = o.xmag;
            out.ymag = o.ymag;
            out.znear = o.znear;
            out.zfar = o.zfar;
        } else {
            return ctx.fail(json + ".type: VALUE_NOT_IN_LIST: '" + camera.type +
                            "'; expected perspective or orthographic");
        }
        ctx.asset.cameras.push_back(std::move(out));
    }
    return true;
}

// Nodes (§3.5).

bool convertNodes(Context& ctx) {
    const size_t nodeCount = ctx.model.nodes.size();
    ctx.asset.nodes.resize(nodeCount);
    for (size_t i = 0; i < nodeCount; ++i) {
        const tinygltf::Node& node = ctx.model.nodes[i];
        AssetNode& out = ctx.asset.nodes[i];
        const std::string name = "node " + str(i);
        const std::string json = "nodes[" + str(i) + "]";
        out.name = node.name;
        // A matrix together with TRS (NODE_MATRIX_TRS) is refused by findGltfSchemaProblem:
        // tinygltf keeps only the matrix.
        if (!node.matrix.empty()) {
            if (node.matrix.size() != 16) {
                return ctx.fail(name + ": ARRAY_LENGTH_NOT_IN_LIST: matrix has " +
                                str(node.matrix.size()) + " numbers; expected 16");
            }
            // Column-major (§3.5.3), as glm stores it: element c*4+r is column c, row r.
            out.hasMatrix = true;
            for (int c = 0; c < 4; ++c) {
                for (int r = 0; r < 4; ++r) {
                    const size_t k = static_cast<size_t>(c * 4 + r);
                    const double value = node.matrix[k];
                    if (!fitsFloat(value)) {
                        return ctx.fail(json + ".matrix[" + str(k) + "]: VALUE_NOT_IN_RANGE: " +
                                        formatNumber(value) + " does not fit a float32");
                    }
                    out.matrix[c][r] = value;
                }
            }
            // The last row of a TRS matrix is 0 0 0 1 (§3.5.3); anything else is applied as
            // it is, a projective transform.
            if (out.matrix[0][3] != 0.0 || out.matrix[1][3] != 0.0 || out.matrix[2][3] != 0.0 ||
                out.matrix[3][3] != 1.0) {
                if (!ctx.recoverable(json + ".matrix", "NODE_MATRIX_NON_TRS",
                                     "the last row is not 0, 0, 0, 1; used as written")) {
                    return false;
                }
            }
        }
        if (!readVector(ctx, node.translation, 3, json + ".translation", &out.translation[0]) ||
            !readVector(ctx, node.scale, 3, json + ".scale", &out.scale[0])) {
            return false;
        }
        if (!node.rotation.empty()) {
            double xyzw[4] = {0.0, 0.0, 0.0, 1.0};
            if (!readVector(ctx, node.rotation, 4, json + ".rotation", xyzw)) {
                return false;
            }
            // §5.25: a unit quaternion. A zero one has no direction to normalize to; one
            // slightly off is the rotation it points at, so it is normalized.
            const double length = std::sqrt(xyzw[0] * xyzw[0] + xyzw[1] * xyzw[1] +
                                            xyzw[2] * xyzw[2] + xyzw[3] * xyzw[3]);
            if (!(length > 0.0) || !std::isfinite(length)) {
                return ctx.fail(json + ".rotation: ROTATION_NON_UNIT: the quaternion has length " +
                                formatNumber(length) + " and cannot be normalized");
            }
            if (std::abs(length - 1.0) > kUnitLengthTolerance) {
                if (!ctx.recoverable(
                        json + ".rotation", "ROTATION_NON_UNIT",
                        "the quaternion has length " + formatNumber(length) + "; normalized")) {
                    return false;
                }
                for (double& component : xyzw) {
                    component /= length;
                }
            }
            // glTF stores x, y, z, w; glm's constructor takes w first.
            out.rotation = glm::dquat(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
        }
        if (node.mesh >= 0 && static_cast<size_t>(node.mesh) >= ctx.asset.meshes.size()) {
            return ctx.fail(name + ": UNRESOLVED_REFERENCE: mesh " + std::to_string(node.mesh) +
                            " does not exist (the file has " + str(ctx.asset.meshes.size()) + ")");
        }
        out.mesh = node.mesh < 0 ? -1 : node.mesh;
        if (node.camera >= 0 && static_cast<size_t>(node.camera) >= ctx.asset.cameras.size()) {
            return ctx.fail(name + ": UNRESOLVED_REFERENCE: camera " + std::to_string(node.camera) +
                            " does not exist (the file has " + str(ctx.asset.cameras.size()) + ")");
        }
        out.camera = node.camera < 0 ? -1 : node.camera;
        for (int child : node.children) {
            if (child < 0 || static_cast<size_t>(child) >= nodeCount) {
                return ctx.fail(name + ": UNRESOLVED_REFERENCE: child " + std::to_string(child) +
                                " does not exist (the file has " + str(nodeCount) + " nodes)");
            }
        }
        out.children = node.children;
        if (!node.weights.empty()) {
            // §3.7.2.2: node.weights override mesh.weights, one per target.
            if (out.mesh < 0) {
                return ctx.fail(name + ": NODE_WEIGHTS_INVALID: has weights but no mesh");
            }
            const uint32_t targets = ctx.asset.meshes[static_cast<size_t>(out.mesh)].targetCount;
            if (node.weights.size() != targets) {
                return ctx.fail(name + ": NODE_WEIGHTS_INVALID: " + str(node.weights.size()) +
                                " weights but mesh " + std::to_string(out.mesh) + " has " +
                                str(targets) + " morph targets");
            }
            if (!toFloats(ctx, node.weights, json + ".weights", &out.weights)) {
                return false;
            }
        }
    }
    return checkHierarchy(ctx);
}

// Scenes (§3.5.1).

bool convertScenes(Context& ctx) {
    std::vector<char> hasParent(ctx.asset.nodes.size(), 0);
    for (const AssetNode& node : ctx.asset.nodes) {
        for (int child : node.children) {
            hasParent[static_cast<size_t>(child)] = 1;
        }
    }
    for (size_t s = 0; s < ctx.model.scenes.size(); ++s) {
        const std::vector<int>& roots = ctx.model.scenes[s].nodes;
        for (size_t r = 0; r < roots.size(); ++r) {
            const int root = roots[r];
            const std::string where = "scenes[" + str(s) + "].nodes[" + str(r) + "]";
            if (root >= 0 && static_cast<size_t>(root) < ctx.asset.nodes.size()) {
                // A child listed as a root would be drawn twice, once without its parent's
                // transform (glTF 2.0 §3.5.1: scene nodes MUST be root nodes).
                if (hasParent[static_cast<size_t>(root)] != 0) {
                    return ctx.fail(where + ": SCENE_NON_ROOT_NODE: node " + std::to_string(root) +
                                    " has a parent");
                }
                if (std::find(roots.begin(), roots.begin() + static_cast<ptrdiff_t>(r), root) !=
                    roots.begin() + static_cast<ptrdiff_t>(r)) {
                    return ctx.fail(where + ": DUPLICATE_ELEMENTS: node " + std::to_string(root) +
                                    " is listed twice");
                }
            }
            if (root < 0 || static_cast<size_t>(root) >= ctx.asset.nodes.size()) {
                return ctx.fail("scene " + str(s) + ": UNRESOLVED_REFERENCE: node " +
                                std::to_string(root) + " does not exist (the file has " +
                                str(ctx.asset.nodes.size()) + " nodes)");
            }
        }
        ctx.asset.scenes.push_back(ctx.model.scenes[s].nodes);
    }
    if (ctx.model.scenes.empty() && !ctx.asset.nodes.empty()) {
        // The spec leaves a scene-less file's display to the client; showing every tree is
        // the useful reading.
        std::vector<char> isChild(ctx.asset.nodes.size(), 0);
        for (const AssetNode& node : ctx.asset.nodes) {
            for (int child : node.children) {
                isChild[static_cast<size_t>(child)] = 1;
            }
        }
        std::vector<int> roots;
        for (size_t i = 0; i < ctx.asset.nodes.size(); ++i) {
            if (!isChild[i]) {
                roots.push_back(static_cast<int>(i));
            }
        }
        ctx.warn("the file has no scenes; using one scene of its " + str(roots.size()) +
                 " root nodes");
        ctx.asset.scenes.push_back(std::move(roots));
    }
    if (ctx.model.defaultScene >= 0) {
        if (static_cast<size_t>(ctx.model.defaultScene) >= ctx.asset.scenes.size()) {
            return ctx.fail("scene: UNRESOLVED_REFERENCE: scene " +
                            std::to_string(ctx.model.defaultScene) +
                            " (the default) does not exist (the file has " +
                            str(ctx.asset.scenes.size()) + " scenes)");
        }
        ctx.asset.defaultScene = ctx.model.defaultScene;
    } else {
        ctx.asset.defaultScene = 0;
    }
    return true;
}

}  // namespace morph::io::gltf
