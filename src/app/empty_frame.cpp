#include "app/empty_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "core/morph.h"

namespace morph::app {

bool drawsNothing(const Image& image, const std::array<float, 4>& background) {
    int expected[4];
    for (int c = 0; c < 4; ++c) {
        expected[c] = static_cast<int>(std::lround(std::clamp(background[c], 0.0f, 1.0f) * 255.0f));
    }
    for (size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
        for (int c = 0; c < 4; ++c) {
            if (std::abs(int{image.rgba[i + static_cast<size_t>(c)]} - expected[c]) > 1) {
                return false;
            }
        }
    }
    return true;
}

namespace {

// Inside Vulkan's clip volume: -w <= x, y <= w and 0 <= z <= w.
bool inView(const glm::vec4& clip) {
    return clip.w > 0.0f && std::abs(clip.x) <= clip.w && std::abs(clip.y) <= clip.w &&
           clip.z >= 0.0f && clip.z <= clip.w;
}

// Whether the triangle starting at index `first` is drawn from both sides.
bool doubleSided(const MorphMesh& mesh, size_t first, bool materials) {
    if (!materials || mesh.materials.empty()) {
        return true;  // the classic look, and --no-materials, light both sides
    }
    for (const MaterialRange& range : mesh.materialRanges) {
        if (first >= range.firstIndex && first < size_t{range.firstIndex} + range.indexCount) {
            return mesh.materials[range.material].doubleSided;
        }
    }
    return true;
}

}  // namespace

std::string emptyFrameCause(const MorphSource& source, const FrameInput& input,
                            const Camera& camera, bool materials) {
    const glm::mat4 viewProjection = camera.viewProjection();
    // An orthographic projection's last row is (0, 0, 0, 1); a perspective one's is (0, 0, -1, 0).
    const bool orthographic = camera.projection[3][3] != 0.0f;
    size_t trianglesInView = 0;
    size_t culledInView = 0;
    std::vector<Vertex> morphed;
    for (size_t i = 0; i < source.instances().size(); ++i) {
        const MorphMesh& mesh = *source.instances()[i];
        const std::vector<float>& weights = input.weights[i];
        morphed.resize(mesh.vertexCount());
        blendMorphTargets(mesh, weights.data(), std::min(weights.size(), mesh.targets.size()),
                          morphed.data());
        const glm::mat4& model = input.models[i];
        // A mirroring transform turns counter-clockwise fronts clockwise (glTF 3.7.4).
        const bool mirrored = glm::determinant(glm::mat3(model)) < 0.0f;
        const glm::mat4 modelView = camera.view * model;
        const std::vector<uint32_t>& indices = mesh.triangleIndices;
        for (size_t t = 0; t + 2 < indices.size(); t += 3) {
            bool any = false;
            glm::vec3 corners[3];
            for (size_t c = 0; c < 3; ++c) {
                const glm::vec4 p(morphed[indices[t + c]].position, 1.0f);
                any = any || inView(viewProjection * model * p);
                corners[c] = glm::vec3(modelView * p);
            }
            if (!any) {
                continue;
            }
            ++trianglesInView;
            // Front faces wind counter-clockwise as seen from the eye (view space: the eye at
            // the origin, or looking down -Z for an orthographic camera).
            const glm::vec3 normal = glm::cross(corners[1] - corners[0], corners[2] - corners[0]);
            const glm::vec3 towardsEye = orthographic ? glm::vec3(0, 0, 1) : -corners[0];
            const bool front = (glm::dot(normal, towardsEye) > 0.0f) != mirrored;
            if (!front && !doubleSided(mesh, t, materials)) {
                ++culledInView;
            }
        }
    }
    if (trianglesInView == 0) {
        return "the model is outside the view (no vertex lies in the camera's view volume; "
               "check --camera, --look-at or --gltf-camera)";
    }
    if (culledInView == trianglesInView) {
        return "the camera sees only the back of single-sided faces, which are culled (their "
               "material says doubleSided false): move the camera to their front, or give "
               "--no-materials to draw both sides";
    }
    return "the faces in view cover no pixel centre (too small, edge-on, or fully transparent)";
}

}  // namespace morph::app
