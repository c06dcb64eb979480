// Raw video as YUV4MPEG2 (the .y4m format ffmpeg, mpv and x264 read), so any encoder can take
// vkmorph's frames on a pipe without vkmorph linking one. The stream is 4:2:0 with JPEG (centred)
// chroma siting, C420jpeg: chroma planes of ceil(W/2) x ceil(H/2), each sample the mean of its
// 2x2 block (of the pixels that exist at odd edges). Colours are BT.601 studio range, which is
// what players assume for 4:2:0 video without other tags:
//     Y  = 16  + (65.481 R + 128.553 G + 24.966 B) / 255
//     Cb = 128 + (-37.797 R - 74.203 G + 112.0 B) / 255
//     Cr = 128 + (112.0 R - 93.786 G - 18.214 B) / 255     (R, G, B in 0..255)
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "core/image.h"
#include "io/atomic_file.h"

namespace morph::io {

// The stream header: "YUV4MPEG2 W<w> H<h> F<num>:<den> Ip A1:1 C420jpeg\n", the rate as the
// exact integer when it is one, else num/1000 rounded.
std::string y4mHeader(uint32_t width, uint32_t height, double framesPerSecond);

// One frame: "FRAME\n", then the Y, Cb and Cr planes.
std::string y4mFrame(const Image& image);

class Y4mWriter {
public:
    // path "-" writes to standard output (unbuffered, as it is produced); any other path is
    // written atomically.
    Y4mWriter(std::filesystem::path path, uint32_t width, uint32_t height, double framesPerSecond);

    bool open(std::string* error);
    bool addFrame(const Image& frame, std::string* error);
    bool finish(std::string* error);

    bool toStandardOutput() const { return mPath == "-"; }

private:
    bool write(const std::string& bytes, std::string* error);

    std::filesystem::path mPath;
    uint32_t mWidth;
    uint32_t mHeight;
    double mFramesPerSecond;
    std::unique_ptr<AtomicFileWriter> mFile;  // null for standard output
};

}  // namespace morph::io
