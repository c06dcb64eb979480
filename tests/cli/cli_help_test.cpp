// What a user reads before anything runs: --help wrapped to the terminal (80 columns when it is
// not one), every usage error ending with the help of the command it is about, the short options,
// and the one finiteness check of every floating-point option. None of it needs a device.
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>

#include <gtest/gtest.h>

#include "cli/cli_support.h"

namespace morph::test {
namespace {

const char* const kCommands[] = {"", "render", "export", "info", "plan", "view", "diff", "bench"};

// The longest line of `text`, carriage returns (a terminal's) left out.
size_t longestLine(const std::string& text) {
    size_t longest = 0;
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        end = end == std::string::npos ? text.size() : end;
        size_t length = end - start;
        if (length > 0 && text[end - 1] == '\r') {
            --length;
        }
        longest = std::max(longest, length);
        start = end + 1;
    }
    return longest;
}

// Runs `vkmorph args` with its standard output on a terminal `columns` wide; what it printed.
std::string runOnTerminal(const std::vector<std::string>& args, unsigned short columns) {
    winsize size{};
    size.ws_row = 50;
    size.ws_col = columns;
    int master = -1;
    const pid_t pid = forkpty(&master, nullptr, nullptr, &size);
    if (pid == 0) {
        std::vector<char*> argv;
        argv.push_back(const_cast<char*>(VKMORPH_EXE));
        for (const std::string& a : args) {
            argv.push_back(const_cast<char*>(a.c_str()));
        }
        argv.push_back(nullptr);
        execv(VKMORPH_EXE, argv.data());
        _exit(127);
    }
    std::string out;
    if (pid < 0) {
        return out;
    }
    char buffer[4096];
    while (true) {
        const ssize_t n = read(master, buffer, sizeof(buffer));
        if (n <= 0) {
            break;  // EIO once the child has closed the terminal
        }
        out.append(buffer, static_cast<size_t>(n));
    }
    close(master);
    int status = 0;
    waitpid(pid, &status, 0);
    return out;
}

TEST_F(CliTest, helpIsWrappedToEightyColumnsWhenNotATerminal) {
    for (const char* command : kCommands) {
        SCOPED_TRACE(command);
        std::vector<std::string> args;
        if (*command != '\0') {
            args.push_back(command);
        }
        args.push_back("--help");
        const RunResult r = run(args);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_LE(longestLine(r.out), 80u) << r.out;
        // Wrapped, not cut: every option is still listed, and its text continues under it.
        if (std::string(command) == "render") {
            EXPECT_NE(r.out.find("  -o,--out FILE.png|DIR"), std::string::npos) << r.out;
            EXPECT_NE(r.out.find("--tone-map"), std::string::npos) << r.out;
            EXPECT_NE(r.out.find("\n                              about the up axis (0 looks"),
                      std::string::npos)
                << r.out;
        }
    }
}

TEST_F(CliTest, helpIsWrappedToTheTerminalsWidth) {
    const std::string text = runOnTerminal({"render", "--help"}, 60);
    EXPECT_NE(text.find("Usage: vkmorph render"), std::string::npos) << text;
    EXPECT_LE(longestLine(text), 60u) << text;
    // The width is the terminal's, not a narrower fixed one.
    EXPECT_GE(longestLine(text), 55u) << text;
    const std::string wide = runOnTerminal({"render", "--help"}, 120);
    EXPECT_LE(longestLine(wide), 120u);
    EXPECT_GT(longestLine(wide), 100u) << wide;
}

// A usage error says where its options are explained: the help of the command it is about.
TEST_F(CliTest, usageErrorsEndWithTheCommandsHelp) {
    const std::string n = asset("blob_neutral.obj");
    const std::string png = (mDir / "x.png").string();
    struct Case {
        std::vector<std::string> args;
        std::string ending;
    };
    const std::vector<Case> cases = {
        {{"render", n, "--frobnicate", "--out", png}, "(see vkmorph render --help)"},
        {{"render", n, "--size", "0x5", "--out", png}, "(see vkmorph render --help)"},
        {{"export", n}, "(see vkmorph export --help)"},
        {{"--gpu", "0", "info", n, "--frames", "x"}, "(see vkmorph info --help)"},
        {{"diff", png}, "(see vkmorph diff --help)"},
        {{"bench", "--vertices", "0"}, "(see vkmorph bench --help)"},
        {{"frobnicate"}, "(see vkmorph --help)"},
        {{"--gpu", "x"}, "(see vkmorph --help)"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.args.front() + " " + c.args.back());
        const RunResult r = run(c.args);
        expectOneErrorLine(r, c.ending);
        ASSERT_GE(r.err.size(), c.ending.size() + 1);
        EXPECT_EQ(r.err.substr(r.err.size() - c.ending.size() - 1), c.ending + "\n") << r.err;
    }
}

TEST_F(CliTest, shortOptionsAreOutAndQuiet) {
    const RunResult help = run({"bench", "--help"});
    EXPECT_NE(help.out.find("  -q,--quiet"), std::string::npos) << help.out;
    for (const char* command : {"render", "export", "diff"}) {
        const RunResult r = run({command, "--help"});
        EXPECT_NE(r.out.find("  -o,--out"), std::string::npos) << command << "\n" << r.out;
    }
    // diff needs no device: -o writes its heat map.
    const std::string golden =
        (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "golden" / "default" / "cube_256x256.png")
            .string();
    const fs::path heat = mDir / "heat.png";
    const RunResult diff = run({"diff", golden, golden, "-o", heat.string()});
    EXPECT_EQ(diff.exitCode, 0) << diff.err;
    EXPECT_TRUE(fs::exists(heat));
}

// Every floating-point option refuses NaN and infinities with one line naming it, before its
// own range check or any file is read (so the files named here need not exist).
TEST_F(CliTest, everyFloatingPointOptionRefusesNonFiniteValues) {
    const std::string in = (mDir / "in.obj").string();
    const std::string png = (mDir / "x.png").string();
    const std::string dir = (mDir / "frames").string();
    struct Case {
        std::vector<std::string> args;  // the value goes last
        std::vector<std::string> values;
    };
    const std::vector<std::string> doubles = {"nan", "inf", "-inf", "NaN", "1e999"};
    // A float option also refuses what is finite as a double only.
    const std::vector<std::string> floats = {"nan", "-inf", "1e39"};
    const std::vector<Case> cases = {
        {{"render", in, "--out", png, "--time"}, doubles},
        {{"export", in, "--out", "x.obj", "--time"}, doubles},
        {{"info", in, "--time"}, doubles},
        {{"view", in, "--time"}, doubles},
        {{"bench", in, "--time"}, doubles},
        {{"render", in, "--frames", "2", "--out", dir, "--period"}, doubles},
        {{"plan", in, "--frames", "2", "--period"}, doubles},
        {{"render", in, "--frames", "2", "--gif", "a.gif", "--out", dir, "--fps"}, doubles},
        {{"diff", png, png, "--max-fraction"}, doubles},
        {{"render", in, "--out", png, "--fov"}, floats},
        {{"view", in, "--fov"}, floats},
        {{"render", in, "--out", png, "--exposure"}, floats},
        {{"view", in, "--exposure"}, floats},
    };
    for (const Case& c : cases) {
        for (const std::string& value : c.values) {
            std::vector<std::string> args = c.args;
            args.push_back(value);
            SCOPED_TRACE(args.front() + " " + c.args.back() + " " + value);
            expectOneErrorLine(run(args),
                               c.args.back() + ": '" + value + "' is not a finite number");
        }
    }
}

}  // namespace
}  // namespace morph::test
