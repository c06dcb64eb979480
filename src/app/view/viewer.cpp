// `vkmorph view`: the loop behind the window. Each frame: events (the mouse, the keys, the
// --script), the panel, the playback clock, one MorphRenderer frame at the window's size (the
// same renderer, camera and pixels as `render`), then the Presenter shows it under the panel.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include "app/command_support.h"
#include "app/commands.h"
#include "app/interrupt.h"
#include "app/view/orbit_camera.h"
#include "app/view/presenter.h"
#include "app/view/view_script.h"
#include "app/view/window.h"
#include "core/easing.h"
#include "core/timing.h"
#include "io/image_io.h"
#include "vk/check.h"

namespace morph::app {

namespace view {

namespace {

constexpr render::MorphPath kPaths[] = {render::MorphPath::Vertex, render::MorphPath::Compute,
                                        render::MorphPath::Cpu};
constexpr Ease kEases[] = {Ease::Linear, Ease::In,         Ease::Out,
                           Ease::InOut,  Ease::Smoothstep, Ease::Cubic};
// With --frames the clock advances by a fixed 1/60 s per frame, so a scripted run shows the same
// times on any machine; interactively it follows the wall clock.
constexpr double kAutomationStepSeconds = 1.0 / 60.0;
constexpr size_t kGraphSamples = 120;
constexpr char kEscape = 27;
// The panel starts at the top left, this wide (in window units); the model is framed in the
// columns right of it (Viewer::freeColumns), so the panel covers none of it.
constexpr float kPanelMargin = 8.0f;
constexpr float kPanelWidth = 350.0f;
// Below this share of the window's width beside the panel, the model is framed in the whole
// window instead (a window too narrow for both).
constexpr float kMinFreeShare = 0.3f;

size_t pathIndex(render::MorphPath path) {
    return static_cast<size_t>(std::find(std::begin(kPaths), std::end(kPaths), path) -
                               std::begin(kPaths));
}

// Dear ImGui's context and its GLFW backend, ended in reverse order of their start.
struct ImguiSession {
    explicit ImguiSession(GLFWwindow* window) {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForVulkan(window, true);
    }
    ~ImguiSession() {
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    ImguiSession(const ImguiSession&) = delete;
    ImguiSession& operator=(const ImguiSession&) = delete;
};

class Viewer {
public:
    Viewer(const DeviceOptions& device, const ViewCommand& command)
        : mDevice(device),
          mCommand(command),
          mArgs(command.source.args),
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

const char* presentModeName(VkPresentModeKHR mode) {
    switch (mode) {
        case VK_PRESENT_MODE_IMMEDIATE_KHR:
            return "immediate";
        case VK_PRESENT_MODE_MAILBOX_KHR:
            return "mailbox";
        case VK_PRESENT_MODE_FIFO_KHR:
            return "fifo (vsync)";
        default:
            return "other";
    }
}

bool Viewer::open(int* exitCode) {
    *exitCode = kExitUsage;
    if (!mCommand.scriptPath.empty()) {
        std::string error;
        std::optional<std::vector<ScriptEvent>> script = loadScript(mCommand.scriptPath, &error);
        if (!script) {
            printError(error);
            return false;
        }
        mScript = std::move(*script);
    }
    mSource = openSource(mArgs);
    if (!mSource || !requireDrawable(*mSource)) {
        return false;
    }
    mTime = mArgs.time.value_or(mSource->startTime());
    mLoop = mSource->loops() || mSource->kind() == InputKind::Obj;
    const double times[] = {mTime};
    if (!mSource->framesStayFinite(times)) {
        return false;
    }
    prepareViewShading();
    *exitCode = kExitFailure;
    std::string error;
    mWindow = Window::open(mCommand.width, mCommand.height, "vkmorph view " + mArgs.path, &error);
    if (!mWindow) {
        printError(error);
        return false;
    }
    mImgui = std::make_unique<ImguiSession>(mWindow->handle());
    vk::ContextOptions options;
    options.validation = mDevice.validation;
    options.gpuIndex = mDevice.gpuIndex;
    options.instanceExtensions = mWindow->requiredInstanceExtensions();
    const Window* window = mWindow.get();
    options.createSurface = [window](VkInstance instance, VkSurfaceKHR* surface) {
        return window->createSurface(instance, surface);
    };
    mContext = vk::Context::createPresenting(options, &error);
    if (!mContext) {
        printError(error);
        *exitCode = error.rfind("--gpu", 0) == 0 ? kExitUsage : kExitFailure;
        return false;
    }
    VkExtent2D size = mWindow->framebufferSize();
    if (size.width == 0 || size.height == 0) {
        size = {mCommand.width, mCommand.height};
    }
    mPresenter = Presenter::create(*mContext, size, mCommand.vsync, &error);
    if (!mPresenter) {
        printError(error);
        return false;
    }
    // Where the panel's first frame will be (buildPanel measures it from then on), so the first
    // frame is already framed beside it; framebuffer pixels per window unit on a HiDPI screen.
    mPanelScale = static_cast<float>(size.width) / static_cast<float>(mCommand.width);
    mPanelLeft = kPanelMargin * mPanelScale;
    mPanelRight = (kPanelMargin + kPanelWidth) * mPanelScale;
    reframe();
    // The first renderer now, so a mesh the device cannot hold fails before the window loop.
    renderer();
    return true;
}

std::pair<float, float> Viewer::freeColumns() const {
    const float width = static_cast<float>(mPresenter->extent().width);
    if (!mShowPanel || mPanelRight <= 0.0f || width <= 0.0f) {
        return {0.0f, 1.0f};
    }
    // The side of the window the panel leaves the wider part of.
    const float margin = kPanelMargin * mPanelScale;
    const float left = std::min(width, mPanelRight + margin) / width;
    const float right = std::max(0.0f, mPanelLeft - margin) / width;
    if (std::max(1.0f - left, right) < kMinFreeShare) {
        return {0.0f, 1.0f};
    }
    return 1.0f - left >= right ? std::pair{left, 1.0f} : std::pair{0.0f, right};
}

void Viewer::reframe() {
    const VkExtent2D extent = mPresenter->extent();
    mFramedColumns = freeColumns();
    const float share = mFramedColumns.second - mFramedColumns.first;
    const float aspect =
        share * static_cast<float>(extent.width) / static_cast<float>(extent.height);
    // The camera `render --frames kViewFramingFrames` uses (for the free part's aspect ratio):
    // framed once on the union of those frames, so the whole animation stays in view while it
    // plays or is scrubbed.
    const std::vector<double> times = mSource->frameTimes(kViewFramingFrames);
    mCamera.setFraming(mSource->viewCamera(mCommand.view.view, times, aspect));
    mCamera.setScreenColumns(mFramedColumns.first, mFramedColumns.second);
}

void Viewer::prepareViewShading() {
    prepareShading(*mSource, mSource->frameTimes(kViewFramingFrames), mShadingOptions);
}

render::MorphRenderer& Viewer::renderer() {
    std::unique_ptr<render::MorphRenderer>& slot = mRenderers[pathIndex(mPath)];
    if (!slot) {
        render::RendererOptions options;
        options.width = mPresenter->extent().width;
        options.height = mPresenter->extent().height;
        options.path = mPath;
        options.multisample = mCommand.multisample;
        options.background = mCommand.view.background;
        options.shading = mShadingOptions.shading;
        options.displacementScale = mShadingOptions.displacementScale;
        options.materials = mCommand.materials;
        std::string error;
        slot = render::MorphRenderer::create(*mContext, mSource->instances(), options, &error);
        if (!slot) {
            // The first renderer was made before the loop, so this is a later size or path the
            // device cannot hold: not the input's fault, and not recoverable here.
            throw vk::FatalError(error);
        }
    }
    return *slot;
}

bool Viewer::reopenSource(int animation) {
    SourceArgs args = mArgs;
    args.animation = animation == kAllAnimations ? kAllAnimationsName : std::to_string(animation);
    std::unique_ptr<MorphSource> source = openSource(args);
    if (!source) {
        return false;
    }
    // The renderers hold the old source's meshes.
    MORPH_VK_CHECK(vkDeviceWaitIdle(mContext->device()));
    for (auto& r : mRenderers) {
        r.reset();
    }
    mSource = std::move(source);
    mArgs = args;
    mTime = mSource->startTime();
    prepareViewShading();
    reframe();
    return true;
}

// The OBJ pose sequence cross-fades target i-1 -> i over interval i of K in each period; the
// easing bends each cross-fade: u = (i + f) / K becomes (i + E(f)) / K, with the time remapped
// to the same phase of the period so the source computes the eased weights.
double Viewer::posedTime() const {
    if (mSource->kind() != InputKind::Obj || mEase == Ease::Linear || !mSource->animated()) {
        return mTime;
    }
    const double period = mSource->duration();
    const uint32_t targets = mSource->instances().front()->targetCount();
    const IntervalFraction cycle = intervalFraction(mTime - mSource->startTime(), period);
    const IntervalFraction step = intervalFraction(cycle.fraction * targets, 1.0);
    const double eased = (static_cast<double>(step.interval) + applyEase(mEase, step.fraction)) /
                         static_cast<double>(targets);
    return mSource->startTime() + (static_cast<double>(cycle.interval) + eased) * period;
}

void Viewer::advanceClock(double seconds) {
    if (!mPlaying || !mSource->animated()) {
        return;
    }
    mTime += seconds * mSpeed;
    const double end = mSource->startTime() + mSource->duration();
    if (mLoop) {
        mTime = wrapLoopTime(mTime, mSource->startTime(), mSource->duration());
    } else if (mTime >= end) {
        mTime = end;
        mPlaying = false;
    }
}

void Viewer::onKey(char key) {
    switch (key) {
        case ' ':
            mPlaying = !mPlaying;
            break;
        case 'p':
            mPath = kPaths[(pathIndex(mPath) + 1) % std::size(kPaths)];
            break;
        case 's':
            mScreenshotKey = true;
            break;
        case 'r':
            mCamera.reset();
            break;
        case 'y':
            mCamera.setUpAxis(mCamera.upAxis() == UpAxis::Y ? UpAxis::Z : UpAxis::Y);
            break;
        case kEscape:
            mQuit = true;
            break;
        default:
            break;
    }
}

void Viewer::applyScript(uint32_t frame) {
    while (mNextEvent < mScript.size() && mScript[mNextEvent].frame <= frame) {
        const ScriptEvent& event = mScript[mNextEvent++];
        switch (event.kind) {
            case ScriptEvent::Kind::Key:
                onKey(event.key);
                break;
            case ScriptEvent::Kind::Resize:
                mWindow->resize(event.width, event.height);
                break;
            case ScriptEvent::Kind::Minimize:
                mWindow->setMinimized(true);
                break;
            case ScriptEvent::Kind::Restore:
                mWindow->setMinimized(false);
                break;
            case ScriptEvent::Kind::Panel:
                mShowPanel = event.on;
                break;
        }
    }
}

void Viewer::handleMouse() {
    const ImGuiIO& io = ImGui::GetIO();
    if (!io.WantCaptureKeyboard) {
        // GLFW key codes are the upper-case letters; Dear ImGui 1.86 indexes keys by them.
        const std::pair<int, char> keys[] = {
            {GLFW_KEY_SPACE, ' '}, {GLFW_KEY_P, 'p'}, {GLFW_KEY_S, 's'},         {GLFW_KEY_R, 'r'},
            {GLFW_KEY_Y, 'y'},     {GLFW_KEY_Z, 'y'}, {GLFW_KEY_ESCAPE, kEscape}};
        for (const auto& [code, key] : keys) {
            if (ImGui::IsKeyPressed(code, false)) {
                onKey(key);
            }
        }
    }
    if (io.WantCaptureMouse) {
        return;
    }
    const float height = static_cast<float>(mPresenter->extent().height);
    // Left drag orbits; right or middle drag, or shift + left, pans; the wheel zooms.
    const bool panning = io.MouseDown[1] || io.MouseDown[2] || (io.MouseDown[0] && io.KeyShift);
    if (panning) {
        mCamera.pan(io.MouseDelta.x, io.MouseDelta.y, height);
    } else if (io.MouseDown[0]) {
        mCamera.orbit(io.MouseDelta.x, io.MouseDelta.y, height);
    }
    if (io.MouseWheel != 0.0f) {
        mCamera.zoom(io.MouseWheel);
    }
}

void Viewer::buildPanel() {
    ImGui::SetNextWindowPos(ImVec2(kPanelMargin, kPanelMargin), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth, 0), ImGuiCond_FirstUseEver);
    ImGui::Begin("vkmorph");
    // Where the panel is now (the user may move, resize or collapse it), in framebuffer pixels;
    // a collapsed panel is a title bar and covers nothing worth framing around.
    mPanelScale = ImGui::GetIO().DisplayFramebufferScale.x;
    mPanelLeft = ImGui::GetWindowPos().x * mPanelScale;
    mPanelRight =
        ImGui::IsWindowCollapsed() ? 0.0f : mPanelLeft + ImGui::GetWindowSize().x * mPanelScale;
    mPanelTime = mTime;
    ImGui::Text("%s", mContext->gpu().name.c_str());
    uint64_t vertices = 0;
    uint32_t targets = 0;
    for (const MorphMesh* mesh : mSource->instances()) {
        vertices += mesh->vertexCount();
        targets = std::max(targets, mesh->targetCount());
    }
    ImGui::Text("%zu instance(s), %llu vertices, %u target(s)", mSource->instances().size(),
                static_cast<unsigned long long>(vertices), targets);

