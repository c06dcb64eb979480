#include "bench/stream_bandwidth.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace morph::bench {

namespace {

constexpr uint64_t kMiB = uint64_t{1} << 20;

template <typename Body>
void onEveryThread(uint32_t threads, Body body) {
    std::vector<std::thread> workers;
    workers.reserve(threads);
    for (uint32_t t = 0; t < threads; ++t) {
        workers.emplace_back(body, t);
    }
    for (std::thread& worker : workers) {
        worker.join();
    }
}

}  // namespace

TriadResult measureTriadBandwidth(uint64_t arrayBytes, uint32_t passes) {
    TriadResult result;
    result.threads = std::max(1u, std::thread::hardware_concurrency());
    const size_t count = static_cast<size_t>(arrayBytes / sizeof(double));
    result.arrayBytes = count * sizeof(double);
    // Uninitialized on purpose: the threads' first touch places the pages.
    const std::unique_ptr<double[]> a(new double[count]);
    const std::unique_ptr<double[]> b(new double[count]);
    const std::unique_ptr<double[]> c(new double[count]);
    const uint32_t threads = result.threads;
    const auto range = [&](uint32_t t) {
        return std::pair<size_t, size_t>{count * t / threads, count * (t + 1) / threads};
    };
    onEveryThread(threads, [&](uint32_t t) {
        const auto [begin, end] = range(t);
        for (size_t i = begin; i < end; ++i) {
            a[i] = 0.0;
            b[i] = 1.0;
            c[i] = 2.0;
        }
    });
    const double scalar = 3.0;
    double best = 0.0;
    for (uint32_t pass = 0; pass < passes; ++pass) {
        const auto start = std::chrono::steady_clock::now();
        onEveryThread(threads, [&](uint32_t t) {
            const auto [begin, end] = range(t);
            double* __restrict out = a.get();
            const double* __restrict left = b.get();
            const double* __restrict right = c.get();
            for (size_t i = begin; i < end; ++i) {
                out[i] = left[i] + scalar * right[i];
            }
        });
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (seconds > 0.0) {
            best = std::max(best, 3.0 * static_cast<double>(result.arrayBytes) / seconds / 1e9);
        }
    }
    // Read the result, so the compiler cannot drop the passes as dead stores.
    volatile double sink = a[count / 2];
    (void)sink;
    result.gigabytesPerSecond = best;
    return result;
}

uint64_t defaultTriadArrayBytes() {
    if (const char* text = std::getenv("VKMORPH_BENCH_TRIAD_MIB")) {
        const long mib = std::strtol(text, nullptr, 10);
        if (mib > 0) {
            return static_cast<uint64_t>(mib) * kMiB;
        }
    }
    uint64_t bytes = 256 * kMiB;
    if (const uint64_t available = availableHostMemoryBytes(); available > 0) {
        bytes = std::min(bytes, available / 12);
    }
    return std::max(bytes, 16 * kMiB);
}

uint64_t availableHostMemoryBytes() {
    // MemAvailable counts the page cache the kernel would give back (a file just read or
    // written, a build's objects), which the free pages of sysconf leave out: on a machine that
    // has read a few GB of files they can differ by half the memory.
    std::ifstream meminfo("/proc/meminfo");
    std::string key;
    uint64_t kib = 0;
    std::string unit;
    while (meminfo >> key >> kib >> unit) {
        if (key == "MemAvailable:") {
            return kib * 1024;
        }
    }
    const long pages = sysconf(_SC_AVPHYS_PAGES);
    const long pageSize = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || pageSize <= 0) {
        return 0;
    }
    return static_cast<uint64_t>(pages) * static_cast<uint64_t>(pageSize);
}

}  // namespace morph::bench
