// Geometry types shared by every layer. Vulkan-free: the GPU layouts that mirror these structs
// are pinned by static_asserts here and by shaders/shared/layout.h on the shader side.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/material.h"

namespace morph {

// One vertex as the GPU sees it in the neutral vertex buffer and in the compute output buffer:
// six tightly packed floats. vec3 (not vec4) keeps the neutral buffer at 24 bytes per vertex.
struct Vertex {
    glm::vec3 position;
    glm::vec3 normal;
};
static_assert(sizeof(Vertex) == 6 * sizeof(float), "Vertex must match the packed GPU layout");

// A difference vector d_i = p_target,i - p_neutral,i, and the same for the normal.
struct VertexDelta {
    glm::vec3 position;
    glm::vec3 normal;
};
static_assert(sizeof(VertexDelta) == 6 * sizeof(float), "VertexDelta must match the GPU layout");

// One pose of a model as read from a file: per-vertex attributes and polygon faces. Vertex i is
// the i-th `v` of the file, because exporters of morph poses keep the vertex order across poses.
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;         // one per position (read from the file, or computed)
    std::vector<uint32_t> faceSizes;        // corner count of each polygon, in file order
    std::vector<uint32_t> faceIndices;      // zero-based vertex index of each corner, concatenated
    std::vector<uint32_t> triangleIndices;  // faces triangulated as fans, three per triangle
    // OBJ `vt` (u, v) in file order, and per face corner its zero-based `vt` index, or
    // kNoTexcoord for a corner written without one; both empty when the file has no `vt`.
    std::vector<glm::vec2> texcoords;
    std::vector<uint32_t> faceTexcoordIndices;
    // The `v x y z r g b` extension: one colour per position, or empty when no `v` line has one.
    std::vector<glm::vec3> colors;

    size_t vertexCount() const { return positions.size(); }
};

// A face corner without a texture coordinate (`v//vn`, `v`).
inline constexpr uint32_t kNoTexcoord = 0xffffffffu;

// Area-weighted vertex normals (the cross product of two edges is twice the triangle's area, so
// summing unnormalized face normals weights each face by its area). Vertices touched by no
// triangle, or only by degenerate ones, get +Z so every normal stays unit length.
void computeVertexNormals(Mesh& mesh);

// Fills triangleIndices from faceSizes/faceIndices with fan triangulation, exact for the convex
// polygons that modelling tools export. Returns false if faceSizes and faceIndices disagree.
bool triangulateFaces(Mesh& mesh);

// How the GPU stores a mesh's deltas (core/delta_format.h: names, sizes, quantization).
enum class DeltaFormat { F32, F16, Snorm16 };

// A target's deltas are held one of two ways:
//   - dense (sparse == false): deltas[v] for every vertex v of the neutral mesh;
//   - sparse: deltas[e] is the delta of vertex sparseIndices[e] (strictly increasing), and every
//     vertex not listed has the delta +0.0 in position and normal, as a glTF sparse accessor
//     without a bufferView says. A face rig's small shapes on a big mesh then cost their entries,
//     not N deltas each.
// Either way the blend is the dense one: an unlisted vertex still gets its w * (+0.0) term (which
// turns a -0.0 sum into +0.0 when w > 0), so every path gives the same bits for both forms.
struct MorphTarget {
    std::string name;
    std::vector<VertexDelta> deltas;
    std::vector<uint32_t> sparseIndices;  // sparse only: the vertex of each entry of `deltas`
    bool sparse = false;
    // DeltaFormat::Snorm16 only: the scales that decode the int16 codes of the position and
    // normal deltas (delta = float(code) * scale, decodeInt16Delta); zero where the target does
    // not move that attribute. quantizeDeltas picks powers of two; a KHR_mesh_quantization
    // file's targets keep their accessors' own (1 / 32767, 1 / 127, or 1).
    float positionScale = 0.0f;
    float normalScale = 0.0f;

    // The vertex that entry e of `deltas` belongs to.
    uint32_t vertexOf(size_t entry) const {
        return sparse ? sparseIndices[entry] : static_cast<uint32_t>(entry);
    }
    // Vertex v's delta: a binary search when sparse, +0.0 for a vertex not listed.
    VertexDelta deltaAt(uint32_t vertex) const;
};

// The same target held sparse: the entries of the vertices whose position or normal delta is
// not +0.0 (by bits: a -0.0 is kept, as it can change a sum's sign). Exact: the blend of the
// result equals the blend of `target` bit for bit. A sparse target is returned as it is.
MorphTarget sparseTarget(const MorphTarget& target);

// The same target held dense: one delta per vertex of a mesh of `vertexCount` vertices, +0.0
// where a sparse target lists none. A dense target is returned as it is.
MorphTarget denseTarget(const MorphTarget& target, uint32_t vertexCount);

// Whether `target` is well formed for a mesh of `vertexCount` vertices: dense with one delta per
// vertex, or sparse with one delta per index and the indices strictly increasing below
// vertexCount. On failure says why in *problem (one line, naming the target).
bool targetShapeIsValid(const MorphTarget& target, uint32_t vertexCount, std::string* problem);

