#include "core/material.h"

namespace morph {

const char* toString(AlphaMode mode) {
    switch (mode) {
        case AlphaMode::Opaque:
            return "OPAQUE";
        case AlphaMode::Mask:
            return "MASK";
        case AlphaMode::Blend:
            return "BLEND";
    }
    return "OPAQUE";
}

}  // namespace morph
