// `render --frames` outputs through the real binary with --validation: frames written by the
// worker threads equal the single-threaded encoding, --frame-range slices add up to the whole
// render byte for byte, stale frames are refused or removed, --gif and --y4m decode to the right
// frames, size and rate, and the progress line shows on a terminal only.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>

#include <gtest/gtest.h>

#include "cli/cli_gpu_support.h"
#include "gif_decode.h"
#include "io/image_io.h"

namespace morph::test {
namespace {

// A small, cheap sequence of the bundled default scene (24 frames per second).
std::vector<std::string> sceneRender(const std::string& scene, const fs::path& out,
                                     const char* frames = "6") {
    return {"--validation", "render", scene,       "--frames", frames,
            "--size",       "32x24",  "--no-msaa", "--out",    out.string()};
}

std::vector<std::string> plus(std::vector<std::string> args, const std::vector<std::string>& more) {
    args.insert(args.end(), more.begin(), more.end());
    return args;
}

// frame_NNNN.png name -> file bytes.
std::map<std::string, std::string> framesIn(const fs::path& dir) {
    std::map<std::string, std::string> frames;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("frame_", 0) == 0) {
            frames[name] = readFile(entry.path());
        }
    }
    return frames;
}

class CliOutputTest : public CliGpuTest {
protected:
    std::string scene() const { return asset("default.json"); }

    // Runs vkmorph with stderr on a pseudo-terminal (and stdout discarded); returns what the
    // terminal received and sets *exitCode.
    std::string runOnTerminal(const std::vector<std::string>& args, int* exitCode) {
        const int master = posix_openpt(O_RDWR | O_NOCTTY);
        EXPECT_GE(master, 0) << std::strerror(errno);
        if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
            return "";
        }
        const std::string slaveName = ptsname(master);
        const pid_t child = fork();
        if (child == 0) {
            const int slave = open(slaveName.c_str(), O_RDWR);
            const int null = open("/dev/null", O_RDWR);
            if (slave < 0 || null < 0) {
                _exit(127);
            }
            dup2(null, STDIN_FILENO);
            dup2(null, STDOUT_FILENO);
            dup2(slave, STDERR_FILENO);
            close(master);
            setenv("VKMORPH_BENCH_TRIAD_MIB", "16", 1);  // bench's bandwidth triad, kept small
            std::vector<char*> argv;
            std::string exe = VKMORPH_EXE;
            argv.push_back(exe.data());
            std::vector<std::string> copies = args;
            for (std::string& a : copies) {
                argv.push_back(a.data());
            }
            argv.push_back(nullptr);
            execv(exe.c_str(), argv.data());
            _exit(127);
        }
        std::string received;
        char buffer[4096];
        for (;;) {
            const ssize_t n = read(master, buffer, sizeof(buffer));
            if (n > 0) {
                received.append(buffer, static_cast<size_t>(n));
            } else if (n < 0 && errno == EINTR) {
                continue;
            } else {
                break;  // EIO: the child closed the terminal's last descriptor
            }
        }
        close(master);
        int status = 0;
        waitpid(child, &status, 0);
        *exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return received;
    }
};

TEST_F(CliOutputTest, threadedFramesAreTheSingleThreadedEncodingOfTheirPixels) {
    for (const char* level : {"6", "0", "9"}) {
        SCOPED_TRACE(level);
        const fs::path out = mDir / (std::string("level") + level);
        const RunResult r = run(plus(sceneRender(scene(), out), {"--png-compression", level}));
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const std::map<std::string, std::string> frames = framesIn(out);
        ASSERT_EQ(frames.size(), 6u);
        for (const auto& [name, bytes] : frames) {
            std::string error;
            const std::optional<Image> image = io::readPng(out / name, &error);
            ASSERT_TRUE(image) << error;
            const std::optional<std::string> single =
                io::encodePng(*image, std::atoi(level), &error);
            ASSERT_TRUE(single) << error;
            EXPECT_EQ(bytes, *single) << name;
        }
    }
    EXPECT_LT(fs::file_size(mDir / "level9" / "frame_0000.png"),
              fs::file_size(mDir / "level0" / "frame_0000.png"));
}

