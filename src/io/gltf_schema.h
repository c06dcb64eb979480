// The glTF 2.0 JSON schema's integer properties that vkmorph reads (indices, offsets, lengths,
// counts, strides, enums), checked on the text before tinygltf: tinygltf keeps a property's
// default when the value is negative or fractional (a byteOffset of -4 reads as 0, a bufferView
// of -3 as "no buffer view", which means zeros), so a file the schema forbids would load as a
// different file. One SAX pass of nlohmann's iterative parser; run it after findJsonTooDeep,
// which bounds its stack.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace morph::io {

// The first violation in document order as "<location>: <CODE>: <problem>", e.g.
// "accessors[3].byteOffset: VALUE_NOT_IN_RANGE: -4 is negative", with the Khronos
// glTF-Validator's codes INVALID_INDEX (an index below 0 or above 2^31 - 1), VALUE_NOT_IN_RANGE
// (an offset below 0, a count or length below 1, a byteStride outside [4, 252]),
// VALUE_MULTIPLE_OF (a byteStride not a multiple of 4) and TYPE_MISMATCH (not an integer).
// nullopt when there is none; syntax errors are left to the JSON parser that follows.
std::optional<std::string> findGltfSchemaProblem(std::string_view json);

}  // namespace morph::io
