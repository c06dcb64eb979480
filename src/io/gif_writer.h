// Animated GIF output (giflib), streamed frame by frame to an atomic file (atomic_file.h): each
// frame carries its own 256-colour palette, chosen by median cut over that frame's colours, so
// memory stays at one frame however long the animation, and the animation loops forever
// (the NETSCAPE2.0 application extension).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "io/atomic_file.h"

struct GifFileType;

namespace morph::io {

// Up to maxColors (1..256) colours that represent the image's pixels: the RGB cube, at 5 bits per
// channel, is split by median cut (the box holding the most pixels is cut at the median of its
// widest channel) until maxColors boxes; each colour is the mean of its box's pixels.
std::vector<std::array<uint8_t, 3>> medianCutPalette(const Image& image, uint32_t maxColors);

class GifWriter {
public:
    GifWriter(std::filesystem::path path, uint32_t width, uint32_t height, double framesPerSecond);
    ~GifWriter();
    GifWriter(const GifWriter&) = delete;
    GifWriter& operator=(const GifWriter&) = delete;

    // Each returns false with *error naming the file and the problem.
    bool open(std::string* error);
    // Frame j shows for round(100 (j+1) / fps) - round(100 j / fps) centiseconds (GIF's unit),
    // at least 1, so the total stays within 1 cs of the real duration at any rate.
    bool addFrame(const Image& frame, std::string* error);
    bool finish(std::string* error);

    const std::filesystem::path& path() const { return mFile.path(); }

    // Where giflib's output callback appends, and where it keeps its first failure.
    struct Sink {
        AtomicFileWriter* file = nullptr;
        std::string* error = nullptr;
    };

private:
    bool giflibFailed(const char* step, int code, std::string* error);

    AtomicFileWriter mFile;
    uint32_t mWidth;
    uint32_t mHeight;
    double mFramesPerSecond;
    uint32_t mFrameCount = 0;
    GifFileType* mGif = nullptr;
    std::string mWriteError;  // the first failure of the output callback
    Sink mSink;
};

}  // namespace morph::io
