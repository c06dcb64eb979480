// The state behind `vkmorph view`'s window, shared by the loop (viewer.cpp) and the panel and the
// summary line (viewer_panel.cpp). Internal to app/view.
#pragma once

#include <algorithm>
#include <array>
#include <iterator>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/command_support.h"
#include "app/view/orbit_camera.h"
#include "app/view/presenter.h"
#include "app/view/view_command.h"
#include "app/view/view_script.h"
#include "app/view/window.h"
#include "core/easing.h"

namespace morph::app::view {

inline constexpr render::MorphPath kPaths[] = {render::MorphPath::Vertex,
                                               render::MorphPath::Compute, render::MorphPath::Cpu};
inline constexpr Ease kEases[] = {Ease::Linear, Ease::In,         Ease::Out,
                                  Ease::InOut,  Ease::Smoothstep, Ease::Cubic};
// With --frames the clock advances by a fixed 1/60 s per frame, so a scripted run shows the same
// times on any machine; interactively it follows the wall clock.
inline constexpr double kAutomationStepSeconds = 1.0 / 60.0;
inline constexpr size_t kGraphSamples = 120;
inline constexpr char kEscape = 27;
// The panel starts at the top left, this wide (in window units); the model is framed in the
// columns right of it (Viewer::freeColumns), so the panel covers none of it.
inline constexpr float kPanelMargin = 8.0f;
inline constexpr float kPanelWidth = 350.0f;
// Below this share of the window's width beside the panel, the model is framed in the whole
// window instead (a window too narrow for both).
inline constexpr float kMinFreeShare = 0.3f;

inline size_t pathIndex(render::MorphPath path) {
    return static_cast<size_t>(std::find(std::begin(kPaths), std::end(kPaths), path) -
                               std::begin(kPaths));
}

// Dear ImGui's context and its GLFW backend, ended in reverse order of their start.
struct ImguiSession {
    explicit ImguiSession(GLFWwindow* window);
    ~ImguiSession();
    ImguiSession(const ImguiSession&) = delete;
    ImguiSession& operator=(const ImguiSession&) = delete;
};

class Viewer {
public:
    Viewer(const DeviceOptions& device, const ViewCommand& command)
        : mDevice(device),
          mCommand(command),
          mArgs(command.source),
          mPath(command.path),
          mShowPanel(command.showPanel) {
        mShadingOptions.shading = command.view.shading;
    }

    int run();

private:
    bool open(int* exitCode);
    int loop();
    void applyScript(uint32_t frame);
    void onKey(char key);
    void handleMouse();
    void buildPanel();
    void advanceClock(double seconds);
    double posedTime() const;
    // The columns beside the panel, as fractions of the width: [0, 1] without a panel.
    std::pair<float, float> freeColumns() const;
    // Frames the model in freeColumns() (a new size, panel, animation or shading view).
    void reframe();
    // The shading view's scale (and uv's warning) over the frames the view frames on.
    void prepareViewShading();
    render::MorphRenderer& renderer();
    bool reopenSource(int animation);
    bool writeScreenshot(const Image& image, const std::string& path);
    void printSummary() const;

    const DeviceOptions& mDevice;
    const ViewCommand& mCommand;
    SourceArgs mArgs;
    std::unique_ptr<MorphSource> mSource;
    std::vector<ScriptEvent> mScript;
    size_t mNextEvent = 0;

    // Declaration order is destruction order, reversed: the presenter (and ImGui's Vulkan side)
    // before the renderers, those before the device, the device (and its surface) before ImGui's
    // GLFW side and the window.
    std::unique_ptr<Window> mWindow;
    std::unique_ptr<ImguiSession> mImgui;
    std::unique_ptr<vk::Context> mContext;
    // One renderer per path, made on first use at the window's size: switching paths keeps the
    // loaded model and every renderer already made.
    std::array<std::unique_ptr<render::MorphRenderer>, std::size(kPaths)> mRenderers;
    std::unique_ptr<Presenter> mPresenter;

    render::MorphPath mPath;
    render::RendererOptions mShadingOptions;  // shading and displacementScale
    OrbitCamera mCamera;
    bool mShowPanel;
    // Where the panel was last drawn, in framebuffer pixels (right edge 0: nowhere), and the
    // columns the camera is framed in.
    float mPanelLeft = 0.0f;
    float mPanelRight = 0.0f;
    float mPanelScale = 1.0f;  // framebuffer pixels per window unit (HiDPI screens)
    std::pair<float, float> mFramedColumns{0.0f, 1.0f};
    double mPanelTime = 0.0;  // the time the panel showed on the last frame
    double mTime = 0.0;
    bool mPlaying = true;
    bool mLoop = true;
    float mSpeed = 1.0f;
    Ease mEase = Ease::Linear;
    bool mManualWeights = false;
    std::vector<float> mWeights;  // the sliders
    bool mQuit = false;
    bool mScreenshotKey = false;
    uint32_t mScreenshotCount = 0;
    std::array<float, kGraphSamples> mFrameMs{};
    std::array<float, kGraphSamples> mGpuMs{};
    size_t mGraphNext = 0;
    render::FrameTimings mLastTimings;
    double mLastFrameMs = 0.0;
    // For the summary line at exit.
    uint32_t mDrawn = 0;
    uint32_t mSkipped = 0;  // while minimized
    uint32_t mRebuilt = 0;  // swapchain recreations
    std::vector<float> mLastWeights;
    double mLastPosedTime = 0.0;
};

}  // namespace morph::app::view
