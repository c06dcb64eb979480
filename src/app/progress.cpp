#include "app/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace morph::app {
namespace {

constexpr int kBarWidth = 24;
constexpr auto kRedrawInterval = std::chrono::milliseconds(100);

std::string minutesAndSeconds(double seconds) {
    const long long total = std::llround(std::max(0.0, seconds));
    char text[32];
    std::snprintf(text, sizeof(text), "%lld:%02lld", total / 60, total % 60);
    return text;
}

}  // namespace

std::string progressText(std::string_view label, uint64_t done, uint64_t total,
                         double elapsedSeconds, std::string_view detail) {
    const double fraction =
        total == 0 ? 1.0 : std::min(1.0, static_cast<double>(done) / static_cast<double>(total));
    const int filled = static_cast<int>(std::lround(fraction * kBarWidth));
    std::string text(label);
    text += " [" + std::string(static_cast<size_t>(filled), '#') +
            std::string(static_cast<size_t>(kBarWidth - filled), '-') + "] ";
    char numbers[128];
    const double rate = elapsedSeconds > 0.0 ? static_cast<double>(done) / elapsedSeconds : 0.0;
    std::snprintf(
        numbers, sizeof(numbers), "%llu/%llu frames  %.1f fps  ETA %s",
        static_cast<unsigned long long>(done), static_cast<unsigned long long>(total), rate,
        rate > 0.0
            ? minutesAndSeconds(static_cast<double>(total - std::min(done, total)) / rate).c_str()
            : "-:--");
    text += numbers;
    if (!detail.empty()) {
        text += "  ";
        text += detail;
    }
    return text;
}

ProgressLine::ProgressLine(std::string label, uint64_t totalFrames, bool quiet)
    : mLabel(std::move(label)),
      mTotal(totalFrames),
      mEnabled(!quiet && isatty(STDERR_FILENO) == 1),
      mStart(std::chrono::steady_clock::now()),
      mLastDraw(mStart) {}

ProgressLine::~ProgressLine() {
    finish();
}

void ProgressLine::advance(uint64_t frames, std::string_view detail) {
    const bool first = mDone == 0;
    mDone += frames;
    if (!mEnabled) {
        return;
    }
    const auto now = std::chrono::steady_clock::now();
    if (first || mDone >= mTotal || now - mLastDraw >= kRedrawInterval) {
        mLastDraw = now;
        draw(detail);
    }
}

void ProgressLine::draw(std::string_view detail) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - mStart).count();
    const std::string text = progressText(mLabel, mDone, mTotal, elapsed, detail);
    std::fprintf(stderr, "\r\033[K%s", text.c_str());
    std::fflush(stderr);
    mShown = true;
}

void ProgressLine::finish() {
    if (mShown) {
        std::fputs("\r\033[K", stderr);
        std::fflush(stderr);
        mShown = false;
    }
}

}  // namespace morph::app
