#include "app/animation_output.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "app/command_support.h"
#include "io/image_io.h"

namespace morph::app {

namespace fs = std::filesystem;

namespace {

// The contact sheet shows at most this many frames (evenly sampled) and is at most this wide,
// so a 10,000-frame render still gets a sheet a person can open.
constexpr uint32_t kMaxSheetFrames = 48;
constexpr uint32_t kMaxSheetWidth = 2048;
// Images waiting for an encoder, per encoder: enough to keep each busy while the next frame
// renders, few enough that memory stays a handful of frames.
constexpr uint32_t kQueuedFramesPerWorker = 2;
// Real-time playback of inputs that declare no rate is kept within this range (GIF's delays
// are whole centiseconds, so above 100 fps they cannot follow).
constexpr double kMinPlaybackRate = 1.0;
constexpr double kMaxPlaybackRate = 100.0;
constexpr double kFallbackPlaybackRate = 24.0;

// The frame number of "frame_<digits>.png", or nullopt for any other name.
std::optional<uint64_t> frameNumberOf(const std::string& name) {
    constexpr std::string_view prefix = "frame_";
    constexpr std::string_view suffix = ".png";
    if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
        return std::nullopt;
    }
    const char* begin = name.data() + prefix.size();
    const char* end = name.data() + name.size() - suffix.size();
    uint64_t number = 0;
    const auto [ptr, ec] = std::from_chars(begin, end, number);
    if (ec != std::errc() || ptr != end) {
        return std::nullopt;
    }
    return number;
}

// A y4m writer's step, its failure named by the option where the video goes to standard output
// (a file's error names the file).
bool y4mResult(const io::Y4mWriter& y4m, bool ok, std::string* error) {
    if (!ok && y4m.toStandardOutput()) {
        *error = "--y4m -: " + *error;
    }
    return ok;
}

}  // namespace

FrameSpan frameSpan(const RenderCommand& command, uint32_t frameCount) {
    if (command.frameRange) {
        return {command.frameRange->first, command.frameRange->second, frameCount};
    }
    return {0, frameCount, frameCount};
}

std::string frameFileName(uint32_t frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04u.png", frame);
    return name;
}

double playbackRate(const RenderCommand& command, const MorphSource& source, uint32_t frameCount) {
    if (command.fps) {
        return *command.fps;
    }
    if (source.frameRate()) {
        return *source.frameRate();
    }
    if (source.duration() > 0.0) {
        const double intervals = source.loops() ? frameCount : std::max(1u, frameCount - 1);
        return std::clamp(intervals / source.duration(), kMinPlaybackRate, kMaxPlaybackRate);
    }
    return kFallbackPlaybackRate;
}

int clearStaleFrames(const RenderCommand& command, const FrameSpan& span) {
    std::vector<fs::path> stale;
    std::error_code ec;
    for (fs::directory_iterator it(command.out, ec), end; !ec && it != end; it.increment(ec)) {
        const std::optional<uint64_t> number = frameNumberOf(it->path().filename().string());
        if (!number) {
            continue;
        }
        const bool otherSlice = !span.whole() && *number < span.frameCount &&
                                (*number < span.first || *number >= span.end);
        if (!otherSlice) {
            stale.push_back(it->path());
        }
    }
    if (ec) {
        printError("--out " + command.out + ": cannot list the folder: " + ec.message());
        return kExitFailure;
    }
    if (stale.empty()) {
        return kExitOk;
    }
    std::sort(stale.begin(), stale.end());
    if (!command.overwrite) {
        printError("--out " + command.out + " holds " + std::to_string(stale.size()) +
                   " frame_*.png file(s) from another render (" +
                   stale.front().filename().string() +
                   (stale.size() > 1 ? " .. " + stale.back().filename().string() : "") +
                   "); give --overwrite to remove them first");
        return kExitUsage;
    }
    for (const fs::path& path : stale) {
        if (!fs::remove(path, ec) && ec) {
            printError(path.string() + ": cannot remove: " + ec.message());
            return kExitFailure;
        }
    }
    return kExitOk;
}

AnimationOutputs::AnimationOutputs(const RenderCommand& command, const FrameSpan& span,
                                   double framesPerSecond)
    : mCommand(command),
      mSpan(span),
      mDir(command.out),
      mSheetFrames(std::min(span.frameCount, kMaxSheetFrames)),
      mColumns(static_cast<uint32_t>(std::ceil(std::sqrt(static_cast<double>(mSheetFrames))))),
      mFactor(
          std::max<uint32_t>(1, (command.width * mColumns + kMaxSheetWidth - 1) / kMaxSheetWidth)),
      mPngs(command.writeFrames ? io::PngWriteQueue::defaultWorkers() : 0,
            io::PngWriteQueue::defaultWorkers() * kQueuedFramesPerWorker, command.pngCompression) {
    if (!command.gifPath.empty()) {
        mGif = std::make_unique<io::GifWriter>(command.gifPath, command.width, command.height,
                                               framesPerSecond);
    }
    if (!command.y4mPath.empty()) {
        mY4m = std::make_unique<io::Y4mWriter>(command.y4mPath, command.width, command.height,
                                               framesPerSecond);
    }
}