TEST_F(CliOutputTest, frameRangeSlicesConcatenateToTheWholeRender) {
    const RunResult whole = run(sceneRender(scene(), mDir / "whole", "7"));
    ASSERT_EQ(whole.exitCode, 0) << whole.err;
    const fs::path sliced = mDir / "sliced";
    for (const char* range : {"0:3", "3:4", "4:7"}) {
        const RunResult r = run(plus(sceneRender(scene(), sliced, "7"), {"--frame-range", range}));
        ASSERT_EQ(r.exitCode, 0) << range << ": " << r.err;
    }
    const std::map<std::string, std::string> expected = framesIn(mDir / "whole");
    ASSERT_EQ(expected.size(), 7u);
    EXPECT_EQ(framesIn(sliced), expected);
    // A slice writes only its frames: the sequence's contact sheet is the whole render's.
    EXPECT_TRUE(fs::exists(mDir / "whole" / "contact_sheet.png"));
    EXPECT_FALSE(fs::exists(sliced / "contact_sheet.png"));

    const fs::path one = mDir / "one";
    const RunResult r = run(plus(sceneRender(scene(), one, "7"), {"--frame-range", "5:6"}));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(
        framesIn(one),
        (std::map<std::string, std::string>{{"frame_0005.png", expected.at("frame_0005.png")}}));
}

TEST_F(CliOutputTest, staleFramesAreRefusedWithoutOverwriteAndRemovedWithIt) {
    const fs::path out = mDir / "frames";
    ASSERT_EQ(run(sceneRender(scene(), out, "6")).exitCode, 0);
    const std::map<std::string, std::string> six = framesIn(out);
    ASSERT_EQ(six.size(), 6u);

    const RunResult refused = run(sceneRender(scene(), out, "3"));
    expectOneErrorLine(refused, "--overwrite");
    EXPECT_NE(refused.err.find("frame_0000.png .. frame_0005.png"), std::string::npos)
        << refused.err;
    EXPECT_EQ(framesIn(out), six);  // nothing written, nothing removed

    const RunResult overwritten = run(plus(sceneRender(scene(), out, "3"), {"--overwrite"}));
    ASSERT_EQ(overwritten.exitCode, 0) << overwritten.err;
    const std::map<std::string, std::string> three = framesIn(out);
    EXPECT_EQ(three.size(), 3u);
    EXPECT_TRUE(three.count("frame_0002.png"));
    EXPECT_FALSE(fs::exists(out / "frame_0003.png"));

    // A slice keeps the other slices' frames of its sequence, but not its own old ones nor those
    // numbered past the sequence.
    const fs::path shared = mDir / "shared";
    ASSERT_EQ(run(sceneRender(scene(), shared, "10")).exitCode, 0);
    const std::map<std::string, std::string> ten = framesIn(shared);
    const RunResult slice = run(plus(sceneRender(scene(), shared, "6"), {"--frame-range", "0:3"}));
    expectOneErrorLine(slice, "--overwrite");
    const RunResult cleared =
        run(plus(sceneRender(scene(), shared, "6"), {"--frame-range", "0:3", "--overwrite"}));
    ASSERT_EQ(cleared.exitCode, 0) << cleared.err;
    const std::map<std::string, std::string> left = framesIn(shared);
    EXPECT_EQ(left.size(), 6u);
    EXPECT_FALSE(fs::exists(shared / "frame_0006.png"));
    EXPECT_EQ(left.at("frame_0004.png"), ten.at("frame_0004.png"));  // another slice's, kept
    // Its own frames are this sequence's (6 frames over the loop, not 10).
    EXPECT_NE(left.at("frame_0001.png"), ten.at("frame_0001.png"));
}

