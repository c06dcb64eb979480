#!/usr/bin/env python3
"""Regenerates the committed bad-input corpus (obj/, gltf/, glb/, scene/) next to this file.

Each file has exactly one defect and is named for it. The manifest is cases.txt (hand-written).
The one file too big to commit (an OBJ line over the 1 MiB limit) is made at test time by
obj/line_over_1mib.obj.sh, which run_case.sh runs for `{gen:...}` arguments.
"""
import base64, copy, json, os, struct

HERE = os.path.dirname(os.path.abspath(__file__))

def write(rel, data):
    path = os.path.join(HERE, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(path, mode) as f:
        f.write(data)

# ------------------------------------------------------------------ OBJ
NEUTRAL = """# valid neutral: a tetrahedron, 4 vertices, 4 faces
v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
f 1 3 2
f 1 2 4
f 1 4 3
f 2 3 4
"""
TARGET_OK_V = "v 0 0 0\nv 1.5 0 0\nv 0 1.5 0\nv 0 0 1.5\n"
FACES = "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
OBJ = {
    "neutral.obj": NEUTRAL,
    # Finite coordinates whose blend at weight 1000 overflows float32 (1e36 + 1000 * 1e36).
    "huge_neutral.obj": "v 1e36 0 0\nv 0 1e36 0\nv 0 0 1e36\nf 1 2 3\n",
    "huge_target.obj": "v 2e36 0 0\nv 0 2e36 0\nv 0 0 2e36\nf 1 2 3\n",
    "empty.obj": "",
    "only_comments.obj": "# nothing here\n# but comments\n\n   # and blanks\n",
    "garbage_lines_only.obj": "hello world\nthis is not an obj file\n@@@ ### !!!\n",
    "garbage_token_in_vertex.obj": "v 0 0 0\nv 1 zork 0\nv 0 1 0\nf 1 2 3\n",
    "number_with_trailing_junk.obj": "v 0 0 0\nv 1.5x 0 0\nv 0 1 0\nf 1 2 3\n",
    "vertex_two_numbers.obj": "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n",
    "vertex_five_numbers.obj": "v 0 0 0\nv 1 0 0 1 1\nv 0 1 0\nf 1 2 3\n",
    "face_index_zero.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
    "face_index_out_of_range.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
    "face_index_huge.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n",
    "face_negative_index_out_of_range.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n",
    "face_malformed_corner.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n",
    "face_two_corners.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
    "normal_index_out_of_range.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//7\n",
    "texcoord_index_out_of_range.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/5\n",
    "coordinate_nan.obj": "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n",
    "coordinate_inf.obj": "v 0 0 0\nv 1 -inf 0\nv 0 1 0\nf 1 2 3\n",
    "coordinate_1e999.obj": "v 0 0 0\nv 1 0 1e999\nv 0 1 0\nf 1 2 3\n",
    "normal_nan.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nf 1//1 2//1 3//1\n",
    "no_faces.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\n",
    "target_fewer_vertices.obj": "v 0 0 0\nv 1.5 0 0\nv 0 1.5 0\nf 1 3 2\nf 1 2 3\nf 1 3 2\nf 2 3 1\n",
    "target_more_vertices.obj": TARGET_OK_V + "v 9 9 9\n" + FACES,
    "target_fewer_faces.obj": TARGET_OK_V + "f 1 3 2\nf 1 2 4\nf 1 4 3\n",
    "target_different_faces.obj": TARGET_OK_V + "f 1 3 2\nf 1 2 4\nf 1 3 4\nf 2 3 4\n",
}

# ------------------------------------------------------------------ glTF
def f32(*v): return struct.pack("<%df" % len(v), *v)
def u16(*v): return struct.pack("<%dH" % len(v), *v)

def buffer_bytes(indices=(0, 1, 2), times=(0.0, 1.0), sparse_idx=(0, 2)):
    b = f32(0, 0, 0, 1, 0, 0, 0, 1, 0)            # 0: positions, 36
    b += f32(0, 0, 1, 0, 0, 1, 0, 0, 1)           # 36: target deltas, 36
    b += u16(*indices) + b"\0\0"                  # 72: indices, 6 (+2 pad)
    b += f32(*times)                              # 80: times, 8
    b += f32(0.0, 1.0)                            # 88: weights, 8
    b += u16(*sparse_idx)                         # 96: sparse indices, 4
    b += f32(0, 0, 2, 0, 0, 2)                    # 100: sparse values, 24
    assert len(b) == 124
    return b

def data_uri(b):
    return "data:application/octet-stream;base64," + base64.b64encode(b).decode()

def base_gltf():
    return {
        "asset": {"version": "2.0", "generator": "vkmorph tests/corpus/generate.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "body", "mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 2,
                                    "targets": [{"POSITION": 1}]}],
                    "weights": [0.0]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 1], "max": [0, 0, 1]},
            {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"},
            {"bufferView": 3, "componentType": 5126, "count": 2, "type": "SCALAR",
             "min": [0], "max": [1]},
            {"bufferView": 4, "componentType": 5126, "count": 2, "type": "SCALAR"},
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 36},
            {"buffer": 0, "byteOffset": 72, "byteLength": 6},
            {"buffer": 0, "byteOffset": 80, "byteLength": 8},
            {"buffer": 0, "byteOffset": 88, "byteLength": 8},
            {"buffer": 0, "byteOffset": 96, "byteLength": 4},
            {"buffer": 0, "byteOffset": 100, "byteLength": 24},
        ],
        "buffers": [{"byteLength": 124, "uri": data_uri(buffer_bytes())}],
        "animations": [{"samplers": [{"input": 3, "output": 4, "interpolation": "LINEAR"}],
                        "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}],
    }

def with_sparse(g, **over):
    sp = {"count": 2, "indices": {"bufferView": 5, "componentType": 5123},
          "values": {"bufferView": 6}}
    sp.update(over)
    g["accessors"][1]["sparse"] = sp
    return g

def m(fn):
    g = base_gltf()
    fn(g)
    return g

def setbuf(g, **kw):
    g["buffers"][0]["uri"] = data_uri(buffer_bytes(**kw))

GLTF = {
    "valid_base.gltf": m(lambda g: None),   # reference only (not a case)
    "missing_asset.gltf": m(lambda g: g.pop("asset")),
    "missing_asset_version.gltf": m(lambda g: g["asset"].pop("version")),
    "asset_version_3.gltf": m(lambda g: g["asset"].update(version="3.0")),
    "accessor_count_zero.gltf": m(lambda g: g["accessors"][0].update(count=0)),
    "accessor_past_bufferview.gltf": m(lambda g: g["accessors"][1].update(byteOffset=12)),
    "accessor_bufferview_out_of_range.gltf": m(lambda g: g["accessors"][0].update(bufferView=42)),
    "bufferview_past_buffer.gltf": m(lambda g: g["bufferViews"][4].update(byteLength=40)),
    "bufferview_buffer_out_of_range.gltf": m(lambda g: g["bufferViews"][0].update(buffer=7)),
    "bytestride_smaller_than_element.gltf": m(lambda g: g["bufferViews"][0].update(byteStride=8)),
    "bytestride_not_multiple_of_component.gltf": m(lambda g: g["bufferViews"][0].update(byteStride=14, byteLength=40)),
    "bad_component_type.gltf": m(lambda g: g["accessors"][0].update(componentType=5130)),
    "position_type_scalar.gltf": m(lambda g: g["accessors"][0].update(type="SCALAR")),
    "sparse_indices_not_increasing.gltf": m(lambda g: (with_sparse(g), setbuf(g, sparse_idx=(2, 0)))[0] and None),
    "sparse_index_ge_count.gltf": m(lambda g: (with_sparse(g), setbuf(g, sparse_idx=(0, 3)))[0] and None),
    "sparse_values_out_of_bounds.gltf": m(lambda g: with_sparse(g, values={"bufferView": 6, "byteOffset": 8}) and None),
    "sparse_count_over_count.gltf": m(lambda g: with_sparse(g, count=5) and None),
    "mesh_without_position.gltf": m(lambda g: g["meshes"][0]["primitives"][0].update(attributes={"NORMAL": 0})),
    "attribute_accessor_out_of_range.gltf": m(lambda g: g["meshes"][0]["primitives"][0]["attributes"].update(POSITION=17)),
    "index_out_of_range.gltf": m(lambda g: setbuf(g, indices=(0, 1, 5))),
    "primitive_mode_invalid.gltf": m(lambda g: g["meshes"][0]["primitives"][0].update(mode=9)),
    "mesh_weights_length_mismatch.gltf": m(lambda g: g["meshes"][0].update(weights=[0.0, 0.5])),
    "node_weights_length_mismatch.gltf": m(lambda g: g["nodes"][0].update(weights=[0.1, 0.2, 0.3])),
    "node_matrix_wrong_length.gltf": m(lambda g: g["nodes"][0].update(matrix=[1, 0, 0, 0, 1, 0, 0, 0, 1])),
    "node_child_cycle.gltf": m(lambda g: g.update(nodes=[{"mesh": 0, "children": [1]}, {"children": [2]}, {"children": [1]}])),
    "node_child_self.gltf": m(lambda g: g.update(nodes=[{"mesh": 0, "children": [0]}])),
    "node_two_parents.gltf": m(lambda g: (g.update(nodes=[{"children": [2]}, {"children": [2]}, {"mesh": 0}]), g["scenes"][0].update(nodes=[0, 1]))[0]),
    "node_child_out_of_range.gltf": m(lambda g: g["nodes"][0].update(children=[12])),
    "node_mesh_out_of_range.gltf": m(lambda g: g["nodes"][0].update(mesh=5)),
    "scene_root_out_of_range.gltf": m(lambda g: g["scenes"][0].update(nodes=[0, 7])),
    "default_scene_out_of_range.gltf": m(lambda g: g.update(scene=3)),
    "animation_input_not_increasing.gltf": m(lambda g: setbuf(g, times=(0.5, 0.5))),
    "animation_output_count_mismatch.gltf": m(lambda g: g["accessors"][4].update(count=1)),
    "animation_sampler_out_of_range.gltf": m(lambda g: g["animations"][0]["channels"][0].update(sampler=4)),
    "animation_channel_node_out_of_range.gltf": m(lambda g: g["animations"][0]["channels"][0]["target"].update(node=9)),
    "animation_bad_interpolation.gltf": m(lambda g: g["animations"][0]["samplers"][0].update(interpolation="QUADRATIC")),
    "uri_dotdot.gltf": m(lambda g: g["buffers"][0].update(uri="../gltf/sub/../body.bin")),
    "uri_absolute.gltf": m(lambda g: g["buffers"][0].update(uri="/etc/passwd")),
    "uri_file_scheme.gltf": m(lambda g: g["buffers"][0].update(uri="file:///etc/passwd")),
    "uri_http_scheme.gltf": m(lambda g: g["buffers"][0].update(uri="http://example.com/body.bin")),
    "data_uri_truncated.gltf": m(lambda g: g["buffers"][0].update(uri=data_uri(buffer_bytes())[:-40])),
    "data_uri_invalid_base64.gltf": m(lambda g: g["buffers"][0].update(uri="data:application/octet-stream;base64,!!!!****####$$$$" * 4)),
    "data_uri_long_truncated.gltf": m(lambda g: g["buffers"][0].update(byteLength=30000, uri=data_uri(bytes(30000))[:-100])),
    "required_extension_draco.gltf": m(lambda g: g.update(extensionsUsed=["KHR_draco_mesh_compression"], extensionsRequired=["KHR_draco_mesh_compression"])),
    "buffer_bytelength_mismatch.gltf": m(lambda g: g["buffers"][0].update(byteLength=200)),
    "buffer_bin_shorter_than_bytelength.gltf": m(lambda g: g["buffers"][0].update(uri="short.bin")),
    "missing_bin_file.gltf": m(lambda g: g["buffers"][0].update(uri="does_not_exist.bin")),
    # Values the schema forbids, which tinygltf would replace by defaults.
    "accessor_negative_byteoffset.gltf": m(lambda g: g["accessors"][0].update(byteOffset=-12)),
    "bufferview_negative_byteoffset.gltf": m(lambda g: g["bufferViews"][1].update(byteOffset=-36)),
    "accessor_bufferview_negative.gltf": m(lambda g: g["accessors"][0].update(bufferView=-1)),
    "accessor_offset_unaligned.gltf": m(lambda g: (g["bufferViews"][1].update(byteLength=38), g["accessors"][1].update(byteOffset=2))),
    "accessor_total_offset_unaligned.gltf": m(lambda g: g["bufferViews"][1].update(byteOffset=38, byteLength=24)),
    "node_matrix_and_trs.gltf": m(lambda g: g["nodes"][0].update(matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], translation=[1, 0, 0])),
    # Finite doubles that are not finite floats.
    "node_translation_float_overflow.gltf": m(lambda g: g["nodes"][0].update(translation=[3.5e38, 0, 0])),
    "node_scale_1e39.gltf": m(lambda g: g["nodes"][0].update(scale=[1, 1e39, 1])),
    "mesh_weight_float_overflow.gltf": m(lambda g: g["meshes"][0].update(weights=[-1e39])),
    # Finite inputs whose product overflows float32 at run time: checked per frame by the CLI.
    "world_translation_overflow.gltf": m(lambda g: (g["nodes"][0].update(translation=[3e37, 0, 0]), g["nodes"].append({"name": "parent", "scale": [10, 10, 10], "children": [0]}), g["scenes"][0].update(nodes=[1]))),
    "morph_weight_sum_overflow.gltf": m(lambda g: (g.pop("animations"), g["meshes"][0].update(weights=[3e38]))),
    # Recoverable (a warning), fatal only under --strict.
    "node_rotation_not_unit.gltf": m(lambda g: g["nodes"][0].update(rotation=[0, 0, 0, 1.1])),
    "node_rotation_zero.gltf": m(lambda g: g["nodes"][0].update(rotation=[0, 0, 0, 0])),
    # Animation channels the validator reports as errors.
    "animation_unknown_path.gltf": m(lambda g: g["animations"][0]["channels"][0]["target"].update(path="color")),
    "animation_weights_no_morphs.gltf": m(lambda g: (g["nodes"].append({"name": "plain"}), g["scenes"][0]["nodes"].append(1), g["animations"][0]["channels"][0]["target"].update(node=1))),
    "animation_duplicate_targets.gltf": m(lambda g: g["animations"][0]["channels"].append({"sampler": 0, "target": {"node": 0, "path": "weights"}})),
    "scene_non_root_node.gltf": m(lambda g: (g["nodes"].append({"children": [0]}), g["scenes"][0].update(nodes=[1, 0]))),
}

