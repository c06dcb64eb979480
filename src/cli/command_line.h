// The command line (CLI11): parses argv, finishes the chosen command's options and runs it.
// Returns the process exit status (app/exit_status.h).
#pragma once

namespace morph::cli {

int runCli(int argc, char** argv);

}  // namespace morph::cli
