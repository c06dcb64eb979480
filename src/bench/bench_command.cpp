#include "bench/bench_command.h"

#include <cstdio>

#include "app/command_support.h"
#include "app/interrupt.h"
#include "bench/bench_reports.h"
#include "bench/measure.h"
#include "io/atomic_file.h"
#include "io/image_io.h"

namespace morph::bench {

const char* toString(BenchPath path) {
    switch (path) {
        case BenchPath::Seed:
            return "seed";
        case BenchPath::Cpu:
            return render::toString(render::MorphPath::Cpu);
        case BenchPath::Vertex:
            return render::toString(render::MorphPath::Vertex);
        case BenchPath::Compute:
            return render::toString(render::MorphPath::Compute);
        case BenchPath::Unmorphed:
            return "unmorphed";
    }
    return "?";
}

std::optional<BenchPath> parseBenchPath(std::string_view name) {
    for (BenchPath path : kBenchPaths) {
        if (name == toString(path)) {
            return path;
        }
    }
    return std::nullopt;
}

std::string benchPathNames() {
    std::string names;
    for (BenchPath path : kBenchPaths) {
        names += std::string(names.empty() ? "" : ", ") + toString(path);
    }
    return names;
}

bool runsOnF32Only(BenchPath path) {
    return path == BenchPath::Seed || path == BenchPath::Cpu || path == BenchPath::Unmorphed;
}

namespace {

// "Mesa 22.3.6 (LLVM 15.0.6) (llvmpipe, version 0.0.1 (0x1))", or the version alone where the
// driver gives no name.
std::string driverText(const vk::GpuInfo& gpu) {
    char hex[16];
    std::snprintf(hex, sizeof(hex), "0x%x", gpu.driverVersion);
    std::string text = vk::formatVersion(gpu.driverVersion) + " (" + hex + ")";
    if (!gpu.driverInfo.empty()) {
        text = gpu.driverInfo + " (" + gpu.driverName + ", version " + text + ")";
    }
    return text;
}

// The reports asked for, after the table; false with *error on the first that cannot be written.
bool writeReports(const BenchCommand& command, const BenchResults& results, std::string* error) {
    return (command.jsonPath.empty() ||
            io::writeFileAtomically(command.jsonPath, jsonText(results), error)) &&
           (command.csvPath.empty() ||
            io::writeFileAtomically(command.csvPath, csvText(results), error)) &&
           (command.plotPath.empty() || io::writePng(command.plotPath, plotImage(results), error));
}

}  // namespace

int runBench(const app::DeviceOptions& device, const BenchCommand& command) {
    int exitCode = app::kExitOk;
    std::optional<app::Session> session(app::Session{});
    session->context = app::openContext(device, vk::ContextOptions{}, &exitCode);
    if (!session->context) {
        return exitCode;
    }
    BenchRun run{command, *session->context, {}};
    BenchResults& results = run.results;
    results.device = session->context->gpu().name;
    results.driver = driverText(session->context->gpu());
    results.triad = measureTriadBandwidth(defaultTriadArrayBytes(), kTriadPasses);
    results.bandwidthGbs = results.triad.gigabytesPerSecond;
    results.width = command.width;
    results.height = command.height;
    results.repeat = command.repeat;

    if (command.source.path.empty()) {
        runGenerated(run);
    } else {
        exitCode = runFile(run);
    }
    if (app::interrupted()) {
        return app::closeSession(
            session,
            app::reportInterrupt("no results written (a partial sweep is no measurement)"));
    }
    if (exitCode == app::kExitOk) {
        fillSpeedups(run.results.records);
        measureRoofline(run);
        fillFractions(run.results);
        printTable(run.results);
        std::string error;
        if (!writeReports(command, run.results, &error)) {
            app::printError(error);
            exitCode = app::kExitFailure;
        }
    }
    return app::closeSession(session, exitCode);
}

}  // namespace morph::bench
