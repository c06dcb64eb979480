#include "io/mtl_loader.h"

#include <algorithm>
#include <cmath>

#include "io/confined_path.h"
#include "io/file_read.h"
#include "io/messages.h"
#include "io/obj_text.h"

namespace morph::io {
namespace {

namespace fs = std::filesystem;

using obj_text::NumberStatus;
using obj_text::parseFloat;
using obj_text::Tokens;

// How many arguments each map_ option takes at most (the MTL spec, "Options for texture map
// statements"): -o, -s and -t take 1 to 3 numbers, so only numbers are taken for them.
int optionArguments(std::string_view option) {
    if (option == "-mm") {
        return 2;
    }
    if (option == "-o" || option == "-s" || option == "-t") {
        return 3;
    }
    if (option == "-blendu" || option == "-blendv" || option == "-bm" || option == "-boost" ||
        option == "-cc" || option == "-clamp" || option == "-imfchan" || option == "-texres") {
        return 1;
    }
    return -1;
}

bool isNumber(std::string_view token) {
    float value = 0.0f;
    return parseFloat(token, &value) == NumberStatus::Ok;
}

class MtlParser {
public:
    MtlParser(std::string_view fileName, fs::path folder, fs::path base, std::string* error)
        : mFileName(fileName), mFolder(std::move(folder)), mBase(std::move(base)), mError(error) {}

    bool parse(std::string_view text) {
        size_t position = 0;
        while (position < text.size()) {
            const size_t newline = text.find('\n', position);
            const size_t end = newline == std::string_view::npos ? text.size() : newline;
            std::string_view line = text.substr(position, end - position);
            position = end + 1;
            ++mLine;
            if (const size_t hash = line.find('#'); hash != std::string_view::npos) {
                line = line.substr(0, hash);
            }
            if (!parseLine(line)) {
                return false;
            }
        }
        for (MtlMaterial& m : materials) {
            finish(m);
        }
        return true;
    }

    std::vector<MtlMaterial> materials;

private:
    bool fail(const std::string& problem) {
        *mError = std::string(mFileName) + ":" + std::to_string(mLine) + ": " + problem;
        return false;
    }

    // Reads exactly `count` numbers after `keyword` into out[].
    bool numbers(Tokens& tokens, std::string_view keyword, size_t count, float* out) {
        std::string_view token;
        for (size_t i = 0; i < count; ++i) {
            if (!tokens.next(&token)) {
                return fail("a `" + std::string(keyword) + "` line needs " + std::to_string(count) +
                            (count == 1 ? " number" : " numbers"));
            }
            if (parseFloat(token, &out[i]) != NumberStatus::Ok) {
                return fail("expected a finite number in a `" + std::string(keyword) +
                            "` line, found " + quote(token));
            }
        }
        return true;
    }

    bool inUnitRange(std::string_view keyword, float value) {
        if (value < 0.0f || value > 1.0f) {
            return fail("`" + std::string(keyword) + "` " + formatNumber(value) +
                        " is not in [0, 1]");
        }
        return true;
    }

    MtlMaterial* current(std::string_view keyword) {
        if (materials.empty()) {
            fail("`" + std::string(keyword) + "` before the first `newmtl`");
            return nullptr;
        }
        return &materials.back();
    }

    bool parseLine(std::string_view line) {
        Tokens tokens(line);
        std::string_view keyword;
        if (!tokens.next(&keyword)) {
            return true;
        }
        if (keyword == "newmtl") {
            const std::string_view name = tokens.rest();
            if (name.empty()) {
                return fail("`newmtl` needs a name");
            }
            MtlMaterial m;
            m.material = defaultObjMaterial();
            m.material.name = std::string(name);
            m.mtlFile = std::string(mFileName);
            materials.push_back(std::move(m));
            mOpacity.push_back({});
            return true;
        }
        if (keyword == "Kd") {
            MtlMaterial* m = current(keyword);
            float rgb[3] = {};
            if (m == nullptr || !numbers(tokens, keyword, 3, rgb)) {
                return false;
            }
            for (float c : rgb) {
                if (!inUnitRange(keyword, c)) {
                    return false;
                }
            }
            m->material.baseColorFactor = glm::vec4(rgb[0], rgb[1], rgb[2], 1.0f);
            return true;
        }
        if (keyword == "d" || keyword == "Tr") {
            MtlMaterial* m = current(keyword);
            float value = 0.0f;
            if (m == nullptr || !numbers(tokens, keyword, 1, &value) ||
                !inUnitRange(keyword, value)) {
                return false;
            }
            Opacity& opacity = mOpacity.back();
            if (keyword == "d") {
                opacity.dissolve = value;
            } else {
                opacity.transparency = value;
            }
            return true;
        }
        if (keyword == "Ns") {
            MtlMaterial* m = current(keyword);
            float ns = 0.0f;
            if (m == nullptr || !numbers(tokens, keyword, 1, &ns)) {
                return false;
            }
            m->material.roughnessFactor =
                std::clamp(1.0f - std::sqrt(std::max(ns, 0.0f)) / 30.0f, 0.0f, 1.0f);
            return true;
        }
        if (keyword == "map_Kd") {
            MtlMaterial* m = current(keyword);
            return m != nullptr && parseMap(tokens, m);
        }
        return true;  // Ka, Ks, Ke, Ni, illum, other maps: nothing core's Material holds
    }

