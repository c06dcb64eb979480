// vkmorph: the executable is only the command line; everything else lives in the libraries.
#include "app/cli.h"

int main(int argc, char** argv) {
    return morph::app::runCli(argc, argv);
}
