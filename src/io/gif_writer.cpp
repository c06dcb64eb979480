#include "io/gif_writer.h"

#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace morph::io {
namespace {

constexpr uint32_t kBinBits = 5;
constexpr uint32_t kBinsPerChannel = 1u << kBinBits;
constexpr uint32_t kBinCount = kBinsPerChannel * kBinsPerChannel * kBinsPerChannel;
constexpr uint32_t kGifColors = 256;

uint32_t binOf(const uint8_t* pixel) {
    constexpr uint32_t shift = 8 - kBinBits;
    return (uint32_t{pixel[0]} >> shift) << (2 * kBinBits) |
           (uint32_t{pixel[1]} >> shift) << kBinBits | (uint32_t{pixel[2]} >> shift);
}

uint32_t binIndex(const std::array<uint32_t, 3>& c) {
    return c[0] << (2 * kBinBits) | c[1] << kBinBits | c[2];
}

// Per 5-bit bin: how many pixels fall in it and the sums of their channels (for mean colours).
struct Histogram {
    std::vector<uint32_t> counts = std::vector<uint32_t>(kBinCount, 0);
    std::vector<std::array<uint64_t, 3>> sums = std::vector<std::array<uint64_t, 3>>(kBinCount);

    explicit Histogram(const Image& image) {
        for (size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
            const uint32_t bin = binOf(&image.rgba[i]);
            ++counts[bin];
            for (int c = 0; c < 3; ++c) {
                sums[bin][c] += image.rgba[i + c];
            }
        }
    }
};

// An axis-aligned box of bins, inclusive on both ends.
struct Box {
    std::array<uint32_t, 3> lo{0, 0, 0};
    std::array<uint32_t, 3> hi{kBinsPerChannel - 1, kBinsPerChannel - 1, kBinsPerChannel - 1};
    uint64_t count = 0;
};

template <typename Visit>
void forEachBin(const Box& box, Visit visit) {
    for (uint32_t r = box.lo[0]; r <= box.hi[0]; ++r) {
        for (uint32_t g = box.lo[1]; g <= box.hi[1]; ++g) {
            for (uint32_t b = box.lo[2]; b <= box.hi[2]; ++b) {
                visit(std::array<uint32_t, 3>{r, g, b});
            }
        }
    }
}

// Shrinks the box to the bins that hold pixels and counts them.
void shrink(const Histogram& histogram, Box* box) {
    Box bounds;
    bounds.lo = box->hi;
    bounds.hi = box->lo;
    bounds.count = 0;
    forEachBin(*box, [&](const std::array<uint32_t, 3>& c) {
        const uint32_t n = histogram.counts[binIndex(c)];
        if (n == 0) {
            return;
        }
        bounds.count += n;
        for (int a = 0; a < 3; ++a) {
            bounds.lo[a] = std::min(bounds.lo[a], c[a]);
            bounds.hi[a] = std::max(bounds.hi[a], c[a]);
        }
    });
    *box = bounds;
}

// Cuts the box along its widest axis where the running pixel count first reaches half, keeping
// both halves non-empty. False when the box is a single bin.
bool split(const Histogram& histogram, Box* box, Box* upper) {
    int axis = 0;
    for (int a = 1; a < 3; ++a) {
        if (box->hi[a] - box->lo[a] > box->hi[axis] - box->lo[axis]) {
            axis = a;
        }
    }
    if (box->hi[axis] == box->lo[axis]) {
        return false;
    }
    std::vector<uint64_t> slab(kBinsPerChannel, 0);
    forEachBin(*box, [&](const std::array<uint32_t, 3>& c) {
        slab[c[axis]] += histogram.counts[binIndex(c)];
    });
    uint64_t running = 0;
    uint32_t cut = box->lo[axis];
    for (; cut + 1 < box->hi[axis]; ++cut) {
        running += slab[cut];
        if (2 * running >= box->count) {
            break;
        }
    }
    *upper = *box;
    box->hi[axis] = cut;
    upper->lo[axis] = cut + 1;
    shrink(histogram, box);
    shrink(histogram, upper);
    return true;
}

int writeToFile(GifFileType* gif, const GifByteType* data, int length) {
    auto* sink = static_cast<GifWriter::Sink*>(gif->UserData);
    const bool ok = sink->file->append(
        std::string_view(reinterpret_cast<const char*>(data), static_cast<size_t>(length)),
        sink->error);
    return ok ? length : 0;
}

}  // namespace

