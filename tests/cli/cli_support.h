// Running the real vkmorph binary from tests: a fixture with a fresh output directory per test,
// and the check that a failure is exactly one "vkmorph: error:" line with exit status 2.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/morph.h"
#include "io/obj_loader.h"
#include "io/obj_writer.h"

namespace morph::test {

namespace fs = std::filesystem;

struct RunResult {
    int exitCode = -1;
    std::string out;
    std::string err;
};

inline std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

inline std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    return q + "'";
}

class CliTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        mDir = fs::path(VKMORPH_BINARY_DIR) / "test-output" / "cli" /
               (std::string(info->test_suite_name()) + "." + info->name());
        fs::remove_all(mDir);
        fs::create_directories(mDir);
    }

    RunResult run(const std::vector<std::string>& args) { return runWithEnv({}, args); }

    // The same with extra environment for the child only, each "NAME=value" (through env(1), so
    // the test process's own environment stays as it was).
    RunResult runWithEnv(const std::vector<std::string>& environment,
                         const std::vector<std::string>& args) {
        std::string command;
        if (!environment.empty()) {
            command = "env";
            for (const std::string& e : environment) {
                command += " " + quote(e);
            }
            command += " ";
        }
        command += quote(mExe);
        for (const std::string& a : args) {
            command += " " + quote(a);
        }
        const fs::path out = mDir / "stdout.txt";
        const fs::path err = mDir / "stderr.txt";
        command += " >" + quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null";
        const int status = std::system(command.c_str());
        RunResult result;
        result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        result.out = readFile(out);
        result.err = readFile(err);
        return result;
    }

    static std::string asset(const char* name) {
        return (fs::path(VKMORPH_SOURCE_DIR) / "assets" / name).string();
    }

    // Writes an OBJ pose: the positions given, the faces of a 2x2 quad grid (9 vertices).
    fs::path writeGridPose(const char* name, size_t vertexCount, float lift) {
        Mesh mesh;
        for (size_t i = 0; i < vertexCount; ++i) {
            mesh.positions.push_back(glm::vec3(float(i % 3), float(i / 3), lift * float(i)));
        }
        mesh.faceSizes = {4, 4};
        mesh.faceIndices = {0, 1, 4, 3, 1, 2, 5, 4};
        triangulateFaces(mesh);
        computeVertexNormals(mesh);
        const fs::path path = mDir / name;
        std::string error;
        EXPECT_TRUE(io::writeObj(path, mesh, "", &error)) << error;
        return path;
    }

    fs::path mDir;
    // The binary run(): the build's own. In a sanitized build, the tests that repeat renders
    // whose code the sanitized GPU and unit tests already run (the option matrix and the README's
    // examples, once per option and example; the glTF goldens; the framing of the camera tests,
    // whose arithmetic core's tests check sanitized) run the unsanitized build's
    // (VKMORPH_PLAIN_EXE, tests/CMakeLists.txt) instead. Loading, bad input, writers, faults,
    // export and bench stay on the sanitized binary.
    std::string mExe = VKMORPH_EXE;
};

inline void expectOneErrorLine(const RunResult& r, const std::string& needle) {
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("vkmorph: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in " << r.err;
}

}  // namespace morph::test
