// The host's sustainable memory bandwidth, measured the way STREAM's triad does, so `vkmorph
// bench` can say how close each path comes to what the memory can deliver.
#pragma once

#include <cstdint>

namespace morph::bench {

struct TriadResult {
    double gigabytesPerSecond = 0.0;  // best pass: 3 arrays x bytes / time, in 1e9 B/s
    uint64_t arrayBytes = 0;          // bytes per array
    uint32_t threads = 0;
};

// a[i] = b[i] + s * c[i] over three arrays of doubles, split across every hardware thread (each
// thread first touches its own part, so the pages sit near it), best of `passes` passes.
// `arrayBytes` should be far beyond the last-level cache: 256 MiB is STREAM's scale today.
TriadResult measureTriadBandwidth(uint64_t arrayBytes, uint32_t passes);

// 256 MiB per array, or less where the host has less than 4 x 3 arrays of memory available
// (never below 16 MiB), so the measurement itself cannot push the machine into swap.
// VKMORPH_BENCH_TRIAD_MIB sets it instead, for the tests, which run bench many times and
// compare no speeds.
uint64_t defaultTriadArrayBytes();

// The host memory available now (/proc/meminfo's MemAvailable, else sysconf's free pages), or 0
// where it cannot be told.
uint64_t availableHostMemoryBytes();

}  // namespace morph::bench