BIN_FILES = {"short.bin": buffer_bytes()[:100]}

TEXT_GLTF = {
    "invalid_json.gltf": '{"asset": {"version": "2.0"}, "scenes": [ {"nodes": [0] } ,\n',
    "not_json_at_all.gltf": "this is not json\n",
    "empty.gltf": "",
}

# ------------------------------------------------------------------ GLB
def glb_base():
    g = base_gltf()
    g["buffers"] = [{"byteLength": 124}]
    return g

def pad(b, c):
    return b + c * ((4 - len(b) % 4) % 4)

def make_glb(g, bin_bytes=None, magic=b"glTF", version=2, length_delta=0, json_type=b"JSON",
             json_len_delta=0, bin_type=b"BIN\0", bin_len_delta=0, pad_bin=True, extra_chunks=()):
    j = pad(json.dumps(g).encode(), b" ")
    body = struct.pack("<I", len(j) + json_len_delta) + json_type + j
    if bin_bytes is not None:
        bb = pad(bin_bytes, b"\0") if pad_bin else bin_bytes
        body += struct.pack("<I", len(bb) + bin_len_delta) + bin_type + bb
    for chunk_type, data in extra_chunks:
        body += struct.pack("<I", len(data)) + chunk_type + data
    total = 12 + len(body)
    return magic + struct.pack("<II", version, total + length_delta) + body

