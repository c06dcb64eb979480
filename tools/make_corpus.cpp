// vkmorph_make_corpus OUTPUT_DIR: writes the bad-input corpus committed in tests/corpus/ (obj/,
// gltf/, glb/, scene/). Each file has exactly one defect and is named for it; the manifest that
// says how vkmorph must reject each one is tests/corpus/cases.txt (hand-written). The ctest
// corpus.generatorReproducesCommittedFiles runs this tool and compares its output with the
// committed files byte for byte, so the corpus and its generator cannot drift apart.
//
// glTF and GLB files start from one valid base asset (a triangle with one POSITION target, a
// sparse variant, indices and a weight animation) and change one thing: a JSON edit for glTF, a
// byte patch of the canonical container for GLB. The bytes around the JSON (buffer contents,
// data: URIs, the GLB container) come from tools/gltf_writer.h, the writer the tests and the
// asset generator use too.
//
// Not written here: the one file too big to commit (an OBJ line over the 1 MiB limit), made at
// test time by tests/corpus/obj/line_over_1mib.obj.sh, and the files added by hand from fuzz
// findings.

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/image_io.h"
#include "tools/gltf_writer.h"

namespace {

using Json = nlohmann::ordered_json;
using Bytes = std::vector<uint8_t>;
namespace writer = morph::gltf_writer;

struct OutputFile {
    std::string name;  // relative to OUTPUT_DIR
    std::string bytes;
};

std::string toString(const Bytes& bytes) {
    return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// Pretty JSON with one space of indentation and a final newline, as the corpus files are read
// by people as well as by the loader.
std::string pretty(const Json& json) {
    return json.dump(1) + "\n";
}

// ---------------------------------------------------------------------------------- OBJ

constexpr const char* kNeutralObj =
    "# valid neutral: a tetrahedron, 4 vertices, 4 faces\n"
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
constexpr const char* kTargetVertices = "v 0 0 0\nv 1.5 0 0\nv 0 1.5 0\nv 0 0 1.5\n";
constexpr const char* kTetrahedronFaces = "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

void addObjFiles(std::vector<OutputFile>& files) {
    const std::string target = kTargetVertices;
    const std::pair<const char*, std::string> objs[] = {
        {"neutral.obj", kNeutralObj},
        // Finite coordinates whose blend at weight 1000 overflows float32 (1e36 + 1000 * 1e36).
        {"huge_neutral.obj", "v 1e36 0 0\nv 0 1e36 0\nv 0 0 1e36\nf 1 2 3\n"},
        {"huge_target.obj", "v 2e36 0 0\nv 0 2e36 0\nv 0 0 2e36\nf 1 2 3\n"},
        {"empty.obj", ""},
        // Materials (io/obj_materials.h): the library, and OBJs whose mtllib or usemtl fail.
        {"materials.mtl", "newmtl skin\nKd 1 0.5 0.25\nd 0.5\n"},
        {"broken_map.mtl", "newmtl broken_map\nmap_Kd ../gltf/valid_base.gltf\n"},
        {"map_kd_dotdot.obj", std::string("mtllib broken_map.mtl\n") + kNeutralObj},
        {"mtllib_missing.obj", std::string("mtllib no_such_library.mtl\n") + kNeutralObj},
        {"mtllib_dotdot.obj", std::string("mtllib ../obj/materials.mtl\n") + kNeutralObj},
        {"usemtl_unknown.obj", std::string("mtllib materials.mtl\nusemtl bone\n") + kNeutralObj},
        {"only_comments.obj", "# nothing here\n# but comments\n\n   # and blanks\n"},
        {"garbage_lines_only.obj", "hello world\nthis is not an obj file\n@@@ ### !!!\n"},
        {"garbage_token_in_vertex.obj", "v 0 0 0\nv 1 zork 0\nv 0 1 0\nf 1 2 3\n"},
        {"number_with_trailing_junk.obj", "v 0 0 0\nv 1.5x 0 0\nv 0 1 0\nf 1 2 3\n"},
        {"vertex_two_numbers.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"},
        {"vertex_five_numbers.obj", "v 0 0 0\nv 1 0 0 1 1\nv 0 1 0\nf 1 2 3\n"},
        {"face_index_zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"},
        {"face_index_out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"},
        {"face_index_huge.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n"},
        {"face_negative_index_out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n"},
        {"face_malformed_corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"},
        {"face_two_corners.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"},
        {"normal_index_out_of_range.obj",
         "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//7\n"},
        {"texcoord_index_out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/5\n"},
        {"coordinate_nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"},
        {"coordinate_inf.obj", "v 0 0 0\nv 1 -inf 0\nv 0 1 0\nf 1 2 3\n"},
        {"coordinate_1e999.obj", "v 0 0 0\nv 1 0 1e999\nv 0 1 0\nf 1 2 3\n"},
        {"normal_nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nf 1//1 2//1 3//1\n"},
        {"no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
        {"target_fewer_vertices.obj",
         "v 0 0 0\nv 1.5 0 0\nv 0 1.5 0\nf 1 3 2\nf 1 2 3\nf 1 3 2\nf 2 3 1\n"},
        {"target_more_vertices.obj", target + "v 9 9 9\n" + kTetrahedronFaces},
        {"target_fewer_faces.obj", target + "f 1 3 2\nf 1 2 4\nf 1 4 3\n"},
        {"target_different_faces.obj", target + "f 1 3 2\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"},
    };
    for (const auto& [name, text] : objs) {
        files.push_back({std::string("obj/") + name, text});
    }
}

// ---------------------------------------------------------------------------------- glTF

void appendFloats(Bytes& out, const std::vector<double>& values) {
    for (double value : values) {
        writer::appendComponent(out, writer::kFloat, value);
    }
}

void appendUint16s(Bytes& out, const std::vector<double>& values) {
    for (double value : values) {
        writer::appendComponent(out, writer::kUnsignedShort, value);
    }
}

// The base asset's one buffer, 124 bytes; the parameters are the values some defects change.
struct BufferValues {
    std::vector<double> indices = {0, 1, 2};
    std::vector<double> times = {0.0, 1.0};
    std::vector<double> sparseIndices = {0, 2};
};

Bytes baseBuffer(const BufferValues& values = {}) {
    Bytes b;
    appendFloats(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});  //   0: positions, 36 bytes
    appendFloats(b, {0, 0, 1, 0, 0, 1, 0, 0, 1});  //  36: target deltas, 36
    appendUint16s(b, values.indices);              //  72: indices, 6
    b.push_back(0);                                //      (+2 padding)
    b.push_back(0);
    appendFloats(b, values.times);           //  80: animation times, 8
    appendFloats(b, {0.0, 1.0});             //  88: animated weights, 8
    appendUint16s(b, values.sparseIndices);  //  96: sparse indices, 4
    appendFloats(b, {0, 0, 2, 0, 0, 2});     // 100: sparse values, 24
    return b;
}
constexpr int kBaseBufferBytes = 124;

Json accessor(int bufferView, int componentType, int count, const char* type) {
    return Json{{"bufferView", bufferView},
                {"componentType", componentType},
                {"count", count},
                {"type", type}};
}

Json bufferView(int byteOffset, int byteLength) {
    return Json{{"buffer", 0}, {"byteOffset", byteOffset}, {"byteLength", byteLength}};
}

// A valid asset: one node, one triangle with one POSITION target, and an animation of its weight.
Json baseGltf() {
    Json positions = accessor(0, writer::kFloat, 3, "VEC3");
    positions["min"] = {0, 0, 0};
    positions["max"] = {1, 1, 0};
    Json deltas = accessor(1, writer::kFloat, 3, "VEC3");
    deltas["min"] = {0, 0, 1};
    deltas["max"] = {0, 0, 1};
    Json times = accessor(3, writer::kFloat, 2, "SCALAR");
    times["min"] = {0};
    times["max"] = {1};
    return Json{
        {"asset", {{"version", "2.0"}, {"generator", "vkmorph tools/make_corpus.cpp"}}},
        {"scene", 0},
        {"scenes", Json::array({{{"nodes", {0}}}})},
        {"nodes", Json::array({{{"name", "body"}, {"mesh", 0}}})},
        {"meshes", Json::array({{{"primitives",
                                  Json::array({{{"attributes", {{"POSITION", 0}}},
                                                {"indices", 2},
                                                {"targets", Json::array({{{"POSITION", 1}}})}}})},
                                 {"weights", {0.0}}}})},
        {"accessors",
         Json::array({positions, deltas, accessor(2, writer::kUnsignedShort, 3, "SCALAR"), times,
                      accessor(4, writer::kFloat, 2, "SCALAR")})},
        {"bufferViews",
         Json::array({bufferView(0, 36), bufferView(36, 36), bufferView(72, 6), bufferView(80, 8),
                      bufferView(88, 8), bufferView(96, 4), bufferView(100, 24)})},
        {"buffers",
         Json::array({{{"byteLength", kBaseBufferBytes}, {"uri", writer::dataUri(baseBuffer())}}})},
        {"animations",
         Json::array(
             {{{"samplers",
                Json::array({{{"input", 3}, {"output", 4}, {"interpolation", "LINEAR"}}})},
               {"channels", Json::array({{{"sampler", 0},
                                          {"target", {{"node", 0}, {"path", "weights"}}}}})}}})},
    };
}

// Makes the target accessor sparse: two replaced deltas, with `change` applied to the block.
void makeSparse(Json& g, const std::function<void(Json&)>& change = {}) {
    Json sparse = {{"count", 2},
                   {"indices", {{"bufferView", 5}, {"componentType", writer::kUnsignedShort}}},
                   {"values", {{"bufferView", 6}}}};
    if (change) {
        change(sparse);
    }
    g["accessors"][1]["sparse"] = sparse;
}

void setBuffer(Json& g, const BufferValues& values) {
    g["buffers"][0]["uri"] = writer::dataUri(baseBuffer(values));
}

Json identityMatrix() {
    return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

// ------------------------------------------------------------------ materials and images

// A 4 x 4 PNG, encoded by vkmorph's own encoder (io/image_io.h) at a fixed level.
Bytes smallPng() {
    morph::Image image;
    image.width = 4;
    image.height = 4;
    image.rgba.assign(4 * 4 * 4, 0);
    for (size_t i = 0; i < image.rgba.size(); ++i) {
        image.rgba[i] = static_cast<uint8_t>(i * 7);
    }
    std::string error;
    const std::optional<std::string> png = morph::io::encodePng(image, 9, &error);
    return png ? Bytes(png->begin(), png->end()) : Bytes{};
}

// The first bytes of a baseline JPEG of 8 x 8 grey pixels: SOI, SOF0, then with `scan` the
// start of a scan (SOS) and entropy-coded bytes, never the end-of-image marker.
Bytes jpegStart(bool scan) {
    Bytes b = {0xff, 0xd8,                                        // SOI
               0xff, 0xc0, 0, 11, 8, 0, 8, 0, 8, 1, 1, 0x11, 0};  // SOF0: 8x8, 1 component
    if (scan) {
        const Bytes sos = {0xff, 0xda, 0, 8, 1, 1, 0, 0, 63, 0, 0x12, 0x34, 0x56, 0x78};
        b.insert(b.end(), sos.begin(), sos.end());
    }
    return b;
}

// A PNG signature and IHDR (CRC included) claiming 100000 x 100000 RGBA pixels, and no more.
Bytes oversizePngHeader() {
    return {0x89, 'P',  'N',  'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I',  'H',  'D',  'R', 0,
            1,    0x86, 0xa0, 0,   1,    0x86, 0xa0, 8,    6, 0, 0, 0,  0xa8, 0x52, 0x0b, 0xc8};
}

std::string imageDataUri(const char* mimeType, const Bytes& bytes) {
    return std::string("data:") + mimeType + ";base64," + writer::base64(bytes);
}

// Gives the base asset's primitive TEXCOORD_0 (the sparse values' 24 bytes, as three VEC2) and
// material 0, whose base colour texture is `image`.
void texture(Json& g, const Json& image) {
    g["accessors"].push_back(accessor(6, writer::kFloat, 3, "VEC2"));
    Json& primitive = g["meshes"][0]["primitives"][0];
    primitive["attributes"]["TEXCOORD_0"] = g["accessors"].size() - 1;
    primitive["material"] = 0;
    g["materials"] =
        Json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
    g["textures"] = Json::array({{{"source", 0}}});
    g["images"] = Json::array({image});
}

void addSkinFiles(std::vector<OutputFile>& files);

void addMaterialFiles(std::vector<OutputFile>& files) {
    Bytes truncatedPng = smallPng();
    truncatedPng.resize(truncatedPng.size() / 2);
    Bytes corruptPng = smallPng();
    corruptPng[corruptPng.size() - 16] ^= 0x5a;  // inside IDAT: its CRC fails
    using Edit = std::function<void(Json&)>;
    const std::pair<const char*, Edit> edits[] = {
        {"material_alpha_mode_invalid.gltf",
         [](Json& g) {
             g["materials"] = Json::array({{{"alphaMode", "GLASS"}}});
             g["meshes"][0]["primitives"][0]["material"] = 0;
         }},
        {"material_index_out_of_range.gltf",
         [](Json& g) { g["meshes"][0]["primitives"][0]["material"] = 3; }},
        {"material_base_color_factor_out_of_range.gltf",
         [](Json& g) {
             g["materials"] = Json::array(
                 {{{"pbrMetallicRoughness", {{"baseColorFactor", {1.0, 1.5, 0.0, 1.0}}}}}});
             g["meshes"][0]["primitives"][0]["material"] = 0;
         }},
        {"texture_index_out_of_range.gltf",
         [](Json& g) {
             texture(g, {{"uri", "texture.png"}});
             g["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = 9;
         }},
        {"texture_source_out_of_range.gltf",
         [](Json& g) {
             texture(g, {{"uri", "texture.png"}});
             g["textures"][0]["source"] = 5;
         }},
        {"sampler_wrap_invalid.gltf",
         [](Json& g) {
             texture(g, {{"uri", "texture.png"}});
             g["samplers"] = Json::array({{{"wrapS", 1234}}});
             g["textures"][0]["sampler"] = 0;
         }},
        {"image_uri_dotdot.gltf",
         [](Json& g) {
             texture(g, {{"uri", "../obj/neutral.obj"}});
         }},
        {"image_uri_absolute.gltf",
         [](Json& g) {
             texture(g, {{"uri", "/etc/passwd"}});
         }},
        {"image_missing.gltf",
         [](Json& g) {
             texture(g, {{"uri", "no_such_texture.png"}});
         }},
        {"image_png_truncated.gltf",
         [&](Json& g) {
             texture(g, {{"uri", imageDataUri("image/png", truncatedPng)}});
         }},
        {"image_png_corrupt.gltf",
         [&](Json& g) {
             texture(g, {{"uri", imageDataUri("image/png", corruptPng)}});
         }},
        {"image_jpeg_truncated.gltf",
         [](Json& g) {
             texture(g, {{"uri", imageDataUri("image/jpeg", jpegStart(true))}});
         }},
        {"image_jpeg_corrupt.gltf",
         [](Json& g) {
             texture(g, {{"uri", imageDataUri("image/jpeg", jpegStart(false))}});
         }},
        {"image_png_oversize_header.gltf",
         [](Json& g) {
             texture(g, {{"uri", imageDataUri("image/png", oversizePngHeader())}});
         }},
        {"image_gif.gltf",
         [](Json& g) {
             texture(g, {{"uri", imageDataUri("image/gif", {'G', 'I', 'F', '8', '9', 'a', 1, 0, 1,
                                                            0, 0, 0, 0})}});
         }},
    };
    for (const auto& [name, edit] : edits) {
        Json g = baseGltf();
        edit(g);
        files.push_back({std::string("gltf/") + name, pretty(g)});
    }
}

// Each defect as an edit of the base asset.
void addGltfFiles(std::vector<OutputFile>& files) {
    using Edit = std::function<void(Json&)>;
    const std::pair<const char*, Edit> edits[] = {
        {"valid_base.gltf", [](Json&) {}},  // the reference every other file differs from
        {"missing_asset.gltf", [](Json& g) { g.erase("asset"); }},
        {"missing_asset_version.gltf", [](Json& g) { g["asset"].erase("version"); }},
        {"asset_version_3.gltf", [](Json& g) { g["asset"]["version"] = "3.0"; }},
        {"accessor_count_zero.gltf", [](Json& g) { g["accessors"][0]["count"] = 0; }},
        {"accessor_past_bufferview.gltf", [](Json& g) { g["accessors"][1]["byteOffset"] = 12; }},
        {"accessor_bufferview_out_of_range.gltf",
         [](Json& g) { g["accessors"][0]["bufferView"] = 42; }},
        {"bufferview_past_buffer.gltf", [](Json& g) { g["bufferViews"][4]["byteLength"] = 40; }},
        {"bufferview_buffer_out_of_range.gltf", [](Json& g) { g["bufferViews"][0]["buffer"] = 7; }},
        {"bytestride_smaller_than_element.gltf",
         [](Json& g) { g["bufferViews"][0]["byteStride"] = 8; }},
        {"bytestride_not_multiple_of_component.gltf",
         [](Json& g) {
             g["bufferViews"][0]["byteStride"] = 14;
             g["bufferViews"][0]["byteLength"] = 40;
         }},
        {"bad_component_type.gltf", [](Json& g) { g["accessors"][0]["componentType"] = 5130; }},
        {"position_type_scalar.gltf", [](Json& g) { g["accessors"][0]["type"] = "SCALAR"; }},
        {"sparse_indices_not_increasing.gltf",
         [](Json& g) {
             makeSparse(g);
             setBuffer(g, {.sparseIndices = {2, 0}});
         }},
        {"sparse_index_ge_count.gltf",
         [](Json& g) {
             makeSparse(g);
             setBuffer(g, {.sparseIndices = {0, 3}});
         }},
        {"sparse_values_out_of_bounds.gltf",
         [](Json& g) {
             makeSparse(g, [](Json& s) { s["values"] = {{"bufferView", 6}, {"byteOffset", 8}}; });
         }},
        {"sparse_count_over_count.gltf",
         [](Json& g) { makeSparse(g, [](Json& s) { s["count"] = 5; }); }},
        {"mesh_without_position.gltf",
         [](Json& g) { g["meshes"][0]["primitives"][0]["attributes"] = {{"NORMAL", 0}}; }},
        {"attribute_accessor_out_of_range.gltf",
         [](Json& g) { g["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 17; }},
        {"index_out_of_range.gltf", [](Json& g) { setBuffer(g, {.indices = {0, 1, 5}}); }},
        {"primitive_mode_invalid.gltf",
         [](Json& g) { g["meshes"][0]["primitives"][0]["mode"] = 9; }},
        {"mesh_weights_length_mismatch.gltf",
         [](Json& g) { g["meshes"][0]["weights"] = {0.0, 0.5}; }},
        {"node_weights_length_mismatch.gltf",
         [](Json& g) { g["nodes"][0]["weights"] = {0.1, 0.2, 0.3}; }},
        {"node_matrix_wrong_length.gltf",
         [](Json& g) { g["nodes"][0]["matrix"] = {1, 0, 0, 0, 1, 0, 0, 0, 1}; }},
        {"node_child_cycle.gltf",
         [](Json& g) {
             g["nodes"] = Json::array({{{"mesh", 0}, {"children", {1}}},
                                       {{"children", {2}}},
                                       {{"children", {1}}}});
         }},
        {"node_child_self.gltf",
         [](Json& g) { g["nodes"] = Json::array({{{"mesh", 0}, {"children", {0}}}}); }},
        {"node_two_parents.gltf",
         [](Json& g) {
             g["nodes"] = Json::array({{{"children", {2}}}, {{"children", {2}}}, {{"mesh", 0}}});
             g["scenes"][0]["nodes"] = {0, 1};
         }},
        {"node_child_out_of_range.gltf", [](Json& g) { g["nodes"][0]["children"] = {12}; }},
        {"node_mesh_out_of_range.gltf", [](Json& g) { g["nodes"][0]["mesh"] = 5; }},
        {"scene_root_out_of_range.gltf", [](Json& g) { g["scenes"][0]["nodes"] = {0, 7}; }},
        {"default_scene_out_of_range.gltf", [](Json& g) { g["scene"] = 3; }},
        {"animation_input_not_increasing.gltf",
         [](Json& g) { setBuffer(g, {.times = {0.5, 0.5}}); }},
        {"animation_output_count_mismatch.gltf", [](Json& g) { g["accessors"][4]["count"] = 1; }},
        {"animation_sampler_out_of_range.gltf",
         [](Json& g) { g["animations"][0]["channels"][0]["sampler"] = 4; }},
        {"animation_channel_node_out_of_range.gltf",
         [](Json& g) { g["animations"][0]["channels"][0]["target"]["node"] = 9; }},
        {"animation_bad_interpolation.gltf",
         [](Json& g) { g["animations"][0]["samplers"][0]["interpolation"] = "QUADRATIC"; }},
        {"uri_dotdot.gltf", [](Json& g) { g["buffers"][0]["uri"] = "../gltf/sub/../body.bin"; }},
        {"uri_absolute.gltf", [](Json& g) { g["buffers"][0]["uri"] = "/etc/passwd"; }},
        {"uri_file_scheme.gltf", [](Json& g) { g["buffers"][0]["uri"] = "file:///etc/passwd"; }},
        {"uri_http_scheme.gltf",
         [](Json& g) { g["buffers"][0]["uri"] = "http://example.com/body.bin"; }},
        {"data_uri_truncated.gltf",
         [](Json& g) {
             const std::string uri = writer::dataUri(baseBuffer());
             g["buffers"][0]["uri"] = uri.substr(0, uri.size() - 40);
         }},
        {"data_uri_invalid_base64.gltf",
         [](Json& g) {
             std::string uri = "data:application/octet-stream;base64,";
             for (int i = 0; i < 4; ++i) {
                 uri += "!!!!****####$$$$";
             }
             g["buffers"][0]["uri"] = uri;
         }},
        {"data_uri_long_truncated.gltf",
         [](Json& g) {
             const std::string uri = writer::dataUri(Bytes(30000, 0));
             g["buffers"][0]["byteLength"] = 30000;
             g["buffers"][0]["uri"] = uri.substr(0, uri.size() - 100);
         }},
        {"required_extension_draco.gltf",
         [](Json& g) {
             g["extensionsUsed"] = {"KHR_draco_mesh_compression"};
             g["extensionsRequired"] = {"KHR_draco_mesh_compression"};
         }},
        {"buffer_bytelength_mismatch.gltf", [](Json& g) { g["buffers"][0]["byteLength"] = 200; }},
        {"buffer_bin_shorter_than_bytelength.gltf",
         [](Json& g) { g["buffers"][0]["uri"] = "short.bin"; }},
        {"missing_bin_file.gltf", [](Json& g) { g["buffers"][0]["uri"] = "does_not_exist.bin"; }},
        // Values the schema forbids, which tinygltf would replace by defaults.
        {"accessor_negative_byteoffset.gltf",
         [](Json& g) { g["accessors"][0]["byteOffset"] = -12; }},
        {"bufferview_negative_byteoffset.gltf",
         [](Json& g) { g["bufferViews"][1]["byteOffset"] = -36; }},
        {"accessor_bufferview_negative.gltf", [](Json& g) { g["accessors"][0]["bufferView"] = -1; }},
        {"accessor_offset_unaligned.gltf",
         [](Json& g) {
             g["bufferViews"][1]["byteLength"] = 38;
             g["accessors"][1]["byteOffset"] = 2;
         }},
        {"accessor_total_offset_unaligned.gltf",
         [](Json& g) {
             g["bufferViews"][1]["byteOffset"] = 38;
             g["bufferViews"][1]["byteLength"] = 24;
         }},
        {"node_matrix_and_trs.gltf",
         [](Json& g) {
             g["nodes"][0]["matrix"] = identityMatrix();
             g["nodes"][0]["translation"] = {1, 0, 0};
         }},
        // Finite doubles that are not finite floats.
        {"node_translation_float_overflow.gltf",
         [](Json& g) { g["nodes"][0]["translation"] = {3.5e38, 0, 0}; }},
        {"node_scale_1e39.gltf", [](Json& g) { g["nodes"][0]["scale"] = {1, 1e39, 1}; }},
        {"mesh_weight_float_overflow.gltf", [](Json& g) { g["meshes"][0]["weights"] = {-1e39}; }},
        // Finite inputs whose product overflows float32 at run time: checked per frame.
        {"world_translation_overflow.gltf",
         [](Json& g) {
             g["nodes"][0]["translation"] = {3e37, 0, 0};
             g["nodes"].push_back({{"name", "parent"}, {"scale", {10, 10, 10}}, {"children", {0}}});
             g["scenes"][0]["nodes"] = {1};
         }},
        {"morph_weight_sum_overflow.gltf",
         [](Json& g) {
             g.erase("animations");
             g["meshes"][0]["weights"] = {3e38};
         }},
        // Recoverable (a warning), fatal only under --strict.
        {"node_rotation_not_unit.gltf", [](Json& g) { g["nodes"][0]["rotation"] = {0, 0, 0, 1.1}; }},
        {"node_rotation_zero.gltf", [](Json& g) { g["nodes"][0]["rotation"] = {0, 0, 0, 0}; }},
        // Animation channels the validator reports as errors.
        {"animation_unknown_path.gltf",
         [](Json& g) { g["animations"][0]["channels"][0]["target"]["path"] = "color"; }},
        {"animation_weights_no_morphs.gltf",
         [](Json& g) {
             g["nodes"].push_back({{"name", "plain"}});
             g["scenes"][0]["nodes"].push_back(1);
             g["animations"][0]["channels"][0]["target"]["node"] = 1;
         }},
        {"animation_duplicate_targets.gltf",
         [](Json& g) {
             g["animations"][0]["channels"].push_back(
                 {{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}});
         }},
        {"scene_non_root_node.gltf",
         [](Json& g) {
             g["nodes"].push_back({{"children", {0}}});
             g["scenes"][0]["nodes"] = {1, 0};
         }},
    };
    for (const auto& [name, edit] : edits) {
        Json g = baseGltf();
        edit(g);
        files.push_back({std::string("gltf/") + name, pretty(g)});
    }
    // A buffer file shorter than the byteLength that points at it.
    Bytes shortBin = baseBuffer();
    shortBin.resize(100);
    files.push_back({"gltf/short.bin", toString(shortBin)});

    addMaterialFiles(files);
    addSkinFiles(files);

    // Not JSON at all, or not complete JSON.
    files.push_back({"gltf/invalid_json.gltf",
                     "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [ {\"nodes\": [0] } ,\n"});
    files.push_back({"gltf/not_json_at_all.gltf", "this is not json\n"});
    files.push_back({"gltf/empty.gltf", ""});

    // 100,000 nested arrays in extras: a recursive JSON reader would overflow its stack.
    constexpr size_t kDeepLevels = 100000;
    const std::string deepExtras = std::string("{\"asset\": {\"version\": \"2.0\"}, \"extras\": ") +
                                   std::string(kDeepLevels, '[') + std::string(kDeepLevels, ']') +
                                   "}";
    files.push_back({"gltf/deep_extras.gltf", deepExtras + "\n"});
    // The same in a GLB's JSON chunk (no BIN chunk).
    files.push_back({"glb/deep_json_chunk.glb", writer::glb(deepExtras, {})});
}

// ---------------------------------------------------------------------------------- skins

// The skin's buffer (buffers[1] of the skinned base): JOINTS_0 (UNSIGNED_BYTE, 12 bytes),
// WEIGHTS_0 (FLOAT, 48) and two inverse bind matrices (128); the parameters are the values some
// defects change.
struct SkinValues {
    std::vector<double> joints = {0, 1, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0};
    std::vector<double> weights = {0.5, 0.5, 0, 0, 1, 0, 0, 0, 0.25, 0.75, 0, 0};
    double ibmLastRow = 1.0;  // the last element of the second matrix
};
constexpr int kSkinBufferBytes = 188;

Bytes skinBuffer(const SkinValues& values = {}) {
    Bytes b;
    for (double joint : values.joints) {
        writer::appendComponent(b, writer::kUnsignedByte, joint);  //   0: joints, 12 bytes
    }
    appendFloats(b, values.weights);  //  12: weights, 48
    // 60: translations by (0, -1, 0) and (-1, -1, 0), the inverses of where the joints are bound.
    appendFloats(b, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1});
    appendFloats(b, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, -1, 0, values.ibmLastRow});
    return b;
}

Json skinBufferView(int byteOffset, int byteLength) {
    return Json{{"buffer", 1}, {"byteOffset", byteOffset}, {"byteLength", byteLength}};
}

// The base asset, skinned: node 0 draws its mesh with skin 0, whose joints are node 1 ("hip", a
// root) and its child node 2 ("knee"); JOINTS_0 is accessor 5, WEIGHTS_0 accessor 6, the inverse
// bind matrices accessor 7.
Json skinnedGltf(const SkinValues& values = {}) {
    Json g = baseGltf();
    g["buffers"].push_back(
        {{"byteLength", kSkinBufferBytes}, {"uri", writer::dataUri(skinBuffer(values))}});
    g["bufferViews"].push_back(skinBufferView(0, 12));
    g["bufferViews"].push_back(skinBufferView(12, 48));
    g["bufferViews"].push_back(skinBufferView(60, 128));
    g["accessors"].push_back(accessor(7, writer::kUnsignedByte, 3, "VEC4"));
    g["accessors"].push_back(accessor(8, writer::kFloat, 3, "VEC4"));
    g["accessors"].push_back(accessor(9, writer::kFloat, 2, "MAT4"));
    g["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = 5;
    g["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = 6;
    g["nodes"][0]["skin"] = 0;
    g["nodes"].push_back({{"name", "hip"}, {"children", {2}}, {"translation", {0, 1, 0}}});
    g["nodes"].push_back({{"name", "knee"}, {"translation", {1, 0, 0}}});
    g["scenes"][0]["nodes"] = {0, 1};
    g["skins"] = Json::array({{{"joints", {1, 2}}, {"inverseBindMatrices", 7}, {"skeleton", 1}}});
    return g;
}

void setSkinBuffer(Json& g, const SkinValues& values) {
    g["buffers"][1]["uri"] = writer::dataUri(skinBuffer(values));
}

// Each skin defect as an edit of the skinned base (docs/GLTF.md, "Skins").
void addSkinFiles(std::vector<OutputFile>& files) {
    using Edit = std::function<void(Json&)>;
    const std::pair<const char*, Edit> edits[] = {
        {"skin_valid.gltf", [](Json&) {}},
        {"skin_joint_index_past_joints.gltf",
         [](Json& g) {
             SkinValues values;
             values.joints[1] = 5;  // vertex 0's second joint, weight 0.5
             setSkinBuffer(g, values);
         }},
        {"skin_joint_not_a_node.gltf",
         [](Json& g) {
             g["skins"][0]["joints"] = {1, 9};
         }},
        {"skin_joints_without_weights.gltf",
         [](Json& g) { g["meshes"][0]["primitives"][0]["attributes"].erase("WEIGHTS_0"); }},
        {"skin_weights_without_joints.gltf",
         [](Json& g) { g["meshes"][0]["primitives"][0]["attributes"].erase("JOINTS_0"); }},
        {"skin_weight_negative.gltf",
         [](Json& g) {
             SkinValues values;
             values.weights[0] = 1.5;
             values.weights[1] = -0.5;
             setSkinBuffer(g, values);
         }},
        {"skin_weights_not_normalized.gltf",
         [](Json& g) {
             SkinValues values;
             values.weights[4] = 0.5;  // vertex 1 sums to 0.5
             setSkinBuffer(g, values);
         }},
        {"skin_joints_float.gltf", [](Json& g) { g["accessors"][5]["componentType"] = 5126; }},
        {"skin_ibm_count_short.gltf", [](Json& g) { g["accessors"][7]["count"] = 1; }},
        {"skin_ibm_type_vec4.gltf",
         [](Json& g) {
             g["accessors"][7]["type"] = "VEC4";
             g["accessors"][7]["count"] = 8;
         }},
        {"skin_ibm_projective.gltf", [](Json& g) { setSkinBuffer(g, {.ibmLastRow = 2.0}); }},
        {"skin_no_joints.gltf", [](Json& g) { g["skins"][0]["joints"] = Json::array(); }},
        {"skin_no_common_root.gltf",
         [](Json& g) {
             g["nodes"][1].erase("children");
             g["scenes"][0]["nodes"] = {0, 1, 2};
             g["skins"][0].erase("skeleton");
         }},
        {"skin_skeleton_invalid.gltf", [](Json& g) { g["skins"][0]["skeleton"] = 2; }},
        {"skin_out_of_range.gltf", [](Json& g) { g["nodes"][0]["skin"] = 4; }},
        {"skin_on_unskinned_mesh.gltf",
         [](Json& g) {
             auto& attributes = g["meshes"][0]["primitives"][0]["attributes"];
             attributes.erase("JOINTS_0");
             attributes.erase("WEIGHTS_0");
         }},
        {"skin_without_mesh.gltf", [](Json& g) { g["nodes"][1]["skin"] = 0; }},
    };
    for (const auto& [name, edit] : edits) {
        Json g = skinnedGltf();
        edit(g);
        files.push_back({std::string("gltf/") + name, pretty(g)});
    }
}

// ---------------------------------------------------------------------------------- GLB

// The GLB fields a defect changes, by byte offset (glTF 2.0 §4.4): the 12-byte header (magic,
// version, total length), then chunks of (length, type, data).
constexpr size_t kVersionOffset = 4;
constexpr size_t kTotalLengthOffset = 8;
constexpr size_t kJsonChunkOffset = 12;

uint32_t readU32(const std::string& glb, size_t offset) {
    uint32_t value = 0;
    std::memcpy(&value, glb.data() + offset, 4);  // little-endian, as the hosts we build on
    return value;
}

void writeU32(std::string& glb, size_t offset, uint32_t value) {
    Bytes bytes;
    writer::appendLittleEndian(bytes, value, 4);
    glb.replace(offset, 4, toString(bytes));
}

void addToU32(std::string& glb, size_t offset, int64_t delta) {
    writeU32(glb, offset, static_cast<uint32_t>(readU32(glb, offset) + delta));
}

constexpr std::string_view kBinChunkType("BIN\0", 4);

// Where the chunk after the JSON chunk starts.
size_t secondChunkOffset(const std::string& glb) {
    return kJsonChunkOffset + 8 + readU32(glb, kJsonChunkOffset);
}

std::string chunk(std::string_view type, const std::string& data) {
    Bytes length;
    writer::appendLittleEndian(length, data.size(), 4);
    return toString(length) + std::string(type) + data;
}

// Inserts a whole chunk at `offset` and keeps the header's total length right.
void insertChunk(std::string& glb, size_t offset, const std::string& chunkBytes) {
    glb.insert(offset, chunkBytes);
    addToU32(glb, kTotalLengthOffset, static_cast<int64_t>(chunkBytes.size()));
}

// The base asset as a GLB: the buffer lives in the BIN chunk.
Json baseGlbJson() {
    Json g = baseGltf();
    g["buffers"] = Json::array({{{"byteLength", kBaseBufferBytes}}});
    return g;
}

std::string canonicalGlb(const Json& json, const Bytes& bin) {
    return writer::glb(json.dump(), bin);
}

void addGlbFiles(std::vector<OutputFile>& files) {
    const Bytes bin = baseBuffer();
    const std::string base = canonicalGlb(baseGlbJson(), bin);
    using Patch = std::function<void(std::string&)>;
    const std::pair<const char*, Patch> patches[] = {
        {"bad_magic.glb", [](std::string& glb) { glb[3] = 'f'; }},
        {"wrong_version.glb", [](std::string& glb) { writeU32(glb, kVersionOffset, 1); }},
        {"length_larger_than_file.glb",
         [](std::string& glb) { addToU32(glb, kTotalLengthOffset, 4096); }},
        {"json_chunk_length_past_end.glb",
         [](std::string& glb) { addToU32(glb, kJsonChunkOffset, 100000); }},
        {"json_chunk_type_wrong.glb",
         [](std::string& glb) { glb.replace(kJsonChunkOffset + 4, 4, "JSUN"); }},
        {"truncated_header.glb", [](std::string& glb) { glb.resize(8); }},
        {"truncated_in_json.glb", [](std::string& glb) { glb.resize(60); }},
        // The container's own rules (§4.4).
        {"length_smaller_than_file.glb", [](std::string& glb) { glb.append(8, '\0'); }},
        {"bin_chunk_past_end.glb",
         [](std::string& glb) { addToU32(glb, secondChunkOffset(glb), 4096); }},
        {"duplicate_bin_chunk.glb",
         [](std::string& glb) {
             insertChunk(glb, glb.size(), chunk(kBinChunkType, std::string(4, '\0')));
         }},
    };
    for (const auto& [name, patch] : patches) {
        std::string glb = base;
        patch(glb);
        files.push_back({std::string("glb/") + name, glb});
    }

    files.push_back({"glb/missing_bin_chunk.glb", canonicalGlb(baseGlbJson(), {})});
    Bytes shortBin = bin;
    shortBin.resize(64);
    files.push_back(
        {"glb/bin_chunk_shorter_than_buffer.glb", canonicalGlb(baseGlbJson(), shortBin)});
    // A BIN chunk of 122 bytes whose length is not padded to a multiple of 4.
    {
        Bytes unaligned = bin;
        unaligned.resize(122);
        std::string glb = canonicalGlb(baseGlbJson(), {});
        insertChunk(glb, glb.size(), chunk(kBinChunkType, toString(unaligned)));
        files.push_back({"glb/bin_chunk_length_unaligned.glb", glb});
    }
    // The BIN chunk after an unknown chunk instead of right after the JSON chunk.
    {
        std::string glb = canonicalGlb(baseGlbJson(), {});
        insertChunk(glb, glb.size(), chunk("XTRA", std::string(4, '\0')));
        insertChunk(glb, glb.size(), chunk(kBinChunkType, toString(bin)));
        files.push_back({"glb/bin_chunk_not_second.glb", glb});
    }
    {
        Json g = baseGlbJson();
        g["accessors"][0]["count"] = 0;
        files.push_back({"glb/accessor_count_zero.glb", canonicalGlb(g, bin)});
    }
    // Images in a bufferView of the BIN chunk, after the base buffer's 124 bytes.
    const std::pair<const char*, std::pair<const char*, Bytes>> images[] = {
        {"image_bufferview_jpeg_truncated.glb", {"image/jpeg", jpegStart(true)}},
        {"image_bufferview_png_corrupt.glb",
         {"image/png",
          [] {
              Bytes png = smallPng();
              png[png.size() - 16] ^= 0x5a;
              return png;
          }()}},
        {"image_bufferview_png_oversize_header.glb", {"image/png", oversizePngHeader()}},
    };
    for (const auto& [name, image] : images) {
        Bytes withImage = bin;
        withImage.insert(withImage.end(), image.second.begin(), image.second.end());
        Json g = baseGlbJson();
        g["buffers"][0]["byteLength"] = withImage.size();
        g["bufferViews"].push_back(
            bufferView(kBaseBufferBytes, static_cast<int>(image.second.size())));
        texture(g, {{"bufferView", g["bufferViews"].size() - 1}, {"mimeType", image.first}});
        files.push_back({std::string("glb/") + name, canonicalGlb(g, withImage)});
    }
}

// ---------------------------------------------------------------------------------- scene

Json baseScene() {
    return Json{
        {"mesh", {{"neutral", "neutral.obj"}, {"targets", {"target.obj"}}}},
        {"duration", 2.0},
        {"frame_rate", 30},
        {"path", "linear"},
        {"keyframes",
         Json::array({{{"t", 0.0}, {"position", {0, 0, 0}}, {"orientation", {0, 0, 0, 1}}},
                      {{"t", 1.0}, {"position", {1, 0, 0}}},
                      {{"t", 2.0}, {"position", {2, 0, 0}}}})},
        {"weights",
         Json::array({{{"target", 0},
                       {"keyframes", Json::array({{{"t", 0}, {"w", 0}}, {{"t", 2}, {"w", 1}}})}}})},
    };
}

void addSceneFiles(std::vector<OutputFile>& files) {
    using Edit = std::function<void(Json&)>;
    const std::pair<const char*, Edit> edits[] = {
        // The reference; .txt so that the fuzz and corpus globs for *.json skip it.
        {"valid_base.json.txt", [](Json&) {}},
        {"unknown_key.json", [](Json& s) { s["frame_rte"] = 24; }},
        {"unknown_key_in_keyframe.json",
         [](Json& s) {
             s["keyframes"][1]["rotation"] = {0, 0, 0, 1};
         }},
        {"keyframes_not_increasing.json", [](Json& s) { s["keyframes"][2]["t"] = 1.0; }},
        {"weight_keys_not_increasing.json",
         [](Json& s) {
             s["weights"][0]["keyframes"] =
                 Json::array({{{"t", 1}, {"w", 0}}, {{"t", 0.5}, {"w", 1}}});
         }},
        {"orientation_wrong_length.json",
         [](Json& s) {
             s["keyframes"][0]["orientation"] = {0, 0, 1};
         }},
        {"orientation_zero.json",
         [](Json& s) {
             s["keyframes"][0]["orientation"] = {0, 0, 0, 0};
         }},
        {"position_not_number.json",
         [](Json& s) {
             s["keyframes"][1]["position"] = Json::array({1, "0", 0});
         }},
        {"position_missing.json", [](Json& s) { s["keyframes"][1].erase("position"); }},
        {"bad_ease_name.json", [](Json& s) { s["ease"] = "bouncy"; }},
        {"ease_list_length_mismatch.json",
         [](Json& s) {
             s["ease"] = {"in", "out", "inout"};
         }},
        {"bad_path_name.json", [](Json& s) { s["path"] = "spline"; }},
        {"loop_last_not_first.json",
         [](Json& s) {
             s["loop"] = true;
             s["weights"][0]["keyframes"][1]["w"] = 0;
         }},
        {"weights_target_out_of_range.json", [](Json& s) { s["weights"][0]["target"] = 3; }},
        {"weights_target_negative.json", [](Json& s) { s["weights"][0]["target"] = -1; }},
        {"weight_out_of_range.json", [](Json& s) { s["weights"][0]["keyframes"][1]["w"] = 5000; }},
        {"mesh_path_dotdot.json", [](Json& s) { s["mesh"]["neutral"] = "../obj/neutral.obj"; }},
        {"mesh_path_absolute.json", [](Json& s) { s["mesh"]["neutral"] = "/etc/passwd"; }},
        {"target_path_dotdot.json",
         [](Json& s) { s["mesh"]["targets"] = {"sub/../../obj/neutral.obj"}; }},
        {"negative_duration.json", [](Json& s) { s["duration"] = -2.0; }},
        {"frame_rate_zero.json", [](Json& s) { s["frame_rate"] = 0; }},
        {"missing_mesh.json", [](Json& s) { s.erase("mesh"); }},
        {"mesh_file_missing.json", [](Json& s) { s["mesh"]["neutral"] = "no_such_mesh.obj"; }},
        {"mesh_file_defective.json", [](Json& s) { s["mesh"]["neutral"] = "defective.obj"; }},
        {"one_keyframe.json",
         [](Json& s) {
             s["keyframes"] = Json::array({{{"t", 0}, {"position", {0, 0, 0}}}});
         }},
        {"time_units_bad.json", [](Json& s) { s["time_units"] = "minutes"; }},
        {"squash_strength_out_of_range.json",
         [](Json& s) {
             s["squash_stretch"] = {{"strength", 1000}};
         }},
    };
    for (const auto& [name, edit] : edits) {
        Json s = baseScene();
        edit(s);
        files.push_back({std::string("scene/") + name, pretty(s)});
    }
    // Defects no JSON library writes, and the meshes the scenes refer to.
    const std::pair<const char*, std::string> texts[] = {
        {"invalid_json.json", "{\"mesh\": {\"neutral\": \"neutral.obj\"}, \"keyframes\": [\n"},
        {"trailing_comma.json", "{\"mesh\": {\"neutral\": \"neutral.obj\"}, \"weights\": [],}\n"},
        {"duplicate_key.json",
         "{\"mesh\": {\"neutral\": \"neutral.obj\"}, \"loop\": true, \"loop\": false,\n"
         " \"keyframes\": [{\"t\": 0, \"position\": [0,0,0]}, {\"t\": 1, \"position\": "
         "[0,0,0]}]}\n"},
        {"position_1e999.json",
         "{\"mesh\": {\"neutral\": \"neutral.obj\"},\n"
         " \"keyframes\": [{\"t\": 0, \"position\": [0,0,0]}, {\"t\": 1, \"position\": "
         "[1e999,0,0]}]}\n"},
        {"neutral.obj", kNeutralObj},
        {"target.obj", std::string(kTargetVertices) + kTetrahedronFaces},
        {"defective.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n"},
    };
    for (const auto& [name, text] : texts) {
        files.push_back({std::string("scene/") + name, text});
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr,
                     "usage: vkmorph_make_corpus OUTPUT_DIR\n"
                     "writes the bad-input corpus (obj/, gltf/, glb/, scene/ under OUTPUT_DIR)\n");
        return 2;
    }
    std::vector<OutputFile> files;
    addObjFiles(files);
    addGltfFiles(files);
    addGlbFiles(files);
    addSceneFiles(files);

    const std::filesystem::path outputDir = argv[1];
    for (const OutputFile& file : files) {
        const std::filesystem::path path = outputDir / file.name;
        std::error_code ec;
        std::filesystem::create_directories(path.parent_path(), ec);
        std::string error;
        if (ec) {
            error = "cannot create " + path.parent_path().string() + ": " + ec.message();
        } else {
            morph::io::writeFileAtomically(path, file.bytes, &error);
        }
        if (!error.empty()) {
            std::fprintf(stderr, "vkmorph_make_corpus: %s\n", error.c_str());
            return 1;
        }
    }
    std::printf("vkmorph_make_corpus: wrote %zu files under %s\n", files.size(), argv[1]);
    return 0;
}
