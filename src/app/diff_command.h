// `vkmorph diff EXPECTED.png ACTUAL.png`: compares two images as the golden tests do
// (io::judgeImages) and prints the per-channel largest difference, the share of pixels beyond
// --tolerance and the PSNR; --out writes a heat map. Exit 0 within tolerance, 1 outside it (a
// size mismatch included: both images were read, they differ), 2 on bad input.
#pragma once

#include <cstdint>
#include <string>

namespace morph::app {

struct DiffCommand {
    std::string expectedPath;
    std::string actualPath;
    uint32_t tolerance = 0;    // per channel, 0..255
    double maxFraction = 0.0;  // of pixels beyond tolerance, 0..1
    std::string out;           // optional heat-map PNG
};

int runDiff(const DiffCommand& command);

}  // namespace morph::app