TEST_F(CliOutputTest, gifDecodesToTheFramesSizeAndRate) {
    const fs::path gif = mDir / "anim.gif";
    const RunResult r = run(plus(sceneRender(scene(), mDir / "frames"), {"--gif", gif.string()}));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const DecodedGif decoded = decodeGif(gif);
    EXPECT_EQ(decoded.width, 32);
    EXPECT_EQ(decoded.height, 24);
    ASSERT_EQ(decoded.frames.size(), 6u);
    EXPECT_TRUE(decoded.loopsForever);
    // default.json plays at 24 frames per second: 6 frames last 25 cs, each 4 or 5.
    int total = 0;
    for (int delay : decoded.delays) {
        EXPECT_TRUE(delay == 4 || delay == 5) << delay;
        total += delay;
    }
    EXPECT_EQ(total, 25);
    // Each GIF frame is its PNG frame through a 256-colour palette: close, not equal.
    std::string error;
    const std::optional<Image> first = io::readPng(mDir / "frames" / "frame_0000.png", &error);
    ASSERT_TRUE(first) << error;
    const std::optional<io::ImageComparison> comparison =
        io::compareImages(*first, decoded.frames[0], 24);
    ASSERT_TRUE(comparison);
    EXPECT_LT(comparison->differingFraction, 0.01) << io::describeComparison(*comparison, 24);

    const RunResult fps = run(plus(sceneRender(scene(), mDir / "fps"),
                                   {"--gif", (mDir / "fps.gif").string(), "--fps", "20"}));
    ASSERT_EQ(fps.exitCode, 0) << fps.err;
    EXPECT_EQ(decodeGif(mDir / "fps.gif").delays, std::vector<int>(6, 5));
}

TEST_F(CliOutputTest, y4mHeaderAndFramesToAFileAndToStandardOutput) {
    const fs::path y4m = mDir / "video.y4m";
    const RunResult r =
        run(plus(sceneRender(scene(), mDir / "frames"), {"--y4m", y4m.string(), "--fps", "30"}));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string bytes = readFile(y4m);
    const std::string header = "YUV4MPEG2 W32 H24 F30:1 Ip A1:1 C420jpeg\n";
    ASSERT_EQ(bytes.substr(0, header.size()), header);
    const size_t frameBytes = 6 + 32 * 24 + 2 * 16 * 12;
    ASSERT_EQ(bytes.size(), header.size() + 6 * frameBytes);
    for (size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(bytes.substr(header.size() + i * frameBytes, 6), "FRAME\n") << i;
    }

    // Where ffmpeg is installed (not a dependency), its reader agrees on the stream.
    if (std::system("command -v ffprobe >/dev/null 2>&1") == 0) {
        const fs::path probe = mDir / "probe.txt";
        const std::string command =
            "ffprobe -v error -count_frames -show_entries "
            "stream=width,height,pix_fmt,r_frame_rate,nb_read_frames -of default=nw=1 " +
            quote(y4m.string()) + " >" + quote(probe.string());
        ASSERT_EQ(std::system(command.c_str()), 0);
        EXPECT_EQ(readFile(probe),
                  "width=32\nheight=24\npix_fmt=yuv420p\nr_frame_rate=30/1\nnb_read_frames=6\n");
    }

    // "-": the same stream on standard output, the summary on stderr.
    const RunResult piped = run(
        plus(sceneRender(scene(), mDir / "piped"), {"--y4m", "-", "--fps", "30", "--no-frames"}));
    ASSERT_EQ(piped.exitCode, 0) << piped.err;
    EXPECT_EQ(piped.out, bytes);
    EXPECT_NE(piped.err.find("y4m video on standard output"), std::string::npos) << piped.err;
}

TEST_F(CliOutputTest, noFramesWritesOnlyTheAnimatedOutputsAndTheSheet) {
    const fs::path out = mDir / "frames";
    const RunResult r =
        run(plus(sceneRender(scene(), out), {"--no-frames", "--gif", (mDir / "a.gif").string()}));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(framesIn(out).empty());
    EXPECT_TRUE(fs::exists(out / "contact_sheet.png"));
    EXPECT_EQ(decodeGif(mDir / "a.gif").frames.size(), 6u);
}