// A morph attribute beyond position and normal (TANGENT, TEXCOORD_n, COLOR_n): the neutral values
// and one delta array per target, `components` floats per vertex, blended by
// blendExtraAttribute (core/morph.h): TANGENT keeps w, COLOR is clamped to [0, 1].
struct ExtraAttribute {
    std::string semantic;                          // "TANGENT", "TEXCOORD_0", "COLOR_0", ...
    uint32_t components = 0;                       // 1 to 4 (glTF's are 2, 3 or 4)
    std::vector<float> neutral;                    // vertexCount * components
    std::vector<std::vector<float>> targetDeltas;  // per target: vertexCount * components, or
                                                   // empty when that target does not move it
};

// Which joints move each vertex of a skinned mesh, and by how much (glTF 2.0 §3.7.3 "Skins":
// the JOINTS_n and WEIGHTS_n attributes, four influences per set). Vertex-major: vertex v's
// influence i is joints[v * influencesPerVertex + i] (an index into its skin's joint list) with
// weight weights[v * influencesPerVertex + i]. The loader leaves every vertex's weights
// non-negative and summing to 1 (core/skin.h says how it gets there).
struct SkinInfluences {
    uint32_t influencesPerVertex = 0;  // 0: no skin moves the mesh; otherwise 4 per set
    std::vector<uint16_t> joints;
    std::vector<float> weights;
    uint32_t largestJoint = 0;  // the largest joint index any vertex uses

    bool empty() const { return influencesPerVertex == 0; }
};

// A neutral mesh plus K targets, each a list of difference vectors. This is the whole input of
// every morph path: the CPU reference, the vertex-shader path and the compute path.
struct MorphMesh {
    std::vector<Vertex> neutral;
    std::vector<uint32_t> triangleIndices;
    std::vector<uint32_t> faceSizes;  // the neutral's original polygons, kept for export
    std::vector<uint32_t> faceIndices;
    std::vector<MorphTarget> targets;
    // Every other attribute a vertex carries, morphed or not, in a fixed order: the morphed
    // result of all of them is one array holding extras[0]'s values, then extras[1]'s, ...
    // (extraAttributeOffsets), on every path.
    std::vector<ExtraAttribute> extras;
    // OBJ input only: the neutral file's `vt` and each face corner's `vt` index (Mesh), kept so
    // that export writes the faces as they were. A glTF's TEXCOORD_0 is an extra instead.
    std::vector<glm::vec2> objTexcoords;
    std::vector<uint32_t> faceTexcoordIndices;
    // OBJ input with a textured material only: a `v` whose corners name different `vt`s (a UV
    // seam) is drawn as one vertex per distinct `vt`. Drawn vertex i < fileVertexCount() is still
    // the file's vertex i; each further drawn vertex copies the file vertex seamCopyOf[j] (its
    // position, normal, every target's delta and extra). faceIndices keep the file's numbering,
    // so export writes the file's vertices and faces as they were.
    std::vector<uint32_t> seamCopyOf;
    // The format the deltas were quantized to: every delta is exactly representable in it, so
    // the GPU paths store them in this format without further loss (core/delta_format.h).
    DeltaFormat deltaFormat = DeltaFormat::F32;
    // How the file says the surface looks. Empty: the file gives no material (OBJ without
    // mtllib, generated meshes), and the mesh is drawn in the classic single colour with both
    // sides lit. Otherwise materialRanges cover triangleIndices exactly, in order (a glTF
    // primitive is one range; an OBJ has one per run of faces under one usemtl).
    std::vector<Material> materials;
    std::vector<MaterialRange> materialRanges;
    // glTF JOINTS_n / WEIGHTS_n; empty for a mesh without them. Whether an instance is skinned
    // is its node's affair (a mesh may be drawn by a skinned and an unskinned node alike).
    SkinInfluences skin;

    uint32_t vertexCount() const { return static_cast<uint32_t>(neutral.size()); }
    // The vertices the file has (what `info` reports and export writes): vertexCount() less the
    // seam copies.
    uint32_t fileVertexCount() const {
        return vertexCount() - static_cast<uint32_t>(seamCopyOf.size());
    }
    uint32_t targetCount() const { return static_cast<uint32_t>(targets.size()); }
    // The index of the extra attribute named `semantic`, or -1.
    int findExtra(const std::string& semantic) const;
};

// Where each extra attribute's values start in the morphed extras array (in floats), plus the
// total as the last element: offsets[a + 1] = offsets[a] + vertexCount * extras[a].components.
std::vector<size_t> extraAttributeOffsets(const MorphMesh& mesh);

// Axis-aligned bounds of a set of points; empty() until something is added.
struct Bounds {
    glm::vec3 min{1e30f};
    glm::vec3 max{-1e30f};

    bool empty() const { return min.x > max.x; }
    void add(const glm::vec3& p);
    glm::vec3 center() const { return (min + max) * 0.5f; }
    float radius() const;  // half the diagonal
};

// Bounds covering the neutral mesh and every target at full weight, so a camera framed on them
// holds the model still on screen for any weights in [0, 1].
Bounds morphBounds(const MorphMesh& mesh);

// The largest distance from `center` to a vertex of the neutral mesh or of any target at full
// weight: the radius of a sphere around `center` that holds every pose.
float morphRadius(const MorphMesh& mesh, const glm::vec3& center);

}  // namespace morph
