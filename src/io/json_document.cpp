#include "io/json_document.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <system_error>
#include <utility>
#include <vector>

#include "io/json_depth.h"

namespace morph::io::json {

namespace {

constexpr size_t kMaxJsonMessage = 200;

// Builds the document like nlohmann's own parser, and also knows where it is: so an error names
// the JSON location (an overflowing number is reported at keyframes[2].position[0], not just
// "number overflow") and a duplicate key is an error instead of silently replacing the first.
// Nesting is bounded before it runs (findJsonTooDeep).
class DocumentBuilder final : public Json::json_sax_t {
public:
    Json root;
    std::string error;  // "<location>: <problem>" or "not valid JSON: ..."

    bool null() override { return place(Json(nullptr)); }
    bool boolean(bool value) override { return place(Json(value)); }
    bool number_integer(number_integer_t value) override { return place(Json(value)); }
    bool number_unsigned(number_unsigned_t value) override { return place(Json(value)); }
    bool number_float(number_float_t value, const string_t& /*text*/) override {
        return place(Json(value));
    }
    bool string(string_t& value) override { return place(Json(std::move(value))); }
    bool binary(binary_t& value) override { return place(Json::binary(std::move(value))); }

    bool start_object(std::size_t /*elements*/) override { return open(Json::object()); }
    bool start_array(std::size_t /*elements*/) override { return open(Json::array()); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }

    bool key(string_t& name) override {
        Frame& frame = mStack.back();
        if (!frame.keys.insert(name).second) {
            return fail(shown(frame.path), "duplicate key " + quote(name));
        }
        frame.key = std::move(name);
        return true;
    }

    bool parse_error(std::size_t /*position*/, const std::string& lastToken,
                     const Json::exception& ex) override {
        // 406: a number too large for a double (1e999). JSON has no inf or NaN, and nlohmann
        // rejects the overflow rather than storing inf.
        if (ex.id == 406) {
            return fail(shown(nextPath()),
                        "not a finite number: " + quote(lastToken) + " overflows a double");
        }
        error = "not valid JSON: " + jsonMessage(ex.what());
        return false;
    }

private:
    struct Frame {
        Json* value;
        std::string path;
        size_t count = 0;            // elements so far (arrays)
        std::string key;             // the key of the next value (objects)
        std::set<std::string> keys;  // every key so far (objects)
    };

    bool fail(const std::string& location, const std::string& problem) {
        error = location + ": " + problem;
        return false;
    }

    std::string nextPath() const {
        if (mStack.empty()) {
            return "";
        }
        const Frame& frame = mStack.back();
        if (frame.value->is_array()) {
            return element(frame.path, frame.count);
        }
        // Keys are the user's text; keep them printable in a path.
        return member(frame.path, sanitize(frame.key, kMaxQuoted));
    }

    Json* insert(Json value) {
        if (mStack.empty()) {
            root = std::move(value);
            return &root;
        }
        Frame& frame = mStack.back();
        if (frame.value->is_array()) {
            frame.value->push_back(std::move(value));
            ++frame.count;
            // Stays valid: the array grows again only after this child is closed.
            return &frame.value->back();
        }
        Json& slot = (*frame.value)[frame.key];
        slot = std::move(value);
        return &slot;
    }

    bool place(Json value) {
        insert(std::move(value));
        return true;
    }

    bool open(Json container) {
        std::string path = nextPath();
        Json* value = insert(std::move(container));
        mStack.push_back(Frame{value, std::move(path), 0, {}, {}});
        return true;
    }

    bool close() {
        mStack.pop_back();
        return true;
    }

