// Writing a sequence of PNG files on worker threads while the caller produces the next images:
// push() hands over an image and returns at once unless `capacity` images already wait, so
// memory stays bounded at capacity + workers images. Every file's bytes are those of writePng
// on the calling thread (encodePng is a pure function of the image and the level); only the
// order in which files appear differs.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/image.h"

namespace morph::io {

class PngWriteQueue {
public:
    // workers 0: push() writes on the calling thread, the single-threaded reference.
    PngWriteQueue(uint32_t workers, uint32_t capacity, int compressionLevel);
    ~PngWriteQueue();
    PngWriteQueue(const PngWriteQueue&) = delete;
    PngWriteQueue& operator=(const PngWriteQueue&) = delete;

    // False once any write has failed (with *error set to the first failure); the image is then
    // dropped.
    bool push(std::filesystem::path path, Image image, std::string* error);
    // Waits for every pushed image, stops the workers; false with the first failure.
    bool finish(std::string* error);

    // An image already written, with its storage, for the caller to render the next frame into
    // (at most capacity + workers are kept); an empty one when none has been written yet. A
    // sequence of same-sized frames then allocates no pixels after the first few.
    Image takeWritten();

    // One worker per hardware thread: the rendering thread mostly waits on the device (or on
    // lavapipe's own threads), so encoding may take every core meanwhile.
    static uint32_t defaultWorkers();

private:
    struct Job {
        std::filesystem::path path;
        Image image;
    };
    void work();

    int mCompressionLevel;
    uint32_t mCapacity;
    size_t mWrittenKept;  // the most written images kept for takeWritten
    std::mutex mMutex;
    std::condition_variable mChanged;
    std::deque<Job> mJobs;
    std::vector<Image> mWritten;
    bool mStopping = false;
    std::string mError;  // the first failure
    std::vector<std::thread> mWorkers;
};

}  // namespace morph::io
