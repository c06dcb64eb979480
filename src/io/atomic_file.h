// Writing files so that readers (and users whose run failed) never see a partial file: the data
// goes to a temporary name beside the target, is flushed, then renamed over the target.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace morph::io {

// Writes `bytes` to `path` atomically. On failure removes the temporary file, leaves `path` as it
// was, and sets *error to one line naming the file and the reason.
bool writeFileAtomically(const std::filesystem::path& path, std::string_view bytes,
                         std::string* error);

// Writes all of `bytes` to the open descriptor, retrying short writes and EINTR. False with errno
// set on failure.
bool writeToDescriptor(int fd, std::string_view bytes);

// The same for a file written in pieces (an animation too large to hold in memory): append()
// writes to the temporary file, commit() flushes and renames it over the target. Destroyed
// without a successful commit, it removes the temporary file and leaves the target as it was.
class AtomicFileWriter {
public:
    explicit AtomicFileWriter(std::filesystem::path path);
    ~AtomicFileWriter();
    AtomicFileWriter(const AtomicFileWriter&) = delete;
    AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

    // Creates the temporary file; false with *error naming the target and the reason.
    bool open(std::string* error);
    // After the first failure every call returns false; *error is set once.
    bool append(std::string_view bytes, std::string* error);
    bool commit(std::string* error);

    const std::filesystem::path& path() const { return mPath; }

private:
    bool fail(const std::string& reason, std::string* error);

    std::filesystem::path mPath;
    std::string mTemporary;
    int mFd = -1;
    bool mFailed = false;
};

}  // namespace morph::io