GLB = {
    "bad_magic.glb": make_glb(glb_base(), buffer_bytes(), magic=b"glTf"),
    "wrong_version.glb": make_glb(glb_base(), buffer_bytes(), version=1),
    "length_larger_than_file.glb": make_glb(glb_base(), buffer_bytes(), length_delta=4096),
    "json_chunk_length_past_end.glb": make_glb(glb_base(), buffer_bytes(), json_len_delta=100000),
    "missing_bin_chunk.glb": make_glb(glb_base(), None),
    "json_chunk_type_wrong.glb": make_glb(glb_base(), buffer_bytes(), json_type=b"JSUN"),
    "truncated_header.glb": make_glb(glb_base(), buffer_bytes())[:8],
    "truncated_in_json.glb": make_glb(glb_base(), buffer_bytes())[:60],
    "bin_chunk_shorter_than_buffer.glb": make_glb(glb_base(), buffer_bytes()[:64]),
    # The container's own rules (glTF 2.0 §4.4).
    "length_smaller_than_file.glb": make_glb(glb_base(), buffer_bytes()) + bytes(8),
    "bin_chunk_past_end.glb": make_glb(glb_base(), buffer_bytes(), bin_len_delta=4096),
    "bin_chunk_length_unaligned.glb": make_glb(glb_base(), buffer_bytes()[:122], pad_bin=False),
    "duplicate_bin_chunk.glb": make_glb(glb_base(), buffer_bytes(), extra_chunks=[(b"BIN\0", bytes(4))]),
    "bin_chunk_not_second.glb": make_glb(glb_base(), None, extra_chunks=[(b"XTRA", bytes(4)), (b"BIN\0", buffer_bytes())]),
    "accessor_count_zero.glb": make_glb((lambda g: (g["accessors"][0].update(count=0), g)[1])(glb_base()), buffer_bytes()),
}

