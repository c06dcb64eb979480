// The nesting bound for every JSON document vkmorph reads (scenes, glTF), checked before any
// recursive reader sees the text: tinygltf turns the document into its own value tree with one
// call per level (ParseJsonAsValue), so 100,000 nested arrays in `extras` would overflow the
// stack. The check itself is nlohmann's SAX parser, which keeps its state in a std::vector, not
// on the call stack, and it stops at the first level too many, so its memory is bounded too.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace morph::io {

struct JsonTooDeep {
    // Where the container that opens one level too many starts, as a path from the root:
    // "meshes[0].extras[0][0]" (keys cut to 40 characters, control characters as '?'); "" is
    // the root. Paths longer than 160 characters keep their head and end in "...".
    std::string location;
    size_t byteOffset = 0;  // of that container's '[' or '{' in the text
};

// The first container nested deeper than `maxDepth` levels (the root object or array is level
// 1), or nullopt when there is none. Malformed JSON yields nullopt as far as the scan got: the
// caller's own parser reports the syntax error, in its own words.
std::optional<JsonTooDeep> findJsonTooDeep(std::string_view text, size_t maxDepth);

}  // namespace morph::io
