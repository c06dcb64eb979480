// KHR_mesh_quantization targets (glTF 2.0 §3.7.2.2, §3.11; the extension allows BYTE and SHORT
// target deltas, normalized or not): kept as their integer codes and their accessor's scale, so
// the GPU stores 16 bits per component (DeltaFormat::Snorm16) instead of a float.
#include <cmath>

#include "core/delta_format.h"
#include "io/gltf/meshes.h"

namespace morph::io::gltf {
namespace {

// How an accessor's components decode: f = max(c / maxCode, -1) when normalized (signed; the
// unsigned c / maxCode never reaches -1), f = c otherwise. maxCode 0: not an int16 code.
struct IntegerDecode {
    double maxCode = 0.0;
    bool normalized = false;
};

IntegerDecode integerDecodeOf(const tinygltf::Accessor& accessor) {
    IntegerDecode decode;
    decode.normalized = accessor.normalized;
    switch (accessor.componentType) {
        case kByte:
            decode.maxCode = 127.0;
            break;
        case kShort:
            decode.maxCode = 32767.0;
            break;
        case kUnsignedByte:  // codes 0..255 fit an int16 too
            decode.maxCode = 255.0;
            break;
        default:
            break;  // FLOAT; UNSIGNED_SHORT's 65535 does not fit an int16
    }
    return decode;
}

// The scale the store multiplies the codes by: the accessor's 1 / maxCode rounded to float once
// (decodeInt16Delta then rounds float(code) * scale, within half an ulp of code / maxCode), or 1.
float scaleOf(const IntegerDecode& decode) {
    return decode.normalized ? static_cast<float>(1.0 / decode.maxCode) : 1.0f;
}

// The code of a value the accessor reader decoded: exact, as that value is code / maxCode
// rounded once (or the code itself). A normalized -32768 or -128 decoded to -1, whose code is
// -maxCode: the clamp of max(c / maxCode, -1) is kept.
int codeOf(float value, const IntegerDecode& decode) {
    return static_cast<int>(std::nearbyint(decode.normalized ? value * decode.maxCode : value));
}

}  // namespace

void keepQuantizedTargets(const Context& ctx, const tinygltf::Primitive& primitive,
                          AssetPrimitive* out) {
    MorphMesh& mesh = out->mesh;
    if (mesh.targets.empty()) {
        return;
    }
    // One format for the whole mesh: every stored POSITION and NORMAL delta must be integer.
    struct Stored {
        IntegerDecode position;
        IntegerDecode normal;
    };
    std::vector<Stored> decodes(mesh.targets.size());
    for (size_t k = 0; k < mesh.targets.size(); ++k) {
        for (const std::string& semantic : out->movedAttributes[k]) {
            if (semantic != "POSITION" && semantic != "NORMAL") {
                continue;
            }
            const int index = primitive.targets[k].at(semantic);
            const IntegerDecode decode =
                integerDecodeOf(ctx.model.accessors[static_cast<size_t>(index)]);
            if (decode.maxCode == 0.0) {
                return;
            }
            (semantic == "POSITION" ? decodes[k].position : decodes[k].normal) = decode;
        }
    }
    for (size_t k = 0; k < mesh.targets.size(); ++k) {
        MorphTarget& target = mesh.targets[k];
        const Stored& stored = decodes[k];
        target.positionScale = stored.position.maxCode != 0.0 ? scaleOf(stored.position) : 0.0f;
        target.normalScale = stored.normal.maxCode != 0.0 ? scaleOf(stored.normal) : 0.0f;
        for (VertexDelta& d : target.deltas) {
            for (int c = 0; c < 3; ++c) {
                if (target.positionScale != 0.0f) {
                    d.position[c] = decodeInt16Delta(codeOf(d.position[c], stored.position),
                                                     target.positionScale);
                }
                if (target.normalScale != 0.0f) {
                    d.normal[c] =
                        decodeInt16Delta(codeOf(d.normal[c], stored.normal), target.normalScale);
                }
            }
        }
    }
    mesh.deltaFormat = DeltaFormat::Snorm16;
}

}  // namespace morph::io::gltf
