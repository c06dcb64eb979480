// Where the frames of `vkmorph render --frames` go: PNG files encoded on worker threads
// (io/png_write_queue.h), the contact sheet, and the animated outputs (--gif, --y4m), plus the
// checks of the output folder before anything is drawn. Internal to the app layer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/morph_source.h"
#include "app/render_command.h"
#include "core/image.h"
#include "io/gif_writer.h"
#include "io/png_write_queue.h"
#include "io/y4m_writer.h"

namespace morph::app {

// The frames a render writes: [first, end) of frameCount (all of them without --frame-range).
struct FrameSpan {
    uint32_t first = 0;
    uint32_t end = 0;
    uint32_t frameCount = 0;

    bool whole() const { return first == 0 && end == frameCount; }
};
FrameSpan frameSpan(const RenderCommand& command, uint32_t frameCount);

// "frame_0042.png" for frame 42: four digits at least, more when the frame count needs them.
std::string frameFileName(uint32_t frame);

// The playback rate of --gif and --y4m, in frames per second: --fps; else the rate the input
// declares (a scene's frame_rate); else real time, the frames spread over the input's time
// range (loops: N frames per period; open ranges: N - 1 intervals), kept within 1..100.
double playbackRate(const RenderCommand& command, const MorphSource& source, uint32_t frameCount);

// Frame files in --out that this render does not write as part of the same sequence are from
// another render: without --frame-range every frame_*.png there; with it, its own frames and any
// numbered outside the sequence (the other slices' frames stay). Without --overwrite they are a
// usage error (printed; kExitUsage); with it they are removed first (a folder that cannot be
// listed or a file that cannot be removed: kExitFailure).
int clearStaleFrames(const RenderCommand& command, const FrameSpan& span);

class AnimationOutputs {
public:
    AnimationOutputs(const RenderCommand& command, const FrameSpan& span, double framesPerSecond);

    // Opens --gif and --y4m; false with *error set.
    bool open(std::string* error);
    // Frame `frame` of the sequence at `time`: queued for encoding, sampled for the contact
    // sheet, appended to the animated outputs. False with *error on the first failure.
    bool addFrame(uint32_t frame, double time, Image image, std::string* error);
    // An image whose storage a written frame no longer needs (empty before the first), to render
    // the next frame into, so that the loop does not allocate every frame's pixels.
    Image reusableImage();
    // Waits for the encoders, writes the contact sheet (a whole sequence only: a slice's sheet
    // would replace the sequence's) and closes the animated outputs.
    bool finish(std::string* error);

    // What was written, for the summary line: "240 frames and out/contact_sheet.png", ...
    std::string summary() const;

    // After an interrupt: waits for the frames already handed to the encoders (each file is
    // whole, io/png_write_queue.h) and writes nothing else. False with *error on a failed write.
    bool finishFrames(std::string* error);
    // The interrupt's line when frames first..end-1 were drawn: "kept frames 0..41 (42 of 3000)
    // in out/; not written: a.gif, the contact sheet".
    std::string keptSummary(uint32_t end) const;

private:
    const RenderCommand& mCommand;
    FrameSpan mSpan;
    std::filesystem::path mDir;
    uint32_t mSheetFrames;
    uint32_t mColumns;
    uint32_t mFactor;
    std::vector<Image> mThumbnails;
    std::vector<std::string> mLabels;
    io::PngWriteQueue mPngs;
    Image mReusable;  // without frame PNGs: the last frame, once the outputs have taken it
    std::unique_ptr<io::GifWriter> mGif;
    std::unique_ptr<io::Y4mWriter> mY4m;
};

}  // namespace morph::app
