// A JSON document reader for vkmorph's own formats (scenes): it parses after the shared nesting
// bound (io/json_depth.h), rejects duplicate keys, and names the JSON location of every problem
// ("keyframes[2].position[0]: not a finite number"). JsonReader adds typed reads that check the
// type and the range and report in the same one-line form. Internal to the io library.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "io/messages.h"

namespace morph::io::json {

using Json = nlohmann::json;

// Parses `text` into a document. On failure returns nullopt and sets *error to
// "<location>: <problem>" (a duplicate key, a number that overflows a double, nesting deeper
// than maxDepth) or "not valid JSON: <parser message>"; the caller adds the file name.
std::optional<Json> parseDocument(std::string_view text, size_t maxDepth, std::string* error);

// Locations are paths from the root: member("keyframes[2]", "t") is "keyframes[2].t",
// element("weights", 3) is "weights[3]"; the root is "" and shown as "top level".
std::string member(const std::string& location, std::string_view key);
std::string element(const std::string& location, size_t index);
std::string shown(const std::string& location);

// What a value is, for "expected ..., got ..." messages: "the string 'x'", "an array of 3
// elements", "0.5". Quoting, counts and numbers come from io/messages.h.
std::string describe(const Json& value);
// nlohmann's exception text without its "[json.exception...] " tag, on one short line.
std::string jsonMessage(const char* what);

// The member `key` of an object, or null.
const Json* find(const Json& object, const char* key);

// Typed reads with one-line errors "<file>: <location>: <problem>" in *error. Every read
// returns false on a problem, so a parser chains them with &&.
class JsonReader {
public:
    JsonReader(std::string fileName, std::string* error)
        : mFileName(std::move(fileName)), mError(error) {}

    // "<file>: <message>", and "<file>: <location>: <problem>".
    bool fileFail(const std::string& message);
    bool fail(const std::string& location, const std::string& problem);
    // Every key of `object` is one of `known`; an unknown one is named with the known list.
    bool checkKeys(const Json& object, const std::string& location,
                   std::initializer_list<const char*> known);
    bool expectObject(const Json& value, const std::string& location, const char* shape);
    bool require(const Json& object, const char* key, const std::string& location,
                 const Json** out);
    bool readBool(const Json& value, const std::string& location, bool* out);
    bool readString(const Json& value, const std::string& location, std::string* out);
    // A finite number in [lo, hi]; readPositive: in (0, hi]; readNumbers: exactly `count`
    // numbers, each within +-limit, described by `shape` ("[x, y, z]") in the message.
    bool readNumber(const Json& value, const std::string& location, double lo, double hi,
                    double* out);
    bool readPositive(const Json& value, const std::string& location, double hi, double* out);
    bool readNumbers(const Json& value, const std::string& location, size_t count,
                     const char* shape, double limit, double* out);

private:
    std::string mFileName;
    std::string* mError;
};

}  // namespace morph::io::json
