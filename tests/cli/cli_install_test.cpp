// `cmake --install` into a temporary prefix, then the installed vkmorph run from a folder
// outside the source and build trees, on a copy of an asset: it renders and diffs, so it needs
// nothing the trees hold. Its man page is the help texts; `cpack -G DEB` packs the same files
// with the runtime libraries as dependencies. Nothing is rebuilt: installing copies the binary
// the suite already built.
#include <sstream>

#include <gtest/gtest.h>

#include "cli/cli_gpu_support.h"

namespace morph::test {
namespace {

using CliInstallTest = CliGpuTest;

// Runs a shell command in `dir`, its output in dir/log.txt; the exit status.
int shell(const fs::path& dir, const std::string& command, std::string* log) {
    const fs::path logPath = dir / "log.txt";
    const int status = std::system(("cd " + quote(dir.string()) + " && { " + command + "\n} >" +
                                    quote(logPath.string()) + " 2>&1")
                                       .c_str());
    *log = readFile(logPath);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST_F(CliInstallTest, installedCopyRendersAndDiffsFromAnotherFolder) {
    const fs::path prefix = mDir / "prefix";
    std::string log;
    ASSERT_EQ(shell(mDir,
                    quote(VKMORPH_CMAKE) + " --install " + quote(VKMORPH_BINARY_DIR) +
                        " --prefix " + quote(prefix.string()),
                    &log),
              0)
        << log;
    const fs::path installed = prefix / "bin" / "vkmorph";
    ASSERT_TRUE(fs::exists(installed)) << log;
    // The man page holds every command's help, as the program prints it.
    const std::string man = readFile(prefix / "share" / "man" / "man1" / "vkmorph.1");
    EXPECT_EQ(man.rfind(".TH VKMORPH 1", 0), 0u) << man.substr(0, 200);
    for (const char* command : {"render", "export", "info", "plan", "view", "diff", "bench"}) {
        EXPECT_NE(man.find(std::string(".SS ") + command + "\n"), std::string::npos) << command;
    }
    EXPECT_NE(man.find("Usage: vkmorph render"), std::string::npos);

    // Elsewhere, with the asset copied next to it: the source tree is not in reach.
    const fs::path elsewhere = mDir / "elsewhere";
    fs::create_directories(elsewhere);
    fs::copy_file(asset("blob_neutral.obj"), elsewhere / "blob.obj");
    ASSERT_EQ(shell(elsewhere,
                    quote(installed.string()) +
                        " --validation render blob.obj --size 32x32 --out a.png && " +
                        quote(installed.string()) + " diff a.png a.png",
                    &log),
              0)
        << log;
    EXPECT_NE(log.find("wrote a.png"), std::string::npos) << log;
    EXPECT_TRUE(fs::exists(elsewhere / "a.png"));
}

TEST_F(CliInstallTest, debianPackageDependsOnTheRuntimeLibraries) {
    std::string log;
    if (shell(mDir, "command -v dpkg-deb && command -v dpkg-shlibdeps", &log) != 0) {
        GTEST_SKIP() << "not a Debian system: " << log;
    }
    ASSERT_EQ(shell(mDir,
                    quote(VKMORPH_CPACK) + " -G DEB --config " +
                        quote((fs::path(VKMORPH_BINARY_DIR) / "CPackConfig.cmake").string()) +
                        " -B " + quote(mDir.string()),
                    &log),
              0)
        << log;
    fs::path deb;
    for (const fs::directory_entry& entry : fs::directory_iterator(mDir)) {
        if (entry.path().extension() == ".deb") {
            deb = entry.path();
        }
    }
    ASSERT_FALSE(deb.empty()) << log;
    ASSERT_EQ(shell(mDir, "dpkg-deb -f " + quote(deb.string()) + " Depends", &log), 0) << log;
    // What the binary links: the Vulkan loader, PNG's zlib, giflib, GLFW for the window, the C
    // and C++ runtimes; never a -dev package.
    for (const char* package :
         {"libvulkan1", "zlib1g", "libgif7", "libglfw3", "libc6", "libstdc++6"}) {
        EXPECT_NE(log.find(package), std::string::npos) << package << " in " << log;
    }
    EXPECT_EQ(log.find("-dev"), std::string::npos) << log;
    ASSERT_EQ(shell(mDir, "dpkg-deb -c " + quote(deb.string()), &log), 0) << log;
    EXPECT_NE(log.find("./usr/bin/vkmorph"), std::string::npos) << log;
    EXPECT_NE(log.find("./usr/share/man/man1/vkmorph.1"), std::string::npos) << log;
}

}  // namespace
}  // namespace morph::test
