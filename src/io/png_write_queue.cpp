#include "io/png_write_queue.h"

#include <algorithm>

#include "io/image_io.h"

namespace morph::io {

PngWriteQueue::PngWriteQueue(uint32_t workers, uint32_t capacity, int compressionLevel)
    : mCompressionLevel(compressionLevel),
      mCapacity(std::max(capacity, 1u)),
      mWrittenKept(mCapacity + workers) {
    for (uint32_t i = 0; i < workers; ++i) {
        mWorkers.emplace_back([this] { work(); });
    }
}

PngWriteQueue::~PngWriteQueue() {
    std::string ignored;
    finish(&ignored);
}

uint32_t PngWriteQueue::defaultWorkers() {
    return std::max(1u, std::thread::hardware_concurrency());
}

bool PngWriteQueue::push(std::filesystem::path path, Image image, std::string* error) {
    if (mWorkers.empty()) {
        if (!mError.empty()) {
            *error = mError;
            return false;
        }
        if (!writePng(path, image, &mError, mCompressionLevel)) {
            *error = mError;
            return false;
        }
        if (mWritten.size() < mWrittenKept) {
            mWritten.push_back(std::move(image));
        }
        return true;
    }
    std::unique_lock<std::mutex> lock(mMutex);
    mChanged.wait(lock, [&] { return mJobs.size() < mCapacity || !mError.empty(); });
    if (!mError.empty()) {
        *error = mError;
        return false;
    }
    mJobs.push_back({std::move(path), std::move(image)});
    mChanged.notify_all();
    return true;
}

void PngWriteQueue::work() {
    for (;;) {
        Job job;
        {
            std::unique_lock<std::mutex> lock(mMutex);
            mChanged.wait(lock, [&] { return !mJobs.empty() || mStopping; });
            if (mJobs.empty()) {
                return;
            }
            job = std::move(mJobs.front());
            mJobs.pop_front();
            mChanged.notify_all();  // a slot is free for push()
        }
        std::string problem;
        const bool ok = writePng(job.path, job.image, &problem, mCompressionLevel);
        std::lock_guard<std::mutex> lock(mMutex);
        if (!ok) {
            if (mError.empty()) {
                mError = problem;
            }
            mJobs.clear();  // nothing more is written after a failure
            mChanged.notify_all();
        } else if (mWritten.size() < mWrittenKept) {
            mWritten.push_back(std::move(job.image));
        }
    }
}

Image PngWriteQueue::takeWritten() {
    std::lock_guard<std::mutex> lock(mMutex);
    if (mWritten.empty()) {
        return {};
    }
    Image image = std::move(mWritten.back());
    mWritten.pop_back();
    return image;
}

bool PngWriteQueue::finish(std::string* error) {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mStopping = true;
    }
    mChanged.notify_all();
    for (std::thread& worker : mWorkers) {
        worker.join();
    }
    mWorkers.clear();
    if (!mError.empty()) {
        *error = mError;
        return false;
    }
    return true;
}

}  // namespace morph::io
