// bench FILE: the file's meshes, drawn at its frames (--frames N over its time range) or at one
// pose (--time T, default the range's start; --weights applies either way), on every path.
// Without --delta-format, vertex and compute store the deltas as the file keeps them (snorm16
// for a KHR_mesh_quantization file's integer targets), as render does.
#include <algorithm>

#include "app/command_support.h"
#include "bench/measure.h"

namespace morph::bench {

namespace {

template <typename T>
void appendUnique(std::vector<T>& values, const T& value) {
    if (std::find(values.begin(), values.end(), value) == values.end()) {
        values.push_back(value);
    }
}

// What the records of the file share: the drawn sizes and the file's delta density.
struct FileShape {
    uint32_t vertices = 0;  // of every instance together
    uint32_t targets = 0;   // the most of any instance
    // From the file's own deltas, before any quantization flushes small ones to zero: every
    // format's records share it, so they meet seed's for speedup_vs_seed.
    double density = 0.0;
};

FileShape fileShape(std::span<const MorphMesh* const> instances) {
    FileShape shape;
    uint64_t nonzero = 0;
    uint64_t deltaSlots = 0;
    for (const MorphMesh* mesh : instances) {
        shape.vertices += mesh->vertexCount();
        shape.targets = std::max(shape.targets, mesh->targetCount());
        nonzero += meshTraffic(*mesh).nonzeroPositions;
        deltaSlots += uint64_t{mesh->vertexCount()} * mesh->targetCount();
    }
    shape.density =
        deltaSlots > 0 ? static_cast<double>(nonzero) / static_cast<double>(deltaSlots) : 0.0;
    return shape;
}

// The instances' meshes in one format: as loaded where they already are in it (a quantized
// file's snorm16), else quantized copies, with the accuracy note of the quantization.
struct DrawnMeshes {
    std::vector<MorphMesh> quantized;
    std::vector<const MorphMesh*> drawn;  // per instance
    bool representable = true;
    std::string error;  // why not representable
};

DrawnMeshes meshesInFormat(BenchRun& run, std::span<const MorphMesh* const> instances,
                           const FileShape& shape, DeltaFormat format) {
    // Distinct meshes: instances may share one, which is quantized and counted once.
    std::vector<const MorphMesh*> meshes;
    for (const MorphMesh* mesh : instances) {
        appendUnique(meshes, mesh);
    }
    DrawnMeshes out;
    out.quantized.reserve(meshes.size());
    out.drawn.assign(instances.begin(), instances.end());
    if (std::all_of(meshes.begin(), meshes.end(),
                    [format](const MorphMesh* mesh) { return mesh->deltaFormat == format; })) {
        return out;
    }
    double maxError = 0.0;
    double diagonal = 0.0;
    for (const MorphMesh* mesh : meshes) {
        out.quantized.push_back(*mesh);
        out.representable =
            out.representable && quantizeDeltas(out.quantized.back(), format, &out.error);
        maxError = std::max<double>(maxError, maxPositionDeltaError(*mesh, out.quantized.back()));
        diagonal = std::max<double>(diagonal, boundsDiagonal(*mesh));
    }
    for (const MorphMesh*& mesh : out.drawn) {
        mesh = &out.quantized[static_cast<size_t>(std::find(meshes.begin(), meshes.end(), mesh) -
                                                  meshes.begin())];
    }
    if (out.representable && format != DeltaFormat::F32) {
        run.results.quantization.push_back({shape.vertices, shape.targets, shape.density, format,
                                            maxError, diagonal > 0.0 ? maxError / diagonal : 0.0});
    }
    return out;
}

// The work of a frame averaged over the frames, which the measured loop cycles through evenly;
// the most active targets of any frame.
FrameWork averageWork(std::span<const MorphMesh* const> drawn,
                      std::span<const app::FrameInput> inputs, DeltaFormat format) {
    std::vector<MeshTraffic> traffic;
    for (const MorphMesh* mesh : drawn) {
        traffic.push_back(meshTraffic(*mesh));
    }
    std::vector<const MeshTraffic*> trafficOf;
    for (const MeshTraffic& t : traffic) {
        trafficOf.push_back(&t);
    }
    FrameWork work;
    for (const app::FrameInput& input : inputs) {
        std::vector<std::span<const float>> weights(input.weights.begin(), input.weights.end());
        const FrameWork frame = frameWork(trafficOf, weights, format);
        work.updates += frame.updates / static_cast<double>(inputs.size());
        work.bytes += frame.bytes / static_cast<double>(inputs.size());
        work.maxActive = std::max(work.maxActive, frame.maxActive);
    }
    return work;
}

std::vector<std::vector<render::InstanceFrame>> instanceFrames(
    std::span<const app::FrameInput> inputs) {
    std::vector<std::vector<render::InstanceFrame>> frames;
    for (const app::FrameInput& input : inputs) {
        std::vector<render::InstanceFrame> perInstance;
        for (size_t i = 0; i < input.models.size(); ++i) {
            perInstance.push_back({input.weights[i], input.models[i]});
        }
        frames.push_back(std::move(perInstance));
    }
    return frames;
}

// Every path that runs in `format`, drawing the file's frames with the camera render would use.
void measureFormat(BenchRun& run, Progress& progress, const app::MorphSource& source,
                   std::span<const app::FrameInput> inputs, const Camera& camera,
                   const FileShape& shape, DeltaFormat format) {
    const BenchCommand& command = run.command;
    const DrawnMeshes meshes = meshesInFormat(run, source.instances(), shape, format);
    const FrameWork work = averageWork(meshes.drawn, inputs, format);
    const std::vector<std::vector<render::InstanceFrame>> frames = instanceFrames(inputs);
    for (BenchPath path : command.paths) {
        if (!pathRunsInFormat(command, path, format)) {
            continue;
        }
        progress.step(std::string(toString(path)) + " " + toString(format));
        const auto skip = [&](const std::string& reason) {
            run.results.skipped.push_back(
                {path, shape.vertices, shape.targets, shape.density, format, reason});
        };
        if (!meshes.representable) {
            skip(meshes.error);
            continue;
        }
        std::string createError;
        std::unique_ptr<render::MorphRenderer> renderer = render::MorphRenderer::create(
            run.context, meshes.drawn, benchRendererOptions(command, path), &createError);
        if (!renderer) {
            skip(createError);
            continue;
        }
        renderer->setCamera(camera);
        run.results.timestamps = run.results.timestamps && renderer->hasTimestamps();
        const Timings timings = measure(*renderer, path, frames, command.repeat);
        Record record = makeRecord(path, format, timings, work, run.results.bandwidthGbs);
        record.vertices = shape.vertices;
        record.targets = shape.targets;
        record.active = work.maxActive;
        record.density = shape.density;
        run.results.records.push_back(record);
    }
}

int measureFile(BenchRun& run, const app::MorphSource& source) {
    const BenchCommand& command = run.command;
    const app::SourceArgs& args = command.source;
    const bool animation = args.frameCount.has_value();
    const double stillTime = args.time.value_or(source.startTime());
    const std::vector<double> times =
        animation ? source.frameTimes(*args.frameCount) : std::vector<double>{stillTime};
    if (!source.framesStayFinite(times)) {
        return app::kExitUsage;
    }
    BenchInput input{args.path, app::describe(source.kind()), source.instances().size(), {}};
    for (double t : times) {
        input.frames.push_back(source.frameAt(t));
    }
    const float aspect = static_cast<float>(command.width) / static_cast<float>(command.height);
    const Camera camera = source.viewCamera(app::ViewArgs{}, times, aspect);
    const FileShape shape = fileShape(source.instances());
    Progress progress(runsPerMesh(command), command);
    for (DeltaFormat format : meshFormats(command)) {
        measureFormat(run, progress, source, input.frames, camera, shape, format);
    }
    run.results.input = std::move(input);
    return app::kExitOk;
}

}  // namespace

int runFile(BenchRun& run) {
    const std::unique_ptr<app::MorphSource> source = app::openSource(run.command.source);
    if (!source || !app::requireDrawable(*source)) {
        return app::kExitUsage;
    }
    const std::span<const MorphMesh* const> instances = source->instances();
    const bool oneStoredFormat =
        !instances.empty() &&
        std::all_of(instances.begin(), instances.end(), [&](const MorphMesh* mesh) {
            return mesh->deltaFormat == instances.front()->deltaFormat;
        });
    if (run.command.deltaFormatsGiven || !oneStoredFormat ||
        instances.front()->deltaFormat == DeltaFormat::F32) {
        return measureFile(run, *source);
    }
    BenchCommand asStored = run.command;
    asStored.deltaFormats = {instances.front()->deltaFormat};
    BenchRun stored{asStored, run.context, std::move(run.results)};
    const int exitCode = measureFile(stored, *source);
    run.results = std::move(stored.results);
    return exitCode;
}

}  // namespace morph::bench