# ------------------------------------------------------------------ scene
def scene_base():
    return {
        "mesh": {"neutral": "neutral.obj", "targets": ["target.obj"]},
        "duration": 2.0,
        "frame_rate": 30,
        "path": "linear",
        "keyframes": [
            {"t": 0.0, "position": [0, 0, 0], "orientation": [0, 0, 0, 1]},
            {"t": 1.0, "position": [1, 0, 0]},
            {"t": 2.0, "position": [2, 0, 0]},
        ],
        "weights": [{"target": 0, "keyframes": [{"t": 0, "w": 0}, {"t": 2, "w": 1}]}],
    }

def s(fn):
    g = scene_base()
    fn(g)
    return g

SCENE = {
    "valid_base.json.txt": s(lambda g: None),
    "unknown_key.json": s(lambda g: g.update(frame_rte=24)),
    "unknown_key_in_keyframe.json": s(lambda g: g["keyframes"][1].update(rotation=[0, 0, 0, 1])),
    "keyframes_not_increasing.json": s(lambda g: g["keyframes"][2].update(t=1.0)),
    "weight_keys_not_increasing.json": s(lambda g: g["weights"][0].update(keyframes=[{"t": 1, "w": 0}, {"t": 0.5, "w": 1}])),
    "orientation_wrong_length.json": s(lambda g: g["keyframes"][0].update(orientation=[0, 0, 1])),
    "orientation_zero.json": s(lambda g: g["keyframes"][0].update(orientation=[0, 0, 0, 0])),
    "position_not_number.json": s(lambda g: g["keyframes"][1].update(position=[1, "0", 0])),
    "position_missing.json": s(lambda g: g["keyframes"][1].pop("position")),
    "bad_ease_name.json": s(lambda g: g.update(ease="bouncy")),
    "ease_list_length_mismatch.json": s(lambda g: g.update(ease=["in", "out", "inout"])),
    "bad_path_name.json": s(lambda g: g.update(path="spline")),
    "loop_last_not_first.json": s(lambda g: (g.update(loop=True), g["weights"][0]["keyframes"][1].update(w=0))),
    "weights_target_out_of_range.json": s(lambda g: g["weights"][0].update(target=3)),
    "weights_target_negative.json": s(lambda g: g["weights"][0].update(target=-1)),
    "weight_out_of_range.json": s(lambda g: g["weights"][0]["keyframes"][1].update(w=5000)),
    "mesh_path_dotdot.json": s(lambda g: g["mesh"].update(neutral="../obj/neutral.obj")),
    "mesh_path_absolute.json": s(lambda g: g["mesh"].update(neutral="/etc/passwd")),
    "target_path_dotdot.json": s(lambda g: g["mesh"].update(targets=["sub/../../obj/neutral.obj"])),
    "negative_duration.json": s(lambda g: g.update(duration=-2.0)),
    "frame_rate_zero.json": s(lambda g: g.update(frame_rate=0)),
    "missing_mesh.json": s(lambda g: g.pop("mesh")),
    "mesh_file_missing.json": s(lambda g: g["mesh"].update(neutral="no_such_mesh.obj")),
    "mesh_file_defective.json": s(lambda g: g["mesh"].update(neutral="defective.obj")),
    "one_keyframe.json": s(lambda g: g.update(keyframes=[{"t": 0, "position": [0, 0, 0]}])),
    "time_units_bad.json": s(lambda g: g.update(time_units="minutes")),
    "squash_strength_out_of_range.json": s(lambda g: g.update(squash_stretch={"strength": 1000})),
}