std::vector<std::array<uint8_t, 3>> medianCutPalette(const Image& image, uint32_t maxColors) {
    maxColors = std::clamp(maxColors, 1u, kGifColors);
    const Histogram histogram(image);
    std::vector<Box> boxes(1);
    shrink(histogram, &boxes[0]);
    std::vector<bool> atomic(1, false);  // boxes that cannot be cut further
    // The box cut next is the one with the most pixels times its longest side: by pixels alone,
    // a crowded box of near-equal colours would be cut again and again while a sparse box
    // spanning very different colours kept one mean colour for all of them.
    const auto priority = [](const Box& box) {
        uint32_t side = 0;
        for (int a = 0; a < 3; ++a) {
            side = std::max(side, box.hi[a] - box.lo[a]);
        }
        return box.count * side;
    };
    while (boxes.size() < maxColors && boxes[0].count > 0) {
        size_t best = boxes.size();
        for (size_t i = 0; i < boxes.size(); ++i) {
            if (!atomic[i] &&
                (best == boxes.size() || priority(boxes[i]) > priority(boxes[best]))) {
                best = i;
            }
        }
        if (best == boxes.size()) {
            break;
        }
        Box upper;
        if (!split(histogram, &boxes[best], &upper)) {
            atomic[best] = true;
            continue;
        }
        boxes.push_back(upper);
        atomic.push_back(false);
    }
    std::vector<std::array<uint8_t, 3>> palette;
    for (const Box& box : boxes) {
        if (box.count == 0) {
            continue;
        }
        std::array<uint64_t, 3> sum{0, 0, 0};
        forEachBin(box, [&](const std::array<uint32_t, 3>& c) {
            for (int a = 0; a < 3; ++a) {
                sum[a] += histogram.sums[binIndex(c)][a];
            }
        });
        std::array<uint8_t, 3> colour{};
        for (int a = 0; a < 3; ++a) {
            colour[a] = static_cast<uint8_t>((sum[a] + box.count / 2) / box.count);
        }
        palette.push_back(colour);
    }
    return palette;
}

GifWriter::GifWriter(std::filesystem::path path, uint32_t width, uint32_t height,
                     double framesPerSecond)
    : mFile(std::move(path)), mWidth(width), mHeight(height), mFramesPerSecond(framesPerSecond) {}

GifWriter::~GifWriter() {
    if (mGif != nullptr) {
        int ignored = 0;
        EGifCloseFile(mGif, &ignored);
    }
}

bool GifWriter::giflibFailed(const char* step, int code, std::string* error) {
    if (error != nullptr) {
        *error = !mWriteError.empty() ? mWriteError
                                      : mFile.path().string() + ": cannot write GIF (" + step +
                                            ": " + GifErrorString(code) + ")";
    }
    return false;
}

