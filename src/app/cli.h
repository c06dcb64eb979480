// Command-line front end: parses with CLI11 and hands each subcommand's options to its run
// function (app/commands.h).
#pragma once

namespace morph::app {

int runCli(int argc, char** argv);

}  // namespace morph::app