TEXT_SCENE = {
    "invalid_json.json": '{"mesh": {"neutral": "neutral.obj"}, "keyframes": [\n',
    "trailing_comma.json": '{"mesh": {"neutral": "neutral.obj"}, "weights": [],}\n',
    "duplicate_key.json": '{"mesh": {"neutral": "neutral.obj"}, "loop": true, "loop": false,\n "keyframes": [{"t": 0, "position": [0,0,0]}, {"t": 1, "position": [0,0,0]}]}\n',
    "position_1e999.json": '{"mesh": {"neutral": "neutral.obj"},\n "keyframes": [{"t": 0, "position": [0,0,0]}, {"t": 1, "position": [1e999,0,0]}]}\n',
    "neutral.obj": NEUTRAL,
    "target.obj": TARGET_OK_V + FACES,
    "defective.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n",
}

HUGE_GEN = """#!/usr/bin/env bash
# Writes $1: an OBJ whose second line is just over the loader's 1 MiB line limit.
set -euo pipefail
{ printf 'v 0 0 0\\nv 1 '; head -c 1100000 /dev/zero | tr '\\0' '0'; printf ' 0\\nv 0 1 0\\nf 1 2 3\\n'; } > "$1"
"""

# 100,000 nested arrays in extras: tinygltf's recursive reader would overflow the stack.
DEEP_GLTF_GEN = """#!/usr/bin/env bash
# Writes $1: a valid-JSON .gltf whose extras nest 100,000 arrays deep.
set -euo pipefail
{ printf '{"asset": {"version": "2.0"}, "extras": '; head -c 100000 /dev/zero | tr '\\0' '['
  head -c 100000 /dev/zero | tr '\\0' ']'; printf '}\\n'; } > "$1"
"""