    std::vector<Frame> mStack;
};

}  // namespace

std::string member(const std::string& location, std::string_view key) {
    return location.empty() ? std::string(key) : location + "." + std::string(key);
}

std::string element(const std::string& location, size_t index) {
    return location + "[" + std::to_string(index) + "]";
}

// The root has the empty path; messages call it "top level".
std::string shown(const std::string& location) {
    return location.empty() ? "top level" : location;
}

// What a value is, for "expected ..., got ..." messages: scalars show themselves.
std::string describe(const Json& value) {
    if (value.is_number_float()) {
        return formatNumber(value.get<double>());
    }
    if (value.is_number_integer() || value.is_boolean() || value.is_null()) {
        return value.dump();
    }
    if (value.is_string()) {
        return "the string " + quote(value.get_ref<const std::string&>());
    }
    if (value.is_array()) {
        return "an array of " + plural(value.size(), "element", "elements");
    }
    return std::string("an ") + value.type_name();  // object (binary never comes from JSON)
}

// nlohmann's own message without its "[json.exception.parse_error.101] " tag, on one line and
// short enough to read (an unterminated string would otherwise repeat the rest of the file).
std::string jsonMessage(const char* what) {
    std::string_view text(what);
    if (!text.empty() && text.front() == '[') {
        const size_t end = text.find("] ");
        if (end != std::string_view::npos) {
            text.remove_prefix(end + 2);
        }
    }
    return sanitize(text, kMaxJsonMessage);
}

const Json* find(const Json& object, const char* key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

std::optional<Json> parseDocument(std::string_view text, size_t maxDepth, std::string* error) {
    // The depth first, by the check every JSON reader shares, so that the builder's stack and
    // the document it builds stay small.
    if (const std::optional<JsonTooDeep> deep = findJsonTooDeep(text, maxDepth)) {
        *error = shown(deep->location) + ": nested more than " + std::to_string(maxDepth) +
                 " levels deep";
        return std::nullopt;
    }
    DocumentBuilder builder;
    bool parsed = false;
    try {
        parsed = Json::sax_parse(text.data(), text.data() + text.size(), &builder);
    } catch (const Json::exception& ex) {
        builder.error = "not valid JSON: " + jsonMessage(ex.what());
    }
    if (!parsed) {
        *error = builder.error.empty() ? "not valid JSON" : builder.error;
        return std::nullopt;
    }
    return std::move(builder.root);
}

bool JsonReader::fileFail(const std::string& message) {
    if (mError != nullptr) {
        *mError = mFileName + ": " + message;
    }
    return false;
}

bool JsonReader::fail(const std::string& location, const std::string& problem) {
    return fileFail(shown(location) + ": " + problem);
}

bool JsonReader::checkKeys(const Json& object, const std::string& location,
                           std::initializer_list<const char*> known) {
    for (const auto& item : object.items()) {
        const std::string& name = item.key();
        const bool isKnown =
            std::any_of(known.begin(), known.end(), [&](const char* k) { return name == k; });
        if (!isKnown) {
            std::string list;
            for (const char* k : known) {
                list += (list.empty() ? "" : ", ") + std::string(k);
            }
            return fail(location, "unknown key " + quote(name) + " (known keys: " + list + ")");
        }
    }
    return true;
}

bool JsonReader::expectObject(const Json& value, const std::string& location, const char* shape) {
    if (!value.is_object()) {
        return fail(location,
                    std::string("expected an object ") + shape + ", got " + describe(value));
    }
    return true;
}

bool JsonReader::require(const Json& object, const char* key, const std::string& location,
                         const Json** out) {
    *out = find(object, key);
    if (*out == nullptr) {
        return fail(location, std::string("missing key '") + key + "'");
    }
    return true;
}

bool JsonReader::readBool(const Json& value, const std::string& location, bool* out) {
    if (!value.is_boolean()) {
        return fail(location, "expected true or false, got " + describe(value));
    }
    *out = value.get<bool>();
    return true;
}

bool JsonReader::readString(const Json& value, const std::string& location, std::string* out) {
    if (!value.is_string()) {
        return fail(location, "expected a string, got " + describe(value));
    }
    *out = value.get<std::string>();
    return true;
}

// A finite number in [lo, hi].
bool JsonReader::readNumber(const Json& value, const std::string& location, double lo, double hi,
                            double* out) {
    if (!value.is_number()) {
        return fail(location, "expected a number, got " + describe(value));
    }
    const double number = value.get<double>();
    if (!std::isfinite(number)) {
        return fail(location, "expected a finite number, got " + formatNumber(number));
    }
    if (number < lo || number > hi) {
        return fail(location, formatNumber(number) + " is out of range [" + formatNumber(lo) +
                                  ", " + formatNumber(hi) + "]");
    }
    *out = number;
    return true;
}

// A finite number in (0, hi].
bool JsonReader::readPositive(const Json& value, const std::string& location, double hi,
                              double* out) {
    double number = 0.0;
    const double largest = std::numeric_limits<double>::max();
    if (!readNumber(value, location, -largest, largest, &number)) {
        return false;
    }
    if (!(number > 0.0) || number > hi) {
        return fail(location, formatNumber(number) +
                                  " is out of range: it must be > 0 and <= " + formatNumber(hi));
    }
    *out = number;
    return true;
}

bool JsonReader::readNumbers(const Json& value, const std::string& location, size_t count,
                             const char* shape, double limit, double* out) {
    const bool allNumbers =
        value.is_array() && value.size() == count &&
        std::all_of(value.begin(), value.end(), [](const Json& v) { return v.is_number(); });
    if (!allNumbers) {
        return fail(location, "expected " + std::to_string(count) + " numbers " + shape + ", got " +
                                  describe(value));
    }
    for (size_t i = 0; i < count; ++i) {
        if (!readNumber(value[i], element(location, i), -limit, limit, &out[i])) {
            return false;
        }
    }
    return true;
}

}  // namespace morph::io::json