    int path = static_cast<int>(pathIndex(mPath));
    const char* pathNames[] = {render::toString(kPaths[0]), render::toString(kPaths[1]),
                               render::toString(kPaths[2])};
    if (ImGui::Combo("path (P)", &path, pathNames, static_cast<int>(std::size(pathNames)))) {
        mPath = kPaths[path];
    }
    int shading = static_cast<int>(mShadingOptions.shading);
    const char* shadingNames[std::size(render::kShadings)];
    for (size_t i = 0; i < std::size(render::kShadings); ++i) {
        shadingNames[i] = render::toString(render::kShadings[i]);
    }
    if (ImGui::Combo("shading", &shading, shadingNames,
                     static_cast<int>(std::size(shadingNames)))) {
        // The view is a pipeline of each renderer: they are rebuilt on their next use.
        MORPH_VK_CHECK(vkDeviceWaitIdle(mContext->device()));
        for (auto& r : mRenderers) {
            r.reset();
        }
        mShadingOptions.shading = render::kShadings[shading];
        prepareViewShading();
    }

    if (mSource->animated()) {
        ImGui::Checkbox("play (space)", &mPlaying);
        ImGui::SameLine();
        ImGui::Checkbox("loop", &mLoop);
        ImGui::SliderFloat("speed", &mSpeed, 0.0f, 4.0f, "%.2fx");
        float time = static_cast<float>(mTime);
        const float start = static_cast<float>(mSource->startTime());
        if (ImGui::SliderFloat("time", &time, start,
                               start + static_cast<float>(mSource->duration()), "%.3f s")) {
            mTime = time;
        }
    } else {
        ImGui::TextDisabled("no animation: a still");
    }
    const std::vector<std::string>& animations = mSource->animationNames();
    if (!animations.empty()) {
        int chosen = mSource->animationIndex();
        const std::string preview = chosen >= 0                ? animations[chosen]
                                    : chosen == kAllAnimations ? kAllAnimationsName
                                                               : "none";
        if (ImGui::BeginCombo("animation", preview.c_str())) {
            for (size_t a = 0; a < animations.size(); ++a) {
                if (ImGui::Selectable(animations[a].c_str(), static_cast<int>(a) == chosen)) {
                    chosen = static_cast<int>(a);
                }
            }
            if (animations.size() > 1 &&
                ImGui::Selectable(kAllAnimationsName, chosen == kAllAnimations)) {
                chosen = kAllAnimations;
            }
            ImGui::EndCombo();
        }
        if (chosen != mSource->animationIndex()) {
            reopenSource(chosen);
        }
    }
    if (mSource->kind() == InputKind::Obj && targets > 0) {
        int ease = static_cast<int>(mEase);
        const char* easeNames[std::size(kEases)];
        for (size_t e = 0; e < std::size(kEases); ++e) {
            easeNames[e] = toString(kEases[e]);
        }
        if (ImGui::Combo("easing", &ease, easeNames, static_cast<int>(std::size(easeNames)))) {
            mEase = kEases[ease];
        }
    }