bool AnimationOutputs::open(std::string* error) {
    return (!mGif || mGif->open(error)) && (!mY4m || y4mResult(*mY4m, mY4m->open(error), error));
}

bool AnimationOutputs::addFrame(uint32_t frame, double time, Image image, std::string* error) {
    // The sheet samples frame i * N / S of the whole sequence, for i = 0..S-1.
    const uint64_t sampled = uint64_t{mThumbnails.size()} * mSpan.frameCount / mSheetFrames;
    if (mSpan.whole() && mThumbnails.size() < mSheetFrames && frame == sampled) {
        mThumbnails.push_back(downscale(image, mFactor));
        char label[48];
        std::snprintf(label, sizeof(label), "#%u %.2fs", frame, time);
        mLabels.push_back(label);
    }
    if ((mGif && !mGif->addFrame(image, error)) ||
        (mY4m && !y4mResult(*mY4m, mY4m->addFrame(image, error), error))) {
        return false;
    }
    if (!mCommand.writeFrames) {
        mReusable = std::move(image);
        return true;
    }
    return mPngs.push(mDir / frameFileName(frame), std::move(image), error);
}

Image AnimationOutputs::reusableImage() {
    return mCommand.writeFrames ? mPngs.takeWritten() : std::move(mReusable);
}

bool AnimationOutputs::finish(std::string* error) {
    if (!mPngs.finish(error)) {
        return false;
    }
    if (mSpan.whole() && !io::writePng(mDir / "contact_sheet.png",
                                       io::makeContactSheet(mThumbnails, mColumns, mLabels), error,
                                       mCommand.pngCompression)) {
        return false;
    }
    return (!mGif || mGif->finish(error)) &&
           (!mY4m || y4mResult(*mY4m, mY4m->finish(error), error));
}

bool AnimationOutputs::finishFrames(std::string* error) {
    return mPngs.finish(error);
}

std::string AnimationOutputs::keptSummary(uint32_t end) const {
    std::string text = "no frame was written";
    if (!mCommand.writeFrames) {
        text = "no frame files (--no-frames)";
    } else if (end > mSpan.first) {
        text = "kept frames " + std::to_string(mSpan.first) + ".." + std::to_string(end - 1) +
               " (" + std::to_string(end - mSpan.first) + " of " +
               std::to_string(mSpan.end - mSpan.first) + ") in " + mDir.string() +
               " (--frame-range " + std::to_string(end) + ":" + std::to_string(mSpan.end) +
               " renders the rest)";
    }
    if (mY4m && mY4m->toStandardOutput()) {
        text += "; the y4m stream ends after its last whole frame";
    }
    std::vector<std::string> dropped;
    if (mGif) {
        dropped.push_back(mCommand.gifPath);
    }
    if (mY4m && !mY4m->toStandardOutput()) {
        dropped.push_back(mCommand.y4mPath);
    }
    if (mSpan.whole()) {
        dropped.push_back("the contact sheet");
    }
    if (!mCommand.pushLog.empty()) {
        dropped.push_back(mCommand.pushLog);
    }
    for (size_t i = 0; i < dropped.size(); ++i) {
        text += (i == 0 ? "; not written: " : ", ") + dropped[i];
    }
    return text;
}

std::string AnimationOutputs::summary() const {
    std::vector<std::string> parts;
    if (mCommand.writeFrames) {
        parts.push_back(mSpan.whole() ? std::to_string(mSpan.frameCount) + " frames"
                                      : "frames " + std::to_string(mSpan.first) + ".." +
                                            std::to_string(mSpan.end - 1) + " of " +
                                            std::to_string(mSpan.frameCount));
    }
    if (mSpan.whole()) {
        parts.push_back((mDir / "contact_sheet.png").string());
    }
    if (mGif) {
        parts.push_back(mCommand.gifPath);
    }
    if (mY4m) {
        parts.push_back(mY4m->toStandardOutput() ? "y4m video on standard output"
                                                 : mCommand.y4mPath);
    }
    std::string text;
    for (size_t i = 0; i < parts.size(); ++i) {
        text += (i == 0 ? "" : i + 1 == parts.size() ? " and " : ", ") + parts[i];
    }
    return text;
}

}  // namespace morph::app