    bool parseMap(Tokens& tokens, MtlMaterial* m) {
        Tokens lookahead = tokens;
        std::string_view token;
        bool clamp = false;
        while (true) {
            Tokens before = lookahead;
            if (!lookahead.next(&token)) {
                return fail("`map_Kd` needs a file name");
            }
            const int arguments = token.size() > 1 && token[0] == '-' ? optionArguments(token) : -1;
            if (arguments < 0) {
                lookahead = before;  // the file name starts here
                break;
            }
            const bool numeric = token == "-o" || token == "-s" || token == "-t" ||
                                 token == "-mm" || token == "-bm" || token == "-boost" ||
                                 token == "-texres";
            const bool isClamp = token == "-clamp";
            for (int i = 0; i < arguments; ++i) {
                Tokens beforeArgument = lookahead;
                std::string_view argument;
                if (!lookahead.next(&argument)) {
                    return fail("`map_Kd` option " + quote(token) + " needs an argument");
                }
                if (numeric && i > 0 && !isNumber(argument)) {
                    lookahead = beforeArgument;  // -o u [v [w]]: the optional ones are numbers
                    break;
                }
                if (isClamp) {
                    clamp = argument == "on";
                }
            }
        }
        const std::string_view name = lookahead.rest();
        std::string why;
        fs::path resolved;
        if (!confinedPath(mFolder, mBase, name, &resolved, &why)) {
            return fail("map_Kd " + quoteEscaped(name) + ": " + why +
                        "; textures must lie in the model's folder");
        }
        m->textureName = std::string(name);
        m->texturePath = resolved;
        m->textureLine = mLine;
        Texture texture;
        if (clamp) {
            texture.wrapS = TextureWrap::ClampToEdge;
            texture.wrapT = TextureWrap::ClampToEdge;
        }
        m->material.baseColorTexture = texture;  // the image is decoded when a face uses it
        return true;
    }

    // d wins over Tr (the spec's statement; Tr is an older exporter's inverse).
    void finish(MtlMaterial& m) {
        const size_t index = static_cast<size_t>(&m - materials.data());
        const Opacity& opacity = mOpacity[index];
        const float alpha = opacity.dissolve >= 0.0f       ? opacity.dissolve
                            : opacity.transparency >= 0.0f ? 1.0f - opacity.transparency
                                                           : 1.0f;
        m.material.baseColorFactor.a = alpha;
        m.material.alphaMode = alpha < 1.0f ? AlphaMode::Blend : AlphaMode::Opaque;
    }

    struct Opacity {
        float dissolve = -1.0f;      // d, or -1 when not given
        float transparency = -1.0f;  // Tr, or -1
    };

    std::string_view mFileName;
    fs::path mFolder;
    fs::path mBase;
    std::string* mError;
    uint64_t mLine = 0;
    std::vector<Opacity> mOpacity;  // per material
};

}  // namespace

Material defaultObjMaterial() {
    Material material;
    material.metallicFactor = 0.0f;
    material.doubleSided = true;
    return material;
}

std::optional<std::vector<MtlMaterial>> loadMtl(const fs::path& path, std::string_view displayName,
                                                const fs::path& folder, uint64_t maxFileBytes,
                                                std::string* error) {
    const std::optional<std::string> text = readFileBounded(path, maxFileBytes, error);
    if (!text) {
        return std::nullopt;
    }
    MtlParser parser(displayName, folder, path.parent_path(), error);
    if (!parser.parse(*text)) {
        return std::nullopt;
    }
    return std::move(parser.materials);
}

}  // namespace morph::io
