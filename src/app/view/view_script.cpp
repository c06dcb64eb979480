#include "app/view/view_script.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include "app/morph_source.h"

namespace morph::app::view {

namespace {

constexpr size_t kMaxScriptEvents = 100000;

bool parseNumber(const std::string& text, uint32_t* value) {
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
    return !text.empty() && ec == std::errc() && ptr == end;
}

std::optional<char> parseKey(const std::string& name) {
    if (name == "space") {
        return ' ';
    }
    if (name == "esc") {
        return char{27};
    }
    if (name.size() == 1 && std::string_view("psry").find(name[0]) != std::string_view::npos) {
        return name[0];
    }
    return std::nullopt;
}

}  // namespace

std::optional<std::vector<ScriptEvent>> loadScript(const std::string& path, std::string* error) {
    std::ifstream in(path);
    if (!in) {
        *error = "--script " + path + ": cannot open the file";
        return std::nullopt;
    }
    std::vector<ScriptEvent> events;
    std::string line;
    size_t lineNumber = 0;
    while (std::getline(in, line)) {
        ++lineNumber;
        const std::string where = "--script " + path + ":" + std::to_string(lineNumber) + ": ";
        line = line.substr(0, line.find('#'));
        std::istringstream words(line);
        std::string frameText;
        std::string verb;
        if (!(words >> frameText)) {
            continue;  // blank or comment
        }
        ScriptEvent event;
        if (!parseNumber(frameText, &event.frame) || event.frame >= kMaxFrames) {
            *error = where + "'" + frameText + "' is not a frame number (0.." +
                     std::to_string(kMaxFrames - 1) + ")";
            return std::nullopt;
        }
        std::string argument;
        words >> verb >> argument;
        std::string extra;
        if (words >> extra) {
            *error = where + "unexpected '" + extra + "' after the event";
            return std::nullopt;
        }
        if (verb == "key") {
            const std::optional<char> key = parseKey(argument);
            if (!key) {
                *error = where + "key '" + argument + "': expected space, p, s, r, y or esc";
                return std::nullopt;
            }
            event.kind = ScriptEvent::Kind::Key;
            event.key = *key;
        } else if (verb == "resize") {
            const size_t x = argument.find('x');
            if (x == std::string::npos || !parseNumber(argument.substr(0, x), &event.width) ||
                !parseNumber(argument.substr(x + 1), &event.height) || event.width == 0 ||
                event.height == 0 || event.width > 4096 || event.height > 4096) {
                *error = where + "resize '" + argument + "': expected WIDTHxHEIGHT, 1..4096 each";
                return std::nullopt;
            }
            event.kind = ScriptEvent::Kind::Resize;
        } else if ((verb == "minimize" || verb == "restore") && argument.empty()) {
            event.kind =
                verb == "minimize" ? ScriptEvent::Kind::Minimize : ScriptEvent::Kind::Restore;
        } else if (verb == "ui" && (argument == "on" || argument == "off")) {
            event.kind = ScriptEvent::Kind::Panel;
            event.on = argument == "on";
        } else {
            *error = where + "'" + verb + (argument.empty() ? "" : " " + argument) +
                     "': expected key, resize, minimize, restore or ui on|off";
            return std::nullopt;
        }
        if (events.size() == kMaxScriptEvents) {
            *error = where + "more than " + std::to_string(kMaxScriptEvents) + " events";
            return std::nullopt;
        }
        events.push_back(event);
    }
    std::stable_sort(events.begin(), events.end(),
                     [](const ScriptEvent& a, const ScriptEvent& b) { return a.frame < b.frame; });
    return events;
}

}  // namespace morph::app::view
