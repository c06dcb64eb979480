// `vkmorph diff`: the image comparison of the project's golden tests (io::judgeImages), for a
// user's own screenshot tests: render with `vkmorph render`, compare with a stored PNG.
#include "app/diff_command.h"

#include <cmath>
#include <cstdio>

#include "app/exit_status.h"
#include "io/image_io.h"

namespace morph::app {

int runDiff(const DiffCommand& command) {
    std::string error;
    const std::optional<Image> expected = io::readPng(command.expectedPath, &error);
    if (!expected) {
        printError(error);
        return kExitUsage;
    }
    const std::optional<Image> actual = io::readPng(command.actualPath, &error);
    if (!actual) {
        printError(error);
        return kExitUsage;
    }
    const io::ImageTolerance tolerance{command.tolerance, command.maxFraction, std::nullopt};
    const std::optional<io::ImageJudgement> judgement =
        io::judgeImages(*expected, *actual, tolerance);
    if (!judgement) {
        std::printf("sizes differ: %s is %ux%u, %s is %ux%u\n", command.expectedPath.c_str(),
                    expected->width, expected->height, command.actualPath.c_str(), actual->width,
                    actual->height);
        printError("the images differ in size, so no pixel was compared" +
                   std::string(command.out.empty() ? "" : " and no heat map written"));
        return kExitFailure;
    }
    const io::ImageComparison& c = judgement->comparison;
    std::printf("max difference per channel: R %u, G %u, B %u, A %u\n", c.channelMax[0],
                c.channelMax[1], c.channelMax[2], c.channelMax[3]);
    std::printf("differing pixels: %llu of %llu (fraction %.6g) differ by more than %u\n",
                static_cast<unsigned long long>(c.differingPixels),
                static_cast<unsigned long long>(uint64_t{expected->width} * expected->height),
                c.differingFraction, command.tolerance);
    if (std::isinf(c.psnr)) {
        std::printf("PSNR: inf dB (identical)\n");
    } else {
        std::printf("PSNR: %.2f dB\n", c.psnr);
    }
    if (!command.out.empty()) {
        if (!io::writePng(command.out, c.diff, &error)) {
            printError(error);
            return kExitUsage;
        }
        std::printf("wrote %s\n", command.out.c_str());
    }
    if (!judgement->within) {
        char text[160];
        std::snprintf(text, sizeof(text),
                      "outside tolerance: %.6g of the pixels differ by more than %u, more than "
                      "--max-fraction %.6g",
                      c.differingFraction, command.tolerance, command.maxFraction);
        std::printf("%s\n", text);
        return kExitFailure;
    }
    std::printf("within tolerance\n");
    return kExitOk;
}

}  // namespace morph::app
