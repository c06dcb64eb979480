// Every `build/vkmorph ...` example in README.md and docs/USAGE.md runs, as written, on the
// bundled assets (a line both files give runs once): each
// in a fresh folder that holds `assets` and `tests/data` (links to the repository's), with every
// `build/vkmorph` of the line replaced by the binary under test and --validation added, so a
// validation message fails it.
#include <algorithm>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "cli/cli_gpu_support.h"
#include "cli/xvfb_support.h"

namespace morph::test {
namespace {

// The shell commands of `file` that start with `build/vkmorph `, with backslash continuations
// joined, from its ```sh blocks, appended to `commands` unless already there.
void appendVkmorphCommands(const fs::path& file, std::vector<std::string>& commands) {
    std::ifstream in(file);
    EXPECT_TRUE(in.good()) << file;
    bool inShell = false;
    std::string pending;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("```", 0) == 0) {
            inShell = !inShell && line == "```sh";
            continue;
        }
        if (!inShell) {
            continue;
        }
        if (pending.empty() && line.rfind("build/vkmorph ", 0) != 0) {
            continue;
        }
        const bool continues = !line.empty() && line.back() == '\\';
        pending += continues ? line.substr(0, line.size() - 1) : line;
        if (!continues) {
            if (std::find(commands.begin(), commands.end(), pending) == commands.end()) {
                commands.push_back(pending);
            }
            pending.clear();
        }
    }
}

std::vector<std::string> readmeCommands() {
    std::vector<std::string> commands;
    appendVkmorphCommands(fs::path(VKMORPH_SOURCE_DIR) / "README.md", commands);
    appendVkmorphCommands(fs::path(VKMORPH_SOURCE_DIR) / "docs" / "USAGE.md", commands);
    return commands;
}

using CliReadmeTest = CliGpuTest;

TEST_F(CliReadmeTest, everyVkmorphExampleRunsOnTheBundledAssets) {
    const std::vector<std::string> commands = readmeCommands();
    // `view` examples open a window: they run on an Xvfb server started here, and since they
    // wait for a person to close the window, with --frames 3 added where they give no count.
    std::string xvfbReason;
    const std::unique_ptr<XvfbServer> xvfb = XvfbServer::start(&xvfbReason);
    // README and USAGE have examples for OBJ poses, scenes and glTF, every command and every
    // view option; fewer means the extraction broke.
    ASSERT_GE(commands.size(), 30u);
    size_t index = 0;
    for (const std::string& command : commands) {
        SCOPED_TRACE(command);
        const fs::path dir = mDir / ("example" + std::to_string(index++));
        fs::create_directories(dir);
        fs::create_directory_symlink(fs::path(VKMORPH_SOURCE_DIR) / "assets", dir / "assets");
        // The Khronos samples the README renders are test data (tests/data/gltf, with their
        // licences), not bundled assets.
        fs::create_directories(dir / "tests");
        // Where the README's rendered pictures go (docs/images in the repository).
        fs::create_directories(dir / "docs" / "images");
        fs::create_directory_symlink(fs::path(VKMORPH_SOURCE_DIR) / "tests" / "data",
                                     dir / "tests" / "data");
        // Every call in the line, so an example may chain them (render, then diff the result).
        std::string line = command;
        std::string environment;
        if (line.rfind("build/vkmorph view ", 0) == 0) {
            if (!xvfb) {
                if (inContinuousIntegration()) {
                    ADD_FAILURE() << "CI needs Xvfb for the view examples: " << xvfbReason;
                }
                continue;
            }
            environment = "export DISPLAY=" + xvfb->display() + "; ";
            if (line.find(" --frames ") == std::string::npos) {
                line += " --frames 3";
            }
        }
        const std::string program = "build/vkmorph ";
        // The unsanitized binary in a sanitized build (cli_support.h, mExe).
        const std::string replacement = quote(VKMORPH_PLAIN_EXE) + " --validation ";
        for (size_t at = 0; (at = line.find(program, at)) != std::string::npos;
             at += replacement.size()) {
            line.replace(at, program.size(), replacement);
        }
        const std::string shell =
            // A newline ends the group, since a line may end in a # comment.
            "cd " + quote(dir.string()) + " && { " + environment + line +
            "\n} >stdout.txt 2>stderr.txt";
        const int status = std::system(shell.c_str());
        const std::string err = readFile(dir / "stderr.txt");
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << err;
        EXPECT_EQ(err.find("error"), std::string::npos) << err;
        EXPECT_EQ(err.find("Validation"), std::string::npos) << err;
    }
}

}  // namespace
}  // namespace morph::test
