// Ctrl-C (SIGINT) and SIGTERM while a command runs. The first signal only sets a flag, which the
// commands read where stopping is clean: `render` between frames (the frame in hand is finished
// and written, or dropped before it is drawn), `bench` between measurements, `view` between
// window frames. They then return, so every temporary file is removed by its owner
// (io/atomic_file.h) and every file already renamed into place stays whole; one line says what
// was kept, and the exit status is the shell's for a death by that signal, 128 + its number
// (130, 143). A second signal ends the process at once with the default action.
#pragma once

#include <string>

namespace morph::app {

// Installs the handlers for SIGINT and SIGTERM (once, at start-up).
void installInterruptHandlers();

// The signal received (SIGINT or SIGTERM), or 0.
int interruptSignal();
inline bool interrupted() {
    return interruptSignal() != 0;
}

// 128 + the signal's number.
int interruptedExitCode();

// Prints "vkmorph: interrupted by SIGINT: <what was kept>" on stderr and returns
// interruptedExitCode(). Called once, by the command that stopped.
int reportInterrupt(const std::string& kept);
// Whether reportInterrupt ran (the front end reports a signal no command saw).
bool interruptReported();

}  // namespace morph::app
