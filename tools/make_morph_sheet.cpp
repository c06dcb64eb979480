// vkmorph_make_morph_sheet OUT.glb [--vertices N] [--targets K] [--amplitude A]: writes the
// generated timing file of tools/morph_sheet_gltf.h (N small triangles' vertices on a curved
// sheet, K dense POSITION targets, a looping weights animation). Not committed: a 10^6-vertex,
// 8-target file is 120 MB, and this writes it in a few seconds.
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "io/atomic_file.h"
#include "tools/morph_sheet_gltf.h"

namespace {

bool parseNumber(std::string_view text, double* value) {
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
    return ec == std::errc() && ptr == end && !text.empty();
}

int usage() {
    std::fprintf(stderr,
                 "usage: vkmorph_make_morph_sheet OUT.glb [--vertices N (default 1e6, 3..1e7)] "
                 "[--targets K (default 8, 1..64)] [--amplitude A (default 0.05, 0..1)]\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || argc % 2 != 0) {
        return usage();
    }
    morph::morph_sheet::Spec spec;
    for (int i = 2; i + 1 < argc; i += 2) {
        const std::string_view option = argv[i];
        double value = 0.0;
        if (!parseNumber(argv[i + 1], &value)) {
            return usage();
        }
        if (option == "--vertices" && value >= 3 && value <= 1e7) {
            spec.vertexCount = static_cast<uint32_t>(value);
        } else if (option == "--targets" && value >= 1 && value <= 64) {
            spec.targetCount = static_cast<uint32_t>(value);
        } else if (option == "--amplitude" && value >= 0 && value <= 1) {
            spec.amplitude = value;
        } else {
            return usage();
        }
    }
    std::string error;
    if (!morph::io::writeFileAtomically(argv[1], morph::morph_sheet::makeGlb(spec), &error)) {
        std::fprintf(stderr, "vkmorph_make_morph_sheet: %s\n", error.c_str());
        return 1;
    }
    std::printf("wrote %s: %u vertices, %u targets, amplitude %g\n", argv[1], spec.vertexCount,
                spec.targetCount, spec.amplitude);
    return 0;
}
