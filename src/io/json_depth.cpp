#include "io/json_depth.h"

#include "io/messages.h"

#include <cstdint>
#include <iterator>
#include <vector>

#include <nlohmann/json.hpp>

namespace morph::io {
namespace {

using Json = nlohmann::json;

constexpr size_t kMaxLocationShown = 160;

// A character iterator that tells how far the parser has read, so that a container's start can
// be given as a byte offset: nlohmann's lexer reads one character per increment and calls
// start_array / start_object right after consuming the '[' or '{'.
class CountingIterator {
public:
    using iterator_category = std::input_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = const char&;

    CountingIterator() = default;
    CountingIterator(const char* position, const char** furthest)
        : mPosition(position), mFurthest(furthest) {}

    reference operator*() const { return *mPosition; }
    CountingIterator& operator++() {
        ++mPosition;
        if (mFurthest != nullptr && mPosition > *mFurthest) {
            *mFurthest = mPosition;
        }
        return *this;
    }
    CountingIterator operator++(int) {
        CountingIterator before = *this;
        ++*this;
        return before;
    }
    bool operator==(const CountingIterator& other) const { return mPosition == other.mPosition; }
    bool operator!=(const CountingIterator& other) const { return mPosition != other.mPosition; }

private:
    const char* mPosition = nullptr;
    const char** mFurthest = nullptr;
};

// Counts open containers and stops at the first one too many. Every frame remembers where its
// next child goes (array index or object key); the path is spelled out only on failure.
class DepthScanner final : public Json::json_sax_t {
public:
    DepthScanner(size_t maxDepth, const char* begin, const char** furthest)
        : mMaxDepth(maxDepth), mBegin(begin), mFurthest(furthest) {}

    std::optional<JsonTooDeep> tooDeep;

    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool string(string_t&) override { return value(); }
    bool binary(binary_t&) override { return value(); }
    bool start_object(std::size_t) override { return open(false); }
    bool start_array(std::size_t) override { return open(true); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }
    bool key(string_t& name) override {
        mStack.back().key = std::move(name);
        return true;
    }
    bool parse_error(std::size_t, const std::string&, const Json::exception&) override {
        return false;  // the caller's parser reports it
    }

private:
    struct Frame {
        bool isArray = false;
        size_t nextIndex = 0;  // arrays: the index of the next element
        std::string key;       // objects: the key of the next value
    };

    // The label of the value that starts now in the innermost container; arrays count it.
    void startValue() {
        if (!mStack.empty() && mStack.back().isArray) {
            ++mStack.back().nextIndex;
        }
    }

    bool value() {
        startValue();
        return true;
    }

    bool open(bool isArray) {
        if (mStack.size() >= mMaxDepth) {
            fail();
            return false;
        }
        startValue();
        mStack.push_back(Frame{isArray, 0, {}});
        return true;
    }

    bool close() {
        mStack.pop_back();
        return true;
    }

    void fail() {
        std::string location;
        for (const Frame& frame : mStack) {
            if (frame.isArray) {
                // nextIndex has not been counted for the failing container yet, but has for
                // every open one.
                const bool innermost = &frame == &mStack.back();
                location +=
                    "[" + std::to_string(innermost ? frame.nextIndex : frame.nextIndex - 1) + "]";
            } else {
                location += (location.empty() ? "" : ".") + sanitize(frame.key, kMaxQuoted);
            }
            if (location.size() > kMaxLocationShown) {
                location.resize(kMaxLocationShown);
                location += "...";
                break;
            }
        }
        JsonTooDeep result;
        result.location = std::move(location);
        const auto read = static_cast<size_t>(*mFurthest - mBegin);
        result.byteOffset = read > 0 ? read - 1 : 0;
        tooDeep = std::move(result);
    }

    size_t mMaxDepth;
    const char* mBegin;
    const char** mFurthest;
    std::vector<Frame> mStack;
};

}  // namespace

std::optional<JsonTooDeep> findJsonTooDeep(std::string_view text, size_t maxDepth) {
    const char* begin = text.data();
    const char* furthest = begin;
    DepthScanner scanner(maxDepth, begin, &furthest);
    try {
        Json::sax_parse(CountingIterator(begin, &furthest),
                        CountingIterator(begin + text.size(), &furthest), &scanner);
    } catch (const Json::exception&) {
        // A syntax error the scan does not judge; what it found before stands.
    }
    return scanner.tooDeep;
}

}  // namespace morph::io