bool GifWriter::open(std::string* error) {
    if (mWidth == 0 || mHeight == 0 || mWidth > 65535 || mHeight > 65535) {
        *error = mFile.path().string() + ": a GIF is at most 65535x65535 pixels";
        return false;
    }
    if (!mFile.open(error)) {
        return false;
    }
    int code = 0;
    mSink = {&mFile, &mWriteError};
    mGif = EGifOpen(&mSink, &writeToFile, &code);
    if (mGif == nullptr) {
        return giflibFailed("open", code, error);
    }
    EGifSetGifVersion(mGif, true);
    if (EGifPutScreenDesc(mGif, static_cast<int>(mWidth), static_cast<int>(mHeight), 8, 0,
                          nullptr) == GIF_ERROR) {
        return giflibFailed("screen", mGif->Error, error);
    }
    // NETSCAPE2.0: sub-block 1 holds the loop count, 0 = forever.
    const GifByteType loop[3] = {1, 0, 0};
    if (EGifPutExtensionLeader(mGif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
        EGifPutExtensionBlock(mGif, 11, "NETSCAPE2.0") == GIF_ERROR ||
        EGifPutExtensionBlock(mGif, 3, loop) == GIF_ERROR ||
        EGifPutExtensionTrailer(mGif) == GIF_ERROR) {
        return giflibFailed("loop extension", mGif->Error, error);
    }
    return true;
}

bool GifWriter::addFrame(const Image& frame, std::string* error) {
    if (frame.width != mWidth || frame.height != mHeight ||
        frame.rgba.size() != size_t{mWidth} * mHeight * 4) {
        *error = mFile.path().string() + ": every GIF frame must be " + std::to_string(mWidth) +
                 "x" + std::to_string(mHeight);
        return false;
    }
    const std::vector<std::array<uint8_t, 3>> palette = medianCutPalette(frame, kGifColors);
    std::unique_ptr<ColorMapObject, void (*)(ColorMapObject*)> map(
        GifMakeMapObject(static_cast<int>(kGifColors), nullptr), &GifFreeMapObject);
    if (!map) {
        *error = mFile.path().string() + ": cannot write GIF (out of memory)";
        return false;
    }
    for (size_t i = 0; i < kGifColors; ++i) {
        const std::array<uint8_t, 3> c = i < palette.size() ? palette[i] : palette.back();
        map->Colors[i] = {c[0], c[1], c[2]};
    }
    // Each pixel takes the palette colour nearest (in RGB distance) to it, looked up once per
    // colour at 6 bits per channel: finer than the palette's 5-bit bins, so neighbouring shades
    // in one bin can still map to different palette colours.
    constexpr uint32_t kLookupBits = 6;
    std::vector<int16_t> nearest(size_t{1} << (3 * kLookupBits), -1);
    const auto lookup = [&](const uint8_t* pixel) {
        constexpr uint32_t shift = 8 - kLookupBits;
        const uint32_t bin = (uint32_t{pixel[0]} >> shift) << (2 * kLookupBits) |
                             (uint32_t{pixel[1]} >> shift) << kLookupBits |
                             (uint32_t{pixel[2]} >> shift);
        if (nearest[bin] < 0) {
            int best = 0;
            int bestDistance = std::numeric_limits<int>::max();
            for (size_t i = 0; i < palette.size(); ++i) {
                int distance = 0;
                for (int a = 0; a < 3; ++a) {
                    const int d = int{pixel[a]} - int{palette[i][a]};
                    distance += d * d;
                }
                if (distance < bestDistance) {
                    bestDistance = distance;
                    best = static_cast<int>(i);
                }
            }
            nearest[bin] = static_cast<int16_t>(best);
        }
        return static_cast<GifPixelType>(nearest[bin]);
    };

    const auto delayAt = [&](uint32_t j) {
        return static_cast<long long>(std::llround(100.0 * j / mFramesPerSecond));
    };
    GraphicsControlBlock control{};
    control.DisposalMode = DISPOSE_DO_NOT;
    control.UserInputFlag = false;
    control.DelayTime = static_cast<int>(
        std::clamp<long long>(delayAt(mFrameCount + 1) - delayAt(mFrameCount), 1, 65535));
    control.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType extension[4];
    EGifGCBToExtension(&control, extension);
    if (EGifPutExtension(mGif, GRAPHICS_EXT_FUNC_CODE, 4, extension) == GIF_ERROR ||
        EGifPutImageDesc(mGif, 0, 0, static_cast<int>(mWidth), static_cast<int>(mHeight), false,
                         map.get()) == GIF_ERROR) {
        return giflibFailed("frame", mGif->Error, error);
    }
    std::vector<GifPixelType> line(mWidth);
    for (uint32_t y = 0; y < mHeight; ++y) {
        for (uint32_t x = 0; x < mWidth; ++x) {
            line[x] = lookup(&frame.rgba[(size_t{y} * mWidth + x) * 4]);
        }
        if (EGifPutLine(mGif, line.data(), static_cast<int>(mWidth)) == GIF_ERROR) {
            return giflibFailed("pixels", mGif->Error, error);
        }
    }
    ++mFrameCount;
    return true;
}

bool GifWriter::finish(std::string* error) {
    int code = 0;
    GifFileType* gif = mGif;
    mGif = nullptr;
    if (EGifCloseFile(gif, &code) == GIF_ERROR) {
        return giflibFailed("close", code, error);
    }
    return mFile.commit(error);
}

}  // namespace morph::io
