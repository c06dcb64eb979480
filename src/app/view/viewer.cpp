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

#include "app/interrupt.h"
#include "app/view/viewer.h"
#include "core/timing.h"
#include "io/image_io.h"
#include "vk/check.h"

namespace morph::app {

namespace view {

ImguiSession::ImguiSession(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(window, true);
}

ImguiSession::~ImguiSession() {
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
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
    options.instanceExtensions = mWindow->requiredInstanceExtensions();
    const Window* window = mWindow.get();
    options.createSurface = [window](VkInstance instance, VkSurfaceKHR* surface) {
        return window->createSurface(instance, surface);
    };
    mContext = openContext(mDevice, options, exitCode);
    if (!mContext) {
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
        options.toneMap = mCommand.view.toneMap;
        options.exposureEv = mCommand.view.exposureEv;
        std::string error;
        slot = render::MorphRenderer::create(*mContext, mSource->instances(), options, &error,
                                             mSource->instanceJointCounts());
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
            frames.push_back({input.weights[i], input.models[i], input.jointsOf(i)});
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

}  // namespace view

int runView(const DeviceOptions& device, const ViewCommand& command) {
    view::Viewer viewer(device, command);
    return viewer.run();
}

}  // namespace morph::app