    if (targets > 0 && ImGui::CollapsingHeader("weights", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::Checkbox("set by hand (every instance)", &mManualWeights);
        const FrameInput animated = mSource->frameAt(posedTime());
        mWeights.resize(targets, 0.0f);
        const std::vector<std::string>& names = mSource->targetNames();
        for (uint32_t k = 0; k < targets; ++k) {
            if (!mManualWeights) {
                // The sliders follow the first instance's animated weights until one is moved.
                const std::vector<float>& w = animated.weights.front();
                mWeights[k] = k < w.size() ? w[k] : 0.0f;
            }
            // OBJ targets are named by their paths; the file name says it in a narrow panel.
            const std::string label = k < names.size() && !names[k].empty()
                                          ? std::filesystem::path(names[k]).filename().string()
                                          : "target " + std::to_string(k);
            ImGui::PushID(static_cast<int>(k));
            if (ImGui::SliderFloat(label.c_str(), &mWeights[k], 0.0f, 1.0f, "%.3f")) {
                mManualWeights = true;
            }
            ImGui::PopID();
        }
    }

    if (ImGui::CollapsingHeader("frame time", ImGuiTreeNodeFlags_DefaultOpen)) {
        const double gpu =
            mLastTimings.gpuDrawMs.value_or(0.0) + mLastTimings.gpuMorphMs.value_or(0.0);
        ImGui::Text("frame %.2f ms, cpu morph %.3f ms", mLastFrameMs, mLastTimings.hostMorphMs);
        if (mLastTimings.gpuDrawMs) {
            ImGui::Text("gpu %.3f ms (morph %.3f + draw %.3f)", gpu,
                        mLastTimings.gpuMorphMs.value_or(0.0), *mLastTimings.gpuDrawMs);
        } else {
            ImGui::TextDisabled("gpu: the queue has no timestamps");
        }
        const int offset = static_cast<int>(mGraphNext % kGraphSamples);
        ImGui::PlotLines("frame ms", mFrameMs.data(), static_cast<int>(kGraphSamples), offset,
                         nullptr, 0.0f, FLT_MAX, ImVec2(0, 50));
        ImGui::PlotLines("gpu ms", mGpuMs.data(), static_cast<int>(kGraphSamples), offset, nullptr,
                         0.0f, FLT_MAX, ImVec2(0, 50));
    }
    ImGui::TextDisabled("drag: orbit, right drag: pan, wheel: zoom");
    ImGui::TextDisabled("R reset, Y up axis (%s), S screenshot, Esc quit",
                        mCamera.upAxis() == UpAxis::Y ? "Y" : "Z");
    ImGui::End();
}

bool Viewer::writeScreenshot(const Image& image, const std::string& path) {
    std::string error;
    if (!io::writePng(path, image, &error)) {
        printError(error);
        return false;
    }
    std::printf("wrote %s (%ux%u, read from the swapchain)\n", path.c_str(), image.width,
                image.height);
    return true;
}

int Viewer::loop() {
    const std::optional<uint32_t> frameCount = mCommand.frameCount;
    const bool wantsScreenshot = !mCommand.screenshotPath.empty();
    bool wroteScreenshot = false;
    bool stale = false;
    Image frameImage;
    Image shot;
    auto last = std::chrono::steady_clock::now();
    for (uint32_t frame = 0; !frameCount || frame < *frameCount; ++frame) {
        glfwPollEvents();
        applyScript(frame);
        // Ctrl-C in the terminal closes the window as Esc does (app/interrupt.h).
        if (mWindow->closeRequested() || interrupted()) {
            mQuit = true;
        }
        const auto now = std::chrono::steady_clock::now();
        const double wallSeconds = std::chrono::duration<double>(now - last).count();
        last = now;
        const bool lastFrame = mQuit || (frameCount && frame + 1 == *frameCount);

        const VkExtent2D size = mWindow->framebufferSize();
        if (size.width == 0 || size.height == 0) {
            // Minimized: nothing to draw into; the clock and the frame count go on.
            advanceClock(frameCount ? kAutomationStepSeconds : std::min(wallSeconds, 0.1));
            ++mSkipped;
            if (mQuit) {
                break;
            }
            glfwWaitEventsTimeout(frameCount ? 0.001 : 0.1);
            continue;
        }
        const VkExtent2D extent = mPresenter->extent();
        if (stale || size.width != extent.width || size.height != extent.height) {
            mPresenter->recreate(size);
            ++mRebuilt;
            stale = false;
            // The renderers draw at the old size; the camera frames for the old aspect.
            for (auto& r : mRenderers) {
                r.reset();
            }
            reframe();
        }

        // The clock first, so the panel shows the time of the frame it is drawn over (and a
        // time set on its slider is the one drawn).
        advanceClock(frameCount ? kAutomationStepSeconds : std::min(wallSeconds, 0.1));
        ImGui_ImplVulkan_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        handleMouse();
        if (mShowPanel) {
            buildPanel();
        }
        ImGui::Render();
        // A panel moved, resized, collapsed or hidden: frame the model beside it again, once
        // the mouse lets go (not on every frame of a drag).
        if (freeColumns() != mFramedColumns && !ImGui::GetIO().MouseDown[0]) {
            reframe();
        }

        render::MorphRenderer& active = renderer();
        mLastPosedTime = posedTime();
        FrameInput input = mSource->frameAt(mLastPosedTime);
        // --gltf-camera: the file's camera as its node is placed now (it may be animated), with
        // the user's orbit, pan and zoom on top.
        const float freeShare = mFramedColumns.second - mFramedColumns.first;
        if (const std::optional<Camera> fileCamera = mSource->frameCamera(
                input, freeShare * static_cast<float>(mPresenter->extent().width) /
                           static_cast<float>(mPresenter->extent().height))) {
            mCamera.setFraming(*fileCamera);
        }
        active.setCamera(mCamera.camera());
        if (mManualWeights) {
            for (size_t i = 0; i < input.weights.size(); ++i) {
                const size_t count =
                    std::min<size_t>(mWeights.size(), mSource->instances()[i]->targetCount());
                input.weights[i].assign(mWeights.begin(), mWeights.begin() + count);
            }
        }
        std::vector<render::InstanceFrame> frames;
        for (size_t i = 0; i < input.weights.size(); ++i) {
            frames.push_back({input.weights[i], input.models[i]});
        }
        const auto renderStart = std::chrono::steady_clock::now();
        active.renderFrame(frames, frameImage);
        mLastTimings = active.lastFrameTimings();
        mLastWeights = input.weights.front();

        const bool capture = mScreenshotKey || (wantsScreenshot && lastFrame);
        const Presenter::Result result = mPresenter->present(
            frameImage, mShowPanel ? ImGui::GetDrawData() : nullptr, capture ? &shot : nullptr);
        mLastFrameMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                                 renderStart)
                           .count();
        mFrameMs[mGraphNext % kGraphSamples] = static_cast<float>(mLastFrameMs);
        mGpuMs[mGraphNext % kGraphSamples] = static_cast<float>(
            mLastTimings.gpuDrawMs.value_or(0.0) + mLastTimings.gpuMorphMs.value_or(0.0));
        ++mGraphNext;
        if (result == Presenter::Result::OutOfDate) {
            // Nothing was shown: the next pass recreates the swapchain and draws again.
            stale = true;
            if (!frameCount || frame + 1 < *frameCount || mQuit) {
                continue;
            }
            printError("the window's swapchain went out of date on the last frame");
            return kExitFailure;
        }
        stale = result == Presenter::Result::Stale;
        ++mDrawn;
        if (capture && mScreenshotKey) {
            mScreenshotKey = false;
            const std::string path = "vkmorph-view-" + std::to_string(mScreenshotCount++) + ".png";
            if (!writeScreenshot(shot, path)) {
                return kExitFailure;
            }
        }
        if (capture && wantsScreenshot && lastFrame) {
            if (!writeScreenshot(shot, mCommand.screenshotPath)) {
                return kExitFailure;
            }
            wroteScreenshot = true;
        }
        if (mQuit) {
            break;
        }
    }
    if (wantsScreenshot && !wroteScreenshot) {
        printError("--screenshot " + mCommand.screenshotPath +
                   ": the last frame was not drawn (the window was minimized)");
        return kExitFailure;
    }
    printSummary();
    return interrupted() ? reportInterrupt("the window was closed") : kExitOk;
}

// What the run did, on one line: for scripts and tests, which read the state the window ended
// in without parsing pixels.
void Viewer::printSummary() const {
    std::string weights;
    for (float w : mLastWeights) {
        char text[32];
        std::snprintf(text, sizeof(text), "%s%.6g", weights.empty() ? "" : ",", w);
        weights += text;
    }
    const VkExtent2D extent = mPresenter->extent();
    char time[48] = "a still";
    if (mSource->animated()) {
        std::snprintf(time, sizeof(time), "t=%.6g s", mLastPosedTime);
    }
    // The panel's own line: the time it showed, and the columns the model was framed in.
    char panel[96] = "hidden";
    if (mShowPanel) {
        std::snprintf(
            panel, sizeof(panel), "shown (t=%.6g s), model framed in columns %d..%d", mPanelTime,
            static_cast<int>(std::lround(mFramedColumns.first * static_cast<float>(extent.width))),
            static_cast<int>(
                std::lround(mFramedColumns.second * static_cast<float>(extent.width))));
    }
    std::printf(
        "view: drew %u frame(s), skipped %u while minimized, rebuilt the swapchain %u time(s); "
        "last frame: %s, %s path, %ux%u, %s, materials %s, %s, panel %s, weights [%s]\n",
        mDrawn, mSkipped, mRebuilt, time, render::toString(mPath), extent.width, extent.height,
        mCommand.multisample ? "msaa" : "no msaa", mCommand.materials ? "on" : "off",
        presentModeName(mPresenter->presentMode()), panel, weights.c_str());
}

int Viewer::run() {
    int exitCode = kExitOk;
    if (open(&exitCode)) {
        exitCode = loop();
    }
    std::shared_ptr<const vk::Context::DebugState> log =
        mContext ? mContext->validationLog() : nullptr;
    mPresenter.reset();
    for (auto& r : mRenderers) {
        r.reset();
    }
    mContext.reset();
    mImgui.reset();
    mWindow.reset();
    return log ? validationVerdict(*log, exitCode) : exitCode;
}

}  // namespace

}  // namespace view

int runView(const DeviceOptions& device, const ViewCommand& command) {
    view::Viewer viewer(device, command);
    return viewer.run();
}

}  // namespace morph::app
