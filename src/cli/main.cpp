// vkmorph: the executable is only the command line; everything else lives in the libraries.
#include "cli/command_line.h"

int main(int argc, char** argv) {
    return morph::cli::runCli(argc, argv);
}