TEST_F(CliOutputTest, progressLineOnATerminalOnlyAndNotWithQuiet) {
    int exitCode = -1;
    const std::string terminal = runOnTerminal(sceneRender(scene(), mDir / "tty"), &exitCode);
    EXPECT_EQ(exitCode, 0) << terminal;
    EXPECT_NE(terminal.find("render ["), std::string::npos) << terminal;
    EXPECT_NE(terminal.find("6/6 frames"), std::string::npos) << terminal;
    EXPECT_NE(terminal.find(" fps"), std::string::npos) << terminal;
    EXPECT_NE(terminal.find("ETA "), std::string::npos) << terminal;

    const std::string quiet =
        runOnTerminal(plus(sceneRender(scene(), mDir / "quiet"), {"--quiet"}), &exitCode);
    EXPECT_EQ(exitCode, 0) << quiet;
    EXPECT_EQ(quiet.find("frames"), std::string::npos) << quiet;

    // Not a terminal (the test's pipe to a file): no progress line.
    const RunResult piped = run(sceneRender(scene(), mDir / "pipe"));
    ASSERT_EQ(piped.exitCode, 0) << piped.err;
    EXPECT_TRUE(piped.err.empty()) << piped.err;

    const std::vector<std::string> bench = {"--validation",
                                            "bench",
                                            asset("blob_neutral.obj"),
                                            "--target",
                                            asset("blob_cube.obj"),
                                            "--frames",
                                            "2",
                                            "--repeat",
                                            "1",
                                            "--paths",
                                            "cpu"};
    const std::string benchTerminal = runOnTerminal(bench, &exitCode);
    EXPECT_EQ(exitCode, 0) << benchTerminal;
    EXPECT_NE(benchTerminal.find("bench ["), std::string::npos) << benchTerminal;
    EXPECT_NE(benchTerminal.find(" fps"), std::string::npos) << benchTerminal;
    EXPECT_EQ(runOnTerminal(plus(bench, {"--quiet"}), &exitCode).find("bench ["),
              std::string::npos);
    const RunResult benchPiped = run(bench);
    EXPECT_EQ(benchPiped.exitCode, 0) << benchPiped.err;
    EXPECT_EQ(benchPiped.err.find("bench ["), std::string::npos) << benchPiped.err;
}

TEST_F(CliOutputTest, badOutputOptionsAreOneLineUsageErrors) {
    const fs::path out = mDir / "frames";
    const std::vector<std::string> still = {
        "render", scene(), "--time", "0.5",
        "--size", "16x16", "--out",  (mDir / "still.png").string()};
    const struct {
        std::vector<std::string> args;
        const char* needle;
    } cases[] = {
        {plus(sceneRender(scene(), out), {"--png-compression", "10"}), "--png-compression"},
        {plus(sceneRender(scene(), out), {"--png-compression", "x"}), "--png-compression"},
        {plus(still, {"--gif", (mDir / "a.gif").string()}), "--gif applies to animations"},
        {plus(still, {"--y4m", "-"}), "--y4m applies to animations"},
        {plus(still, {"--frame-range", "0:1"}), "--frame-range applies to animations"},
        {plus(still, {"--no-frames"}), "--no-frames"},
        {plus(still, {"--overwrite"}), "--overwrite"},
        {plus(sceneRender(scene(), out), {"--gif", (mDir / "a.png").string()}), "FILE.gif"},
        {plus(sceneRender(scene(), out), {"--y4m", (mDir / "a.mp4").string()}), "FILE.y4m"},
        {plus(sceneRender(scene(), out), {"--fps", "12"}), "--fps"},
        {plus(sceneRender(scene(), out), {"--gif", (mDir / "a.gif").string(), "--fps", "0"}),
         "--fps"},
        {plus(sceneRender(scene(), out), {"--frame-range", "4:2"}), "A < B <= --frames (6)"},
        {plus(sceneRender(scene(), out), {"--frame-range", "0:7"}), "A < B <= --frames (6)"},
        {plus(sceneRender(scene(), out), {"--frame-range", "3"}), "expected A:B"},
        {plus(sceneRender(scene(), out), {"--frame-range", "0:3", "--no-frames"}),
         "writes nothing"},
        {{"bench", "--frame-range", "0:1"}, "--frame-range"},
        {{"plan", scene(), "--frames", "3", "--gif", "a.gif"}, "--gif"},
    };
    for (const auto& c : cases) {
        std::string joined;
        for (const std::string& a : c.args) {
            joined += a + " ";
        }
        SCOPED_TRACE(joined);
        expectOneErrorLine(run(c.args), c.needle);
        EXPECT_FALSE(fs::exists(out / "frame_0000.png"));
        EXPECT_FALSE(fs::exists(mDir / "a.gif"));
    }
}

}  // namespace
}  // namespace morph::test
