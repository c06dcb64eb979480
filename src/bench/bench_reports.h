// The reports of `vkmorph bench`: the table on standard output, and the --json, --csv and --plot
// files, all from the same results (bench/bench_record.h).
#pragma once

#include <string>

#include "bench/bench_record.h"
#include "core/image.h"

namespace morph::bench {

// The whole run: the machine, the method, the definitions of every number, the input (bench
// FILE), every record, what was skipped and what quantization cost.
std::string jsonText(const BenchResults& results);

// device and driver first on every row, so each row stands alone when files are concatenated;
// then the record's fields (recordFields) in order; a missing value is an empty field.
std::string csvText(const BenchResults& results);

// The table a person reads, with the quantization notes and the skipped configurations.
void printTable(const BenchResults& results);

// median_ms against N on log-log axes: one panel per (K, active, density), one line per path
// (and format, for the GPU paths run in several).
Image plotImage(const BenchResults& results);

}  // namespace morph::bench
