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

bool writeAll(int fd, std::string_view bytes) {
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

}  // namespace

bool writeFileAtomically(const std::filesystem::path& path, std::string_view bytes,
                         std::string* error) {
    auto fail = [&](const std::string& reason) {
        if (error != nullptr) {
            *error = path.string() + ": cannot write: " + reason;
        }
        return false;
    };
    const std::string temporary = temporaryPathFor(path);
    // O_EXCL: never truncate a file that happens to have our temporary name.
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        return fail(std::strerror(errno));
    }
    // fsync before the rename, so that after a crash the target holds either the old or the
    // whole new content, never a renamed but empty file.
    bool ok = writeAll(fd, bytes) && ::fsync(fd) == 0;
    int savedErrno = ok ? 0 : errno;
    if (::close(fd) != 0 && ok) {
        ok = false;
        savedErrno = errno;
    }
    std::error_code ignored;
    if (!ok) {
        std::filesystem::remove(temporary, ignored);
        return fail(std::strerror(savedErrno));
    }
    std::error_code renameError;
    std::filesystem::rename(temporary, path, renameError);
    if (renameError) {
        std::filesystem::remove(temporary, ignored);
        return fail(renameError.message());
    }
    return true;
}

}  // namespace morph::io
