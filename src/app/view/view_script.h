// `view --script FILE`: events at given frames, so a test (or a demo) drives the window the way a
// person would. One event per line, '#' starts a comment:
//   FRAME key space|p|s|r|y|esc     the key's action (see viewer.cpp)
//   FRAME resize WIDTHxHEIGHT       resize the window
//   FRAME minimize | FRAME restore  iconify the window and bring it back
//   FRAME ui on|off                 show or hide the panel
// An event at frame N happens before frame N is drawn; frames count from 0.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace morph::app::view {

struct ScriptEvent {
    enum class Kind { Key, Resize, Minimize, Restore, Panel };
    uint32_t frame = 0;
    Kind kind = Kind::Key;
    char key = 0;  // Kind::Key: ' ', 'p', 's', 'r', 'y' or 27 (Esc)
    uint32_t width = 0;
    uint32_t height = 0;
    bool on = false;  // Kind::Panel
};

// Parses the file, events sorted by frame (stable: same-frame events keep their order). On a bad
// line returns nullopt with *error naming the file, the line and the problem.
std::optional<std::vector<ScriptEvent>> loadScript(const std::string& path, std::string* error);

}  // namespace morph::app::view
