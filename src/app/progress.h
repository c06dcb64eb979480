// The one-line progress bar of long renders and benches, on stderr, only for a person watching
// a terminal: frames done of the total, the rate so far, and the time left at that rate.
//     render [##########--------------]  96/240 frames  23.4 fps  ETA 0:06  <detail>
// It rewrites itself in place ("\r", then erase to the end of the line) at most 10 times a
// second (and always for the first and the last frame), and erases itself when done, so the
// lines printed after it start clean. Silent when stderr is not a terminal and with --quiet.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace morph::app {

class ProgressLine {
public:
    ProgressLine(std::string label, uint64_t totalFrames, bool quiet);
    ~ProgressLine();
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    // Adds `frames` to the frames done; detail, when given, follows the numbers.
    void advance(uint64_t frames, std::string_view detail = {});
    // Erases the line (once); the destructor does it too.
    void finish();

    bool enabled() const { return mEnabled; }

private:
    void draw(std::string_view detail);

    std::string mLabel;
    uint64_t mTotal;
    uint64_t mDone = 0;
    bool mEnabled;
    bool mShown = false;
    std::chrono::steady_clock::time_point mStart;
    std::chrono::steady_clock::time_point mLastDraw;
};

// The text of the line at `done` of `total` frames after `elapsedSeconds` (without "\r" and the
// erase): what ProgressLine draws.
std::string progressText(std::string_view label, uint64_t done, uint64_t total,
                         double elapsedSeconds, std::string_view detail);

}  // namespace morph::app
