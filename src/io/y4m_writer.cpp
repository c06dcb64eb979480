#include "io/y4m_writer.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace morph::io {
namespace {

uint8_t clampToByte(double value) {
    return static_cast<uint8_t>(std::lround(std::fmin(255.0, std::fmax(0.0, value))));
}

}  // namespace

std::string y4mHeader(uint32_t width, uint32_t height, double framesPerSecond) {
    long long numerator = std::llround(framesPerSecond);
    long long denominator = 1;
    if (std::fabs(framesPerSecond - static_cast<double>(numerator)) > 1e-9) {
        denominator = 1000;
        numerator = std::llround(framesPerSecond * 1000.0);
    }
    return "YUV4MPEG2 W" + std::to_string(width) + " H" + std::to_string(height) + " F" +
           std::to_string(numerator) + ":" + std::to_string(denominator) + " Ip A1:1 C420jpeg\n";
}

std::string y4mFrame(const Image& image) {
    const size_t w = image.width;
    const size_t h = image.height;
    const size_t cw = (w + 1) / 2;
    const size_t ch = (h + 1) / 2;
    std::string out = "FRAME\n";
    const size_t y0 = out.size();
    out.resize(y0 + w * h + 2 * cw * ch);
    char* lumaPlane = &out[y0];
    char* cbPlane = lumaPlane + w * h;
    char* crPlane = cbPlane + cw * ch;
    const auto channel = [&](size_t x, size_t y, int c) {
        return static_cast<double>(image.rgba[(y * w + x) * 4 + static_cast<size_t>(c)]);
    };
    for (size_t y = 0; y < h; ++y) {
        for (size_t x = 0; x < w; ++x) {
            const double luma = 16.0 + (65.481 * channel(x, y, 0) + 128.553 * channel(x, y, 1) +
                                        24.966 * channel(x, y, 2)) /
                                           255.0;
            lumaPlane[y * w + x] = static_cast<char>(clampToByte(luma));
        }
    }
    for (size_t cy = 0; cy < ch; ++cy) {
        for (size_t cx = 0; cx < cw; ++cx) {
            double rgb[3] = {0.0, 0.0, 0.0};
            int count = 0;
            for (size_t y = 2 * cy; y < std::min(h, 2 * cy + 2); ++y) {
                for (size_t x = 2 * cx; x < std::min(w, 2 * cx + 2); ++x) {
                    for (int c = 0; c < 3; ++c) {
                        rgb[c] += channel(x, y, c);
                    }
                    ++count;
                }
            }
            for (double& c : rgb) {
                c /= count;
            }
            const double cb = 128.0 + (-37.797 * rgb[0] - 74.203 * rgb[1] + 112.0 * rgb[2]) / 255.0;
            const double cr = 128.0 + (112.0 * rgb[0] - 93.786 * rgb[1] - 18.214 * rgb[2]) / 255.0;
            cbPlane[cy * cw + cx] = static_cast<char>(clampToByte(cb));
            crPlane[cy * cw + cx] = static_cast<char>(clampToByte(cr));
        }
    }
    return out;
}

Y4mWriter::Y4mWriter(std::filesystem::path path, uint32_t width, uint32_t height,
                     double framesPerSecond)
    : mPath(std::move(path)), mWidth(width), mHeight(height), mFramesPerSecond(framesPerSecond) {}

bool Y4mWriter::open(std::string* error) {
    if (!toStandardOutput()) {
        mFile = std::make_unique<AtomicFileWriter>(mPath);
        if (!mFile->open(error)) {
            return false;
        }
    }
    return write(y4mHeader(mWidth, mHeight, mFramesPerSecond), error);
}

bool Y4mWriter::addFrame(const Image& frame, std::string* error) {
    if (frame.width != mWidth || frame.height != mHeight ||
        frame.rgba.size() != size_t{mWidth} * mHeight * 4) {
        *error = mPath.string() + ": every frame must be " + std::to_string(mWidth) + "x" +
                 std::to_string(mHeight);
        return false;
    }
    return write(y4mFrame(frame), error);
}

bool Y4mWriter::finish(std::string* error) {
    return !mFile || mFile->commit(error);
}

bool Y4mWriter::write(const std::string& bytes, std::string* error) {
    if (mFile) {
        return mFile->append(bytes, error);
    }
    if (!writeToDescriptor(STDOUT_FILENO, bytes)) {
        *error = std::string("cannot write to standard output: ") + std::strerror(errno);
        return false;
    }
    return true;
}

}  // namespace morph::io
