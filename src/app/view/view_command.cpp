// `vkmorph view`'s options; the window itself is app/view/viewer.cpp.
#include <CLI/CLI.hpp>

#include "app/command_support.h"
#include "app/commands.h"

namespace morph::app {

void ViewCommand::addOptions(CLI::App* command) {
    source.add(command, SourceOptions::Timing::TimeOnly);
    view.add(command);
    addPathOption(command, mPathText,
                  "The morph path to start with (vertex, compute, cpu); P or the panel switches "
                  "it while the window is open");
    command->add_option("--size", mSizeText, "The window's initial size")
        ->type_name("WxH")
        ->capture_default_str();
    command->add_flag("--no-msaa", mNoMsaa, "One sample per pixel instead of 4x MSAA");
    addNoMaterialsOption(command, mNoMaterials);
    command->add_flag("--no-vsync", mNoVsync,
                      "Present as fast as frames are drawn (mailbox or immediate) instead of at "
                      "the display's refresh");
    command->add_flag("--no-ui", mNoUi, "Hide the panel: the window shows the frame alone");
    mFrames = command
                  ->add_option("--frames", mFrameCount,
                               "Draw N frames, then exit (the clock then steps 1/60 s a frame)")
                  ->check(CLI::Range(1u, kMaxFrames))
                  ->type_name("N");
    command
        ->add_option("--screenshot", screenshotPath,
                     "Write the last frame, as read back from the swapchain, to FILE.png")
        ->type_name("FILE.png");
    command
        ->add_option("--script", scriptPath,
                     "Timed events: 'FRAME key space|p|s|r|y|esc', 'FRAME resize WxH', 'FRAME "
                     "minimize', 'FRAME restore', 'FRAME ui on|off', one a line")
        ->type_name("FILE");
}

bool ViewCommand::finish(std::string* error) {
    if (!source.finish(error) || !view.finish(source.args, error) ||
        !parseSize(mSizeText, render::kMaxImageSide, &width, &height, error)) {
        return false;
    }
    if (!screenshotPath.empty() && !isPngPath(screenshotPath)) {
        *error = "--screenshot " + screenshotPath + ": expected a .png file name";
        return false;
    }
    path = *render::parseMorphPath(mPathText);
    multisample = !mNoMsaa;
    materials = !mNoMaterials;
    vsync = !mNoVsync;
    showPanel = !mNoUi;
    if (mFrames->count() > 0) {
        frameCount = mFrameCount;
    }
    return true;
}

}  // namespace morph::app
