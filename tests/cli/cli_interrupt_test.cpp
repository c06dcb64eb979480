// Ctrl-C and SIGTERM sent to a real render (app/interrupt.h): the child stops at a frame
// boundary, every frame it kept is a whole PNG numbered from the first, no temporary file is
// left and the unfinished GIF or y4m file is not written, one stderr line says what was kept,
// and the exit status is 128 + the signal (130, 143), as a shell reports a death by it.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <thread>

#include <gtest/gtest.h>

#include "cli/cli_gpu_support.h"
#include "io/image_io.h"

namespace morph::test {
namespace {

// Starts vkmorph with `args`, its stdout and stderr in files; the child's pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
    std::vector<char*> argv;
    std::string exe = VKMORPH_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copies = args;
    for (std::string& a : copies) {
        argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
        const int in = open("/dev/null", O_RDONLY);
        const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || o < 0 || e < 0 || dup2(in, 0) < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0) {
            _exit(127);
        }
        execv(argv[0], argv.data());
        _exit(127);
    }
    return pid;
}

size_t countMatching(const fs::path& dir, const std::string& part) {
    size_t count = 0;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        count += it->path().filename().string().find(part) != std::string::npos ? 1 : 0;
    }
    return count;
}

// Waits up to `seconds` for the child; its wait status, or -1 (then it is killed).
int waitFor(pid_t pid, double seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    while (std::chrono::steady_clock::now() < deadline) {
        if (waitpid(pid, &status, WNOHANG) == pid) {
            return status;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
}

class CliInterruptTest : public CliGpuTest {
protected:
    void interruptRender(int signal, const std::string& sideOutput, const char* sideOption);
};

void CliInterruptTest::interruptRender(int signal, const std::string& sideOutput,
                                       const char* sideOption) {
    const fs::path& dir = mDir;
    const fs::path frames = dir / "frames";
    // Many more frames than the test waits for, so the signal ends the run.
    std::vector<std::string> args = {"render",       asset("blob_neutral.obj"),
                                     "--target",     asset("blob_cube.obj"),
                                     "--frames",     "3000",
                                     "--size",       "32x32",
                                     sideOption,     sideOutput,
                                     "--quiet",      "--out",
                                     frames.string()};
    // Validated once: an interrupted render must tear down as cleanly as a finished one.
    if (signal == SIGINT) {
        args.insert(args.begin(), "--validation");
    }
    const pid_t pid = spawn(args, dir / "stdout.txt", dir / "stderr.txt");
    ASSERT_GT(pid, 0);
    // A few frames written first, so there is something to keep.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (countMatching(frames, ".png") < 3 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_EQ(kill(pid, signal), 0);
    const int status = waitFor(pid, 60.0);
    const std::string err = readFile(dir / "stderr.txt");
    ASSERT_TRUE(status != -1 && WIFEXITED(status)) << "status " << status << ": " << err;
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal) << err;

    // One line naming the signal and the frames kept, 0..n-1 of them.
    const std::string name = signal == SIGINT ? "SIGINT" : "SIGTERM";
    std::smatch match;
    ASSERT_TRUE(std::regex_match(err, match,
                                 std::regex("vkmorph: interrupted by " + name +
                                            ": kept frames 0\\.\\.([0-9]+) \\(([0-9]+) of 3000\\) "
                                            "in [^\n]*; not written: ([^\n]*)\n")))
        << err;
    const uint32_t kept = static_cast<uint32_t>(std::stoul(match[2]));
    EXPECT_EQ(std::stoul(match[1]) + 1, kept);
    EXPECT_EQ(match[3].str(), sideOutput + ", the contact sheet");
    EXPECT_GE(kept, 3u);

    // Exactly the frames it names, each a whole 32x32 PNG; nothing else, nothing temporary.
    EXPECT_EQ(countMatching(frames, ""), kept);
    for (uint32_t f = 0; f < kept; ++f) {
        char file[32];
        std::snprintf(file, sizeof(file), "frame_%04u.png", f);
        std::string error;
        const std::optional<Image> image = io::readPng(frames / file, &error);
        ASSERT_TRUE(image) << file << ": " << error;
        EXPECT_EQ(image->width, 32u);
    }
    EXPECT_EQ(countMatching(dir, ".tmp-"), 0u);
    EXPECT_FALSE(fs::exists(sideOutput));
}

TEST_F(CliInterruptTest, sigintKeepsWholeFramesAndRemovesTheGif) {
    interruptRender(SIGINT, (mDir / "a.gif").string(), "--gif");
}

TEST_F(CliInterruptTest, sigtermKeepsWholeFramesAndRemovesTheVideo) {
    interruptRender(SIGTERM, (mDir / "a.y4m").string(), "--y4m");
}

}  // namespace
}  // namespace morph::test
