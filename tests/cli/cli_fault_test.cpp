// Vulkan faults seen from the command line: no device, memory exhaustion, a lost device and a
// missing feature each end the run with exit status 1 and exactly one "vkmorph: error:" line,
// never a signal, and leave no partial or temporary file behind. The faults other than "no
// device" are injected with VKMORPH_FAULT (see src/vk/check.h), so they run on any device.
#include <algorithm>
#include <string>
#include <vector>

#include "cli/cli_gpu_support.h"
#include "io/image_io.h"

namespace morph::test {
namespace {

class CliFaultTest : public CliTest {
protected:
    // Exit 1 (not 2: the input was fine; not 128+N: no crash), one line, the needle in it.
    static void expectCleanFailure(const RunResult& r, const std::string& needle) {
        EXPECT_EQ(r.exitCode, 1) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(r.err.rfind("vkmorph: error: ", 0), 0u) << r.err;
        EXPECT_NE(r.err.find(needle), std::string::npos)
            << "expected '" << needle << "' in " << r.err;
    }

    // Everything in `dir` other than the runner's captured stdout/stderr.
    static std::vector<std::string> outputsIn(const fs::path& dir) {
        std::vector<std::string> names;
        if (!fs::exists(dir)) {
            return names;
        }
        for (const auto& entry : fs::recursive_directory_iterator(dir)) {
            const std::string name = entry.path().filename().string();
            if (entry.is_regular_file() && name != "stdout.txt" && name != "stderr.txt") {
                names.push_back(fs::relative(entry.path(), dir).string());
            }
        }
        std::sort(names.begin(), names.end());
        return names;
    }

    std::vector<std::string> renderScene(const std::string& frames, const fs::path& out) const {
        return {"--validation", "render", asset("default.json"), "--frames", frames, "--size",
                "32x32",        "--out",  out.string()};
    }

    std::vector<std::string> renderStill(const fs::path& out) const {
        return {"--validation",
                "render",
                asset("blob_neutral.obj"),
                "--target",
                asset("blob_cube.obj"),
                "--weights",
                "0.5",
                "--size",
                "32x32",
                "--out",
                out.string()};
    }

