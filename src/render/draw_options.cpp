#include "render/draw_options.h"

namespace morph::render {

const char* toString(MorphPath path) {
    switch (path) {
        case MorphPath::Vertex:
            return "vertex";
        case MorphPath::Compute:
            return "compute";
        case MorphPath::Cpu:
            return "cpu";
    }
    return "?";
}

std::optional<MorphPath> parseMorphPath(std::string_view name) {
    for (MorphPath path : kMorphPaths) {
        if (name == toString(path)) {
            return path;
        }
    }
    return std::nullopt;
}

const char* toString(Shading shading) {
    switch (shading) {
        case Shading::Lit:
            return "lit";
        case Shading::Normals:
            return "normals";
        case Shading::Wireframe:
            return "wireframe";
        case Shading::Uv:
            return "uv";
        case Shading::Weights:
            return "weights";
    }
    return "?";
}

std::optional<Shading> parseShading(std::string_view name) {
    for (Shading shading : kShadings) {
        if (name == toString(shading)) {
            return shading;
        }
    }
    return std::nullopt;
}

}  // namespace morph::render
