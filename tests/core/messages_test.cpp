#include "core/messages.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace morph {
namespace {

TEST(EditDistance, countsInsertionsDeletionsSubstitutionsAndSwaps) {
    EXPECT_EQ(editDistance("", ""), 0u);
    EXPECT_EQ(editDistance("render", "render"), 0u);
    EXPECT_EQ(editDistance("", "abc"), 3u);
    EXPECT_EQ(editDistance("abc", ""), 3u);
    EXPECT_EQ(editDistance("rendr", "render"), 1u);     // one insertion
    EXPECT_EQ(editDistance("renderr", "render"), 1u);   // one deletion
    EXPECT_EQ(editDistance("rander", "render"), 1u);    // one substitution
    EXPECT_EQ(editDistance("wieghts", "weights"), 1u);  // one swap of neighbours
    EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
    EXPECT_EQ(editDistance("ca", "abc"), 3u);  // no substring edited twice
}

TEST(ClosestMatch, suggestsOnlyLikelyTypos) {
    const std::vector<std::string> commands = {"render", "export", "info", "plan", "diff", "bench"};
    EXPECT_EQ(closestMatch("rendr", commands), "render");
    EXPECT_EQ(closestMatch("exprot", commands), "export");
    EXPECT_EQ(closestMatch("inf", commands), "info");
    EXPECT_EQ(closestMatch("frobnicate", commands), "");
    EXPECT_EQ(closestMatch("xy", commands), "");
    const std::vector<std::string> options = {"--weights", "--time", "--frames", "--target"};
    EXPECT_EQ(closestMatch("--wieghts", options), "--weights");
    EXPECT_EQ(closestMatch("--frame", options), "--frames");
    EXPECT_EQ(closestMatch("--colour", options), "");
    EXPECT_EQ(closestMatch("--ab", std::vector<std::string>{"--cd"}), "");
}

}  // namespace
}  // namespace morph

namespace morph {
namespace {

TEST(WrapColumns, wrapsLongLinesUnderTheirDescriptionColumn) {
    // Short lines stay; an option line continues under its description; a plain paragraph
    // continues at its own indent; a word longer than the width stands alone.
    const std::string text =
        "Usage: vkmorph render\n"
        "  --out FILE      Write the picture to FILE, a PNG, or the frames to a folder\n"
        "Render a still or an animation of any input\n"
        "    a/very/long/path/that/does/not/fit/anywhere/at/all and more";
    EXPECT_EQ(wrapColumns(text, 40),
              "Usage: vkmorph render\n"
              "  --out FILE      Write the picture to\n"
              "                  FILE, a PNG, or the\n"
              "                  frames to a folder\n"
              "Render a still or an animation of any\n"
              "input\n"
              "    a/very/long/path/that/does/not/fit/anywhere/at/all\n"
              "    and more");
    // Nothing longer than the width is left, except the unbreakable word.
    EXPECT_EQ(wrapColumns(text, 200), text);
    // A description column past half the width would leave no room: the leading spaces hang.
    EXPECT_EQ(wrapColumns("  --a-very-long-option-name   some words here", 30),
              "  --a-very-long-option-name\n  some words here");
}

}  // namespace
}  // namespace morph