    std::vector<std::string> exportVertex(const fs::path& out) const {
        return {"--validation",
                "export",
                asset("blob_neutral.obj"),
                "--target",
                asset("blob_cube.obj"),
                "--weights",
                "0.5",
                "--path",
                "vertex",
                "--out",
                out.string()};
    }
};

// The injected faults other than "no device" need a device to fail on: without one these tests
// skip, as every GPU test does (and fail under VKMORPH_REQUIRE_GPU=1).
class CliDeviceFaultTest : public CliFaultTest {
protected:
    void SetUp() override {
        CliFaultTest::SetUp();
        openContextOrSkip(&mContext);
        // The probe device is not needed while the binary runs; its teardown is checked too.
        EXPECT_EQ(destroyAndCountValidationMessages(mContext), 0u);
    }
    std::unique_ptr<vk::Context> mContext;
};

TEST_F(CliFaultTest, noDeviceFailsWithOneLineForEveryDeviceCommand) {
    // A driver list that names nothing: the loader finds no device at all.
    const std::string noDriver =
        "VK_DRIVER_FILES=" + (mDir / "no_such_driver" / "none.json").string();
    const fs::path still = mDir / "still.png";
    const fs::path anim = mDir / "anim";
    const fs::path mesh = mDir / "morphed.obj";
    const std::vector<std::vector<std::string>> commands = {
        renderStill(still),
        renderScene("3", anim),
        exportVertex(mesh),
        {"--validation", "export", asset("blob_neutral.obj"), "--target", asset("blob_cube.obj"),
         "--weights", "0.5", "--path", "compute", "--out", mesh.string()},
        {"render", asset("blob_neutral.obj"), "--target", asset("blob_cube.obj"), "--weights",
         "0.5", "--size", "32x32", "--out", still.string()},
    };
    for (const std::vector<std::string>& args : commands) {
        SCOPED_TRACE(args[0] + " " + args[1]);
        const RunResult r = runWithEnv({noDriver}, args);
        // The message names the problem and the fix, whichever stage (instance or device
        // enumeration) the loader fails at.
        expectCleanFailure(r, "Vulkan");
        EXPECT_NE(r.err.find("VK_DRIVER_FILES"), std::string::npos) << r.err;
        EXPECT_EQ(outputsIn(mDir), std::vector<std::string>{});
    }
}

TEST_F(CliDeviceFaultTest, allocationFailureIsOutOfMemoryAndWritesNothing) {
    // hierarchy.glb draws several meshes, so it allocates well over 10 times (over 20 on
    // lavapipe): every N below fails inside the render, at a different allocation.
    for (const char* after : {"0", "3", "10"}) {
        SCOPED_TRACE(std::string("alloc-fail-after=") + after);
        const fs::path out = mDir / (std::string("still_") + after + ".png");
        const RunResult r = runWithEnv({std::string("VKMORPH_FAULT=alloc-fail-after=") + after},
                                       {"--validation", "render", asset("gltf/hierarchy.glb"),
                                        "--time", "0", "--size", "32x32", "--out", out.string()});
        expectCleanFailure(r, "Vulkan: out of memory");
        EXPECT_NE(r.err.find("VK_ERROR_OUT_OF_DEVICE_MEMORY"), std::string::npos) << r.err;
        EXPECT_EQ(outputsIn(mDir), std::vector<std::string>{});
    }
}

TEST_F(CliDeviceFaultTest, allocationFailureDuringAnimationLeavesNoFiles) {
    const fs::path out = mDir / "anim";
    const RunResult r = runWithEnv({"VKMORPH_FAULT=alloc-fail-after=3"}, renderScene("3", out));
    expectCleanFailure(r, "out of memory");
    // prepareOutput creates the folder before the device is opened; it must stay empty.
    EXPECT_EQ(outputsIn(mDir), std::vector<std::string>{});
}

TEST_F(CliDeviceFaultTest, deviceLostMidAnimationKeepsCompleteFramesOnly) {
    constexpr int kFrames = 5;
    // Several points of loss, so that on any device some land during the uploads and some
    // between frames: the guarantees below hold at every one of them.
    for (const char* after : {"0", "1", "2", "3", "4"}) {
        SCOPED_TRACE(std::string("device-lost-after=") + after);
        const fs::path out = mDir / (std::string("anim_") + after);
        const RunResult r = runWithEnv({std::string("VKMORPH_FAULT=device-lost-after=") + after},
                                       renderScene(std::to_string(kFrames), out));
        expectCleanFailure(r, "Vulkan: the device was lost");
        EXPECT_NE(r.err.find("VK_ERROR_DEVICE_LOST"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out / "contact_sheet.png"));
        // What is there is a prefix of the frames, each one a complete, decodable PNG.
        const std::vector<std::string> files = outputsIn(out);
        EXPECT_LT(files.size(), size_t{kFrames}) << "the loss came after the last frame";
        for (size_t i = 0; i < files.size(); ++i) {
            char expected[32];
            std::snprintf(expected, sizeof(expected), "frame_%04zu.png", i);
            EXPECT_EQ(files[i], expected);
            std::string error;
            const std::optional<Image> frame = io::readPng(out / files[i], &error);
            ASSERT_TRUE(frame) << error;
            EXPECT_EQ(frame->width, 32u);
            EXPECT_EQ(frame->height, 32u);
        }
    }
}

TEST_F(CliDeviceFaultTest, missingVertexStoresFailsVertexExportClearly) {
    const fs::path out = mDir / "morphed.obj";
    const RunResult r = runWithEnv({"VKMORPH_FAULT=no-vertex-stores"}, exportVertex(out));
    expectCleanFailure(r, "lacks vertexPipelineStoresAndAtomics");
    EXPECT_NE(r.err.find("--path compute"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(outputsIn(mDir), std::vector<std::string>{});

    // The compute path needs no such feature: the same export still works, validated.
    std::vector<std::string> compute = exportVertex(out);
    std::replace(compute.begin(), compute.end(), std::string("vertex"), std::string("compute"));
    const RunResult ok = runWithEnv({"VKMORPH_FAULT=no-vertex-stores"}, compute);
    EXPECT_EQ(ok.exitCode, 0) << ok.err;
    EXPECT_TRUE(fs::exists(out));
}

// A Vulkan object left alive is reported by the validation layer only at vkDestroyDevice, after
// the frames are written: --validation must still fail the command, for a still, an animation
// and an export alike.
TEST_F(CliDeviceFaultTest, validationMessagesAtTeardownFailTheCommand) {
    const fs::path still = mDir / "still.png";
    std::vector<std::string> commands[] = {renderStill(still), renderScene("2", mDir / "anim"),
                                           exportVertex(mDir / "morphed.obj")};
    for (std::vector<std::string>& args : commands) {
        SCOPED_TRACE(args[1]);
        const RunResult leaked = runWithEnv({"VKMORPH_FAULT=leak-buffer"}, args);
        EXPECT_EQ(leaked.exitCode, 1) << leaked.err;
        EXPECT_NE(leaked.err.find("VUID-vkDestroyDevice-device-00378"), std::string::npos)
            << leaked.err;
        EXPECT_NE(leaked.err.find("validation message(s) reported, teardown included"),
                  std::string::npos)
            << leaked.err;
        // The same command without the planted leak passes: the failure is the leak's. An
        // animation replaces the frames the leaking run left (--overwrite).
        if (std::find(args.begin(), args.end(), "--frames") != args.end()) {
            args.push_back("--overwrite");
        }
        const RunResult clean = run(args);
        EXPECT_EQ(clean.exitCode, 0) << clean.err;
    }
}

}  // namespace
}  // namespace morph::test
