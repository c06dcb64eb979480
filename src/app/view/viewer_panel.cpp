// `vkmorph view`'s panel (Dear ImGui) and the summary line it prints at exit.
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <imgui.h>

#include "app/view/viewer.h"
#include "vk/check.h"

namespace morph::app::view {

namespace {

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

}  // namespace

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
    // The panel's own line: the time it showed (an animation's; a still has none), and the
    // columns the model was framed in.
    char panel[112] = "hidden";
    if (mShowPanel) {
        char shown[48] = "shown";
        if (mSource->animated()) {
            std::snprintf(shown, sizeof(shown), "shown (t=%.6g s)", mPanelTime);
        }
        std::snprintf(
            panel, sizeof(panel), "%s, model framed in columns %d..%d", shown,
            static_cast<int>(std::lround(mFramedColumns.first * static_cast<float>(extent.width))),
            static_cast<int>(
                std::lround(mFramedColumns.second * static_cast<float>(extent.width))));
    }
    std::printf(
        "view: drew %u frame(s), skipped %u while minimized, rebuilt the swapchain %u time(s); "
        "last frame: %s, %s path, %ux%u, %s, materials %s, tone map %s at %+g EV, %s, panel %s, "
        "weights [%s]\n",
        mDrawn, mSkipped, mRebuilt, time, render::toString(mPath), extent.width, extent.height,
        mCommand.multisample ? "msaa" : "no msaa", mCommand.materials ? "on" : "off",
        toString(mCommand.view.toneMap), static_cast<double>(mCommand.view.exposureEv),
        presentModeName(mPresenter->presentMode()), panel, weights.c_str());
}

}  // namespace morph::app::view
