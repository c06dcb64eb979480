// A GIF read back with giflib, as a player sees it: the logical screen's size, each frame's
// pixels through its palette, the palette itself (local or global) and whether it was the frame's
// own, its delay and transparent index, and whether the NETSCAPE2.0 extension loops forever.
#pragma once

#include <gif_lib.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/image.h"

namespace morph::test {

struct DecodedGif {
    int width = 0;
    int height = 0;
    std::vector<Image> frames;
    std::vector<int> delays;              // centiseconds
    std::vector<int> transparentIndices;  // per frame: -1 for none
    std::vector<std::vector<std::array<uint8_t, 3>>> palettes;
    std::vector<bool> localPalettes;  // per frame: whether it carried its own colour table
    bool loopsForever = false;
};

inline DecodedGif decodeGif(const std::filesystem::path& path) {
    DecodedGif out;
    int code = 0;
    GifFileType* gif = DGifOpenFileName(path.c_str(), &code);
    EXPECT_NE(gif, nullptr) << path << ": " << GifErrorString(code);
    if (gif == nullptr) {
        return out;
    }
    EXPECT_EQ(DGifSlurp(gif), GIF_OK) << GifErrorString(gif->Error);
    out.width = gif->SWidth;
    out.height = gif->SHeight;
    for (int i = 0; i < gif->ImageCount; ++i) {
        const SavedImage& saved = gif->SavedImages[i];
        GraphicsControlBlock control{};
        if (DGifSavedExtensionToGCB(gif, i, &control) == GIF_OK) {
            out.delays.push_back(control.DelayTime);
            out.transparentIndices.push_back(control.TransparentColor);
        }
        for (int e = 0; e + 1 < saved.ExtensionBlockCount; ++e) {
            const ExtensionBlock& block = saved.ExtensionBlocks[e];
            if (block.Function == APPLICATION_EXT_FUNC_CODE && block.ByteCount == 11 &&
                std::string(reinterpret_cast<const char*>(block.Bytes), 11) == "NETSCAPE2.0") {
                const ExtensionBlock& data = saved.ExtensionBlocks[e + 1];
                out.loopsForever = data.ByteCount == 3 && data.Bytes[0] == 1 &&
                                   data.Bytes[1] == 0 && data.Bytes[2] == 0;
            }
        }
        const ColorMapObject* map =
            saved.ImageDesc.ColorMap != nullptr ? saved.ImageDesc.ColorMap : gif->SColorMap;
        out.localPalettes.push_back(saved.ImageDesc.ColorMap != nullptr);
        EXPECT_NE(map, nullptr) << path << ": frame " << i << " has no colour table";
        if (map == nullptr) {
            break;
        }
        std::vector<std::array<uint8_t, 3>> palette;
        for (int c = 0; c < map->ColorCount; ++c) {
            palette.push_back({map->Colors[c].Red, map->Colors[c].Green, map->Colors[c].Blue});
        }
        out.palettes.push_back(std::move(palette));
        Image frame;
        frame.width = static_cast<uint32_t>(saved.ImageDesc.Width);
        frame.height = static_cast<uint32_t>(saved.ImageDesc.Height);
        for (int p = 0; p < saved.ImageDesc.Width * saved.ImageDesc.Height; ++p) {
            const GifColorType c = map->Colors[saved.RasterBits[p]];
            frame.rgba.insert(frame.rgba.end(), {c.Red, c.Green, c.Blue, 255});
        }
        out.frames.push_back(std::move(frame));
    }
    DGifCloseFile(gif, &code);
    return out;
}

}  // namespace morph::test
