#include "vk/fault_injection.h"

#include <atomic>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string_view>

namespace morph::vk::fault {
namespace {

struct Config {
    std::optional<uint64_t> allocFailAfter;
    std::optional<uint64_t> deviceLostAfter;
    bool noVertexStores = false;
    bool leakBuffer = false;
};

std::optional<uint64_t> parseCount(std::string_view text) {
    uint64_t value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
        return std::nullopt;
    }
    return value;
}

Config parseConfig() {
    Config config;
    const char* env = std::getenv("VKMORPH_FAULT");
    std::string_view rest = env ? env : "";
    while (!rest.empty()) {
        const size_t comma = rest.find(',');
        const std::string_view item = rest.substr(0, comma);
        rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
        constexpr std::string_view kAlloc = "alloc-fail-after=";
        constexpr std::string_view kLost = "device-lost-after=";
        std::optional<uint64_t>* target = nullptr;
        std::string_view value;
        if (item.substr(0, kAlloc.size()) == kAlloc) {
            target = &config.allocFailAfter;
            value = item.substr(kAlloc.size());
        } else if (item.substr(0, kLost.size()) == kLost) {
            target = &config.deviceLostAfter;
            value = item.substr(kLost.size());
        } else if (item == "no-vertex-stores") {
            config.noVertexStores = true;
            continue;
        } else if (item == "leak-buffer") {
            config.leakBuffer = true;
            continue;
        }
        if (target) {
            *target = parseCount(value);
        }
        // A misspelt fault would silently test nothing, so say so (tests set it on purpose).
        if (!target || !*target) {
            std::fprintf(stderr, "vkmorph: warning: VKMORPH_FAULT: ignoring '%.*s'\n",
                         static_cast<int>(item.size()), item.data());
        }
    }
    return config;
}

// Read once: the counters below only make sense against one fixed configuration.
const Config& config() {
    static const Config instance = parseConfig();
    return instance;
}

// True on the (limit + 1)-th call and every call after it: once the device has run out of
// memory or been lost, retrying must not quietly succeed.
bool countAndCheck(const std::optional<uint64_t>& limit, std::atomic<uint64_t>& calls) {
    if (!limit) {
        return false;
    }
    return calls.fetch_add(1) >= *limit;
}

std::atomic<uint64_t> gAllocations{0};
std::atomic<uint64_t> gWaits{0};

}  // namespace

bool failNextAllocation() {
    return countAndCheck(config().allocFailAfter, gAllocations);
}

bool loseDeviceOnNextWait() {
    return countAndCheck(config().deviceLostAfter, gWaits);
}

bool hideVertexPipelineStores() {
    return config().noVertexStores;
}

bool leakOneBuffer() {
    return config().leakBuffer;
}

}  // namespace morph::vk::fault