# The same in a GLB's JSON chunk: header and chunk lengths written as little-endian bytes.
DEEP_GLB_GEN = """#!/usr/bin/env bash
# Writes $1: a GLB whose JSON chunk nests 100,000 arrays deep in extras (no BIN chunk).
set -euo pipefail
levels=100000
head='{"asset": {"version": "2.0"}, "extras": '
json_length=$(( ${#head} + 2 * levels + 1 ))
padding=$(( (4 - json_length % 4) % 4 ))
json_length=$(( json_length + padding ))
u32() { printf '\\\\x%02x\\\\x%02x\\\\x%02x\\\\x%02x' $(( $1 & 255 )) $(( ($1 >> 8) & 255 )) \\
    $(( ($1 >> 16) & 255 )) $(( ($1 >> 24) & 255 )); }
{ printf 'glTF'; printf "$(u32 2)"; printf "$(u32 $(( 20 + json_length )))"
  printf "$(u32 $json_length)"; printf 'JSON'; printf '%s' "$head"
  head -c $levels /dev/zero | tr '\\0' '['; head -c $levels /dev/zero | tr '\\0' ']'
  printf '}'; head -c $padding /dev/zero | tr '\\0' ' '; } > "$1"
"""

def main():
    for k, v in OBJ.items(): write("obj/" + k, v)
    write("obj/line_over_1mib.obj.sh", HUGE_GEN)
    write("gltf/deep_extras.gltf.sh", DEEP_GLTF_GEN)
    write("glb/deep_json_chunk.glb.sh", DEEP_GLB_GEN)
    for k, v in GLTF.items(): write("gltf/" + k, json.dumps(v, indent=1) + "\n")
    for k, v in TEXT_GLTF.items(): write("gltf/" + k, v)
    for k, v in BIN_FILES.items(): write("gltf/" + k, v)
    for k, v in GLB.items(): write("glb/" + k, v)
    for k, v in SCENE.items(): write("scene/" + k, json.dumps(v, indent=1) + "\n")
    for k, v in TEXT_SCENE.items(): write("scene/" + k, v)

if __name__ == "__main__":
    main()
