// Errors that help: typos get the nearest known name, in the words' own order.
#include <gtest/gtest.h>

#include "cli/cli_support.h"

namespace morph::test {
namespace {

TEST_F(CliTest, typosSuggestTheNearestCommandOrOption) {
    const std::string n = asset("blob_neutral.obj");
    const std::string png = (mDir / "x.png").string();
    expectOneErrorLine(run({"rendr", n}), "unknown command 'rendr'; did you mean render?");
}

}  // namespace
}  // namespace morph::test
