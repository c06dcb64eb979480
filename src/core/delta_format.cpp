#include "core/delta_format.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>

#include "core/messages.h"

namespace morph {

const char* toString(DeltaFormat format) {
    switch (format) {
        case DeltaFormat::F32:
            return "f32";
        case DeltaFormat::F16:
            return "f16";
        case DeltaFormat::Snorm16:
            return "snorm16";
    }
    return "?";
}

std::optional<DeltaFormat> parseDeltaFormat(std::string_view name) {
    for (DeltaFormat format : {DeltaFormat::F32, DeltaFormat::F16, DeltaFormat::Snorm16}) {
        if (name == toString(format)) {
            return format;
        }
    }
    return std::nullopt;
}

uint32_t storedDeltaBytes(DeltaFormat format) {
    return format == DeltaFormat::F32 ? 12 : 8;
}

float snorm16Scale(float maxAbs) {
    if (!(maxAbs > 0.0f)) {
        return 0.0f;
    }
    int exponent = 0;
    // maxAbs / 32767 = m * 2^exponent with m in [0.5, 1): 2^exponent is the smallest power of
    // two at or above it, unless it is a power of two itself (m == 0.5).
    const float mantissa = std::frexp(maxAbs / static_cast<float>(kSnorm16MaxCode), &exponent);
    float scale = std::ldexp(1.0f, mantissa == 0.5f ? exponent - 1 : exponent);
    // maxAbs / 32767 rounded; make sure the largest delta's code really stays in range.
    while (maxAbs > static_cast<float>(kSnorm16MaxCode) * scale) {
        scale *= 2.0f;
    }
    return scale;
}

std::optional<int16_t> int16DeltaCode(float delta, float scale) {
    if (scale == 0.0f || !std::isfinite(scale)) {
        return delta == 0.0f && !std::signbit(delta) ? std::optional<int16_t>(0) : std::nullopt;
    }
    // delta / scale is within an ulp or two of the code (both roundings are relative 2^-24), far
    // closer than the 0.5 to its neighbours, so rounding recovers it; the check below decides.
    const float quotient = std::nearbyint(delta / scale);
    if (!(quotient >= -32768.0f && quotient <= 32767.0f)) {
        return std::nullopt;
    }
    const auto code = static_cast<int16_t>(quotient);
    const float decoded = decodeInt16Delta(code, scale);
    if (std::memcmp(&decoded, &delta, sizeof(float)) != 0) {
        return std::nullopt;
    }
    return code;
}

namespace {

float decodedF16(float value) {
    return glm::unpackHalf1x16(glm::packHalf1x16(value));
}

float decodedSnorm16(float value, float scale) {
    if (scale == 0.0f) {
        return 0.0f;
    }
    const float code = std::nearbyint(value / scale);  // exact division: scale is 2^e
    constexpr float kMax = static_cast<float>(kSnorm16MaxCode);
    // + 0.0f: a small negative delta rounds to code -0, which the int16 store keeps as 0; the
    // GPU decodes +0, so the CPU must blend +0 too.
    return decodeInt16Delta(static_cast<int>(std::fmax(-kMax, std::fmin(kMax, code))), scale) +
           0.0f;
}

glm::vec3 componentMaxAbs(const glm::vec3& a, const glm::vec3& b) {
    return glm::vec3(std::fmax(a.x, std::fabs(b.x)), std::fmax(a.y, std::fabs(b.y)),
                     std::fmax(a.z, std::fabs(b.z)));
}

}  // namespace

bool quantizeDeltas(MorphMesh& mesh, DeltaFormat format, std::string* error) {
    constexpr float kMaxHalf = 65504.0f;
    for (const MorphTarget& target : mesh.targets) {
        for (size_t v = 0; v < target.deltas.size(); ++v) {
            const VertexDelta& d = target.deltas[v];
            for (int c = 0; c < 3; ++c) {
                const float values[2] = {d.position[c], d.normal[c]};
                for (float value : values) {
                    if (!std::isfinite(value)) {
                        return fail(error, "target " + target.name + ", vertex " +
                                               std::to_string(target.vertexOf(v)) +
                                               ": a delta is not finite");
                    }
                    if (format == DeltaFormat::F16 && std::fabs(value) > kMaxHalf) {
                        return fail(error, "target " + target.name + ", vertex " +
                                               std::to_string(target.vertexOf(v)) + ": delta " +
                                               formatNumber(value) +
                                               " is beyond the f16 range (65504)");
                    }
                }
            }
        }
    }
    if (format == DeltaFormat::Snorm16 && mesh.deltaFormat == DeltaFormat::Snorm16) {
        return true;
    }
    mesh.deltaFormat = format;
    for (MorphTarget& target : mesh.targets) {
        target.positionScale = 0.0f;
        target.normalScale = 0.0f;
        if (format == DeltaFormat::F32) {
            continue;
        }
        if (format == DeltaFormat::F16) {
            for (VertexDelta& d : target.deltas) {
                for (int c = 0; c < 3; ++c) {
                    d.position[c] = decodedF16(d.position[c]);
                    d.normal[c] = decodedF16(d.normal[c]);
                }
            }
            continue;
        }
        glm::vec3 maxPosition(0.0f);
        glm::vec3 maxNormal(0.0f);
        for (const VertexDelta& d : target.deltas) {
            maxPosition = componentMaxAbs(maxPosition, d.position);
            maxNormal = componentMaxAbs(maxNormal, d.normal);
        }
        target.positionScale =
            snorm16Scale(std::fmax(maxPosition.x, std::fmax(maxPosition.y, maxPosition.z)));
        target.normalScale =
            snorm16Scale(std::fmax(maxNormal.x, std::fmax(maxNormal.y, maxNormal.z)));
        for (VertexDelta& d : target.deltas) {
            for (int c = 0; c < 3; ++c) {
                d.position[c] = decodedSnorm16(d.position[c], target.positionScale);
                d.normal[c] = decodedSnorm16(d.normal[c], target.normalScale);
            }
        }
    }
    return true;
}

float maxPositionDeltaError(const MorphMesh& original, const MorphMesh& quantized) {
    float worst = 0.0f;
    const size_t targets = std::min(original.targets.size(), quantized.targets.size());
    for (size_t k = 0; k < targets; ++k) {
        // Vertex by vertex, so a target held sparse on one side and dense on the other compares.
        const MorphTarget& a = original.targets[k];
        const MorphTarget& b = quantized.targets[k];
        const uint32_t vertices = std::min(original.vertexCount(), quantized.vertexCount());
        if (!a.sparse && !b.sparse) {
            for (size_t v = 0; v < std::min(a.deltas.size(), b.deltas.size()); ++v) {
                worst = std::fmax(worst, glm::length(a.deltas[v].position - b.deltas[v].position));
            }
            continue;
        }
        for (const MorphTarget* listed : {&a, &b}) {
            for (size_t e = 0; e < listed->deltas.size(); ++e) {
                const uint32_t v = listed->vertexOf(e);
                if (v < vertices) {
                    worst = std::fmax(worst,
                                      glm::length(a.deltaAt(v).position - b.deltaAt(v).position));
                }
            }
        }
    }
    return worst;
}

}  // namespace morph
