#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <system_error>

namespace morph::io {
namespace {

// A name unique to this process and call, so concurrent writers (two runs, or threads) of the
// same target never share a temporary file; O_EXCL below catches the unlikely collision.
std::string temporaryPathFor(const std::filesystem::path& path) {
    static std::atomic<uint64_t> callCount{0};
    uint64_t random = callCount.fetch_add(1) * 0x9E3779B97F4A7C15ull;  // spreads the bits
    try {
        std::random_device device;
        random ^= (uint64_t{device()} << 32) ^ device();
    } catch (...) {
        // No entropy source: the counter and the pid alone still keep names apart.
    }
    char suffix[17];
    std::snprintf(suffix, sizeof(suffix), "%016llx", static_cast<unsigned long long>(random));
    return path.string() + ".tmp-" + std::to_string(static_cast<long long>(::getpid())) + "-" +
           suffix;
}

}  // namespace

bool writeToDescriptor(int fd, std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t written = ::write(fd, bytes.data(), bytes.size());
        if (written < 0) {
            if (errno == EINTR) {
                continue;
            }
            return false;
        }
        bytes.remove_prefix(static_cast<size_t>(written));
    }
    return true;
}

AtomicFileWriter::AtomicFileWriter(std::filesystem::path path) : mPath(std::move(path)) {}

AtomicFileWriter::~AtomicFileWriter() {
    if (mFd >= 0) {
        ::close(mFd);
    }
    if (!mTemporary.empty()) {
        std::error_code ignored;
        std::filesystem::remove(mTemporary, ignored);
    }
}

bool AtomicFileWriter::fail(const std::string& reason, std::string* error) {
    if (!mFailed && error != nullptr) {
        *error = mPath.string() + ": cannot write: " + reason;
    }
    mFailed = true;
    return false;
}

bool AtomicFileWriter::open(std::string* error) {
    mTemporary = temporaryPathFor(mPath);
    // O_EXCL: never truncate a file that happens to have our temporary name.
    mFd = ::open(mTemporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (mFd < 0) {
        mTemporary.clear();
        return fail(std::strerror(errno), error);
    }
    return true;
}

bool AtomicFileWriter::append(std::string_view bytes, std::string* error) {
    if (mFailed || mFd < 0) {
        return fail("the file is not open", error);
    }
    return writeToDescriptor(mFd, bytes) || fail(std::strerror(errno), error);
}

bool AtomicFileWriter::commit(std::string* error) {
    if (mFailed || mFd < 0) {
        return fail("the file is not open", error);
    }
    // fsync before the rename, so that after a crash the target holds either the old or the
    // whole new content, never a renamed but empty file.
    const bool synced = ::fsync(mFd) == 0;
    const int syncErrno = errno;
    const bool closed = ::close(mFd) == 0;
    const int closeErrno = errno;
    mFd = -1;
    if (!synced || !closed) {
        return fail(std::strerror(synced ? closeErrno : syncErrno), error);
    }
    std::error_code renameError;
    std::filesystem::rename(mTemporary, mPath, renameError);
    if (renameError) {
        return fail(renameError.message(), error);
    }
    mTemporary.clear();
    return true;
}

bool writeFileAtomically(const std::filesystem::path& path, std::string_view bytes,
                         std::string* error) {
    AtomicFileWriter writer(path);
    return writer.open(error) && writer.append(bytes, error) && writer.commit(error);
}

}  // namespace morph::io
