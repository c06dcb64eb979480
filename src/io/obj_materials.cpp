#include "io/obj_materials.h"

#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

#include "io/confined_path.h"
#include "io/file_read.h"
#include "io/messages.h"
#include "io/mtl_loader.h"
#include "io/texture_image.h"

namespace morph::io {
namespace {

namespace fs = std::filesystem;

constexpr int kDefaultSlot = -1;

// Reads every mtllib of the OBJ, in order; a name defined twice keeps its first definition.
bool loadLibraries(const fs::path& objPath, const fs::path& folder, const ObjMaterialUse& use,
                   const ObjLimits& limits, std::vector<MtlMaterial>* materials,
                   std::string* error) {
    const std::string objName = objPath.string();
    for (const ObjMaterialUse::Library& library : use.libraries) {
        const std::string where = objName + ":" + std::to_string(library.line) + ": ";
        std::string why;
        fs::path resolved;
        if (!confinedPath(folder, folder, library.name, &resolved, &why)) {
            *error = where + "mtllib " + quoteEscaped(library.name) + ": " + why +
                     "; material libraries must lie in the model's folder";
            return false;
        }
        const std::string display = (objPath.parent_path() / library.name).string();
        std::string problem;
        std::optional<std::vector<MtlMaterial>> loaded =
            loadMtl(resolved, display, folder, limits.maxFileBytes, &problem);
        if (!loaded) {
            *error = where + "mtllib: " + problem;
            return false;
        }
        for (MtlMaterial& m : *loaded) {
            materials->push_back(std::move(m));
        }
    }
    return true;
}

// Decodes the map_Kd image of `m` into its material, sharing images between materials that
// name the same file.
bool decodeTexture(MtlMaterial& m, const std::string& mtlName, const ObjLimits& limits,
                   std::map<fs::path, std::shared_ptr<const Image>>& images, std::string* error) {
    if (!m.material.baseColorTexture) {
        return true;
    }
    std::shared_ptr<const Image>& image = images[m.texturePath];
    if (!image) {
        const std::string where = mtlName + ":" + std::to_string(m.textureLine) + ": map_Kd " +
                                  quoteEscaped(m.textureName);
        std::string problem;
        const std::optional<std::string> bytes =
            readFileBounded(m.texturePath, limits.maxFileBytes, &problem);
        if (!bytes) {
            *error = where + ": " + problem;
            return false;
        }
        std::optional<Image> decoded = decodeTextureImage(
            std::span(reinterpret_cast<const uint8_t*>(bytes->data()), bytes->size()), "",
            &problem);
        if (!decoded) {
            *error = where + ": " + problem;
            return false;
        }
        image = std::make_shared<const Image>(std::move(*decoded));
    }
    m.material.baseColorTexture->image = image;
    return true;
}

// Appends a drawn copy of vertex `source`: its neutral vertex, every target's delta and every
// extra's values and deltas.
void appendCopy(MorphMesh& mesh, uint32_t source) {
    mesh.neutral.push_back(mesh.neutral[source]);
    for (MorphTarget& target : mesh.targets) {
        target.deltas.push_back(target.deltas[source]);
    }
    for (ExtraAttribute& extra : mesh.extras) {
        const size_t c = extra.components;
        for (size_t i = 0; i < c; ++i) {
            extra.neutral.push_back(extra.neutral[source * c + i]);
        }
        for (std::vector<float>& deltas : extra.targetDeltas) {
            for (size_t i = 0; !deltas.empty() && i < c; ++i) {
                deltas.push_back(deltas[source * c + i]);
            }
        }
    }
    mesh.seamCopyOf.push_back(source);
}

// TEXCOORD_0 from the corners' `vt`, splitting vertices at UV seams: the first `vt` a file
// vertex is seen with keeps the vertex, each further distinct one gets a copy.
void addTexcoords(MorphMesh& mesh) {
    const uint32_t fileVertices = mesh.vertexCount();
    std::vector<uint32_t> firstTexcoord(fileVertices, kNoTexcoord);
    std::vector<bool> seen(fileVertices, false);
    std::unordered_map<uint64_t, uint32_t> copies;  // (vertex << 32 | vt) -> drawn vertex
    std::vector<uint32_t> drawnCorners(mesh.faceIndices.size());
    std::vector<uint32_t> texcoordOfDrawn;
    for (size_t corner = 0; corner < mesh.faceIndices.size(); ++corner) {
        const uint32_t v = mesh.faceIndices[corner];
        const uint32_t t = mesh.faceTexcoordIndices[corner];
        if (!seen[v]) {
            seen[v] = true;
            firstTexcoord[v] = t;
            drawnCorners[corner] = v;
        } else if (firstTexcoord[v] == t) {
            drawnCorners[corner] = v;
        } else {
            const uint64_t key = uint64_t{v} << 32 | t;
            auto [it, inserted] = copies.try_emplace(key, mesh.vertexCount());
            if (inserted) {
                appendCopy(mesh, v);
                texcoordOfDrawn.push_back(t);
            }
            drawnCorners[corner] = it->second;
        }
    }
    ExtraAttribute uv;
    uv.semantic = "TEXCOORD_0";
    uv.components = 2;
    uv.neutral.reserve(size_t{mesh.vertexCount()} * 2);
    uv.targetDeltas.resize(mesh.targets.size());
    const auto append = [&](uint32_t t) {
        if (t == kNoTexcoord) {
            uv.neutral.insert(uv.neutral.end(), {0.0f, 0.0f});
            return;
        }
        const glm::vec2 st = mesh.objTexcoords[t];
        uv.neutral.insert(uv.neutral.end(), {st.x, 1.0f - st.y});
    };
    for (uint32_t v = 0; v < fileVertices; ++v) {
        append(firstTexcoord[v]);
    }
    for (uint32_t t : texcoordOfDrawn) {
        append(t);
    }
    mesh.extras.push_back(std::move(uv));
    if (!mesh.seamCopyOf.empty()) {
        Mesh faces;
        faces.faceSizes = mesh.faceSizes;
        faces.faceIndices = std::move(drawnCorners);
        triangulateFaces(faces);  // the same fans as the file's faces, on the drawn vertices
        mesh.triangleIndices = std::move(faces.triangleIndices);
    }
}

}  // namespace

bool attachObjMaterials(const fs::path& objPath, const ObjMaterialUse& use, const ObjLimits& limits,
                        MorphMesh* mesh, std::string* error) {
    if (use.libraries.empty()) {
        return true;
    }
    fs::path folder;
    std::string problem;
    if (!canonicalFolderOf(objPath, &folder, &problem)) {
        *error = objPath.string() + ": " + problem;
        return false;
    }
    std::vector<MtlMaterial> library;
    if (!loadLibraries(objPath, folder, use, limits, &library, error)) {
        return false;
    }
    std::unordered_map<std::string, size_t> byName;
    for (size_t i = 0; i < library.size(); ++i) {
        byName.try_emplace(library[i].material.name, i);
    }

    // Per face, its slot in mesh->materials, which lists the materials in order of first use.
    const size_t faceCount = mesh->faceSizes.size();
    std::vector<int> faceSlot(faceCount, kDefaultSlot);
    std::vector<int> slotOfLibrary(library.size(), kDefaultSlot);
    std::vector<size_t> libraryOfSlot;
    int defaultSlot = kDefaultSlot;
    for (size_t r = 0; r < use.runs.size(); ++r) {
        const ObjMaterialUse::Run& run = use.runs[r];
        const auto found = byName.find(run.name);
        if (found == byName.end()) {
            std::string names;
            for (const ObjMaterialUse::Library& l : use.libraries) {
                names += (names.empty() ? "" : ", ") + quoteEscaped(l.name);
            }
            *error = objPath.string() + ":" + std::to_string(run.line) + ": usemtl " +
                     quote(run.name) + " names no material of its mtllib files (" + names + ")";
            return false;
        }
        int& slot = slotOfLibrary[found->second];
        const uint32_t end =
            r + 1 < use.runs.size() ? use.runs[r + 1].firstFace : static_cast<uint32_t>(faceCount);
        if (run.firstFace == end) {
            continue;  // a usemtl followed by no face draws nothing
        }
        if (slot == kDefaultSlot) {
            slot = static_cast<int>(libraryOfSlot.size());
            libraryOfSlot.push_back(found->second);
        }
        for (uint32_t f = run.firstFace; f < end; ++f) {
            faceSlot[f] = slot;
        }
    }
    const uint32_t firstRunFace =
        use.runs.empty() ? static_cast<uint32_t>(faceCount) : use.runs.front().firstFace;
    if (firstRunFace > 0) {
        defaultSlot = static_cast<int>(libraryOfSlot.size());
        for (uint32_t f = 0; f < firstRunFace; ++f) {
            faceSlot[f] = defaultSlot;
        }
    }

    std::map<fs::path, std::shared_ptr<const Image>> images;
    bool textured = false;
    mesh->materials.clear();
    for (size_t index : libraryOfSlot) {
        MtlMaterial& m = library[index];
        if (mesh->objTexcoords.empty()) {
            m.material.baseColorTexture.reset();  // no `vt`: nothing to map it with
        }
        if (!decodeTexture(m, m.mtlFile, limits, images, error)) {
            return false;
        }
        textured = textured || m.material.baseColorTexture.has_value();
        mesh->materials.push_back(m.material);
    }
    if (defaultSlot != kDefaultSlot) {
        mesh->materials.push_back(defaultObjMaterial());
    }

    // One range per run of faces with the same slot; face f has faceSizes[f] - 2 triangles.
    mesh->materialRanges.clear();
    uint32_t index = 0;
    for (size_t f = 0; f < faceCount; ++f) {
        const uint32_t count = 3 * (mesh->faceSizes[f] - 2);
        const auto slot = static_cast<uint32_t>(faceSlot[f]);
        if (mesh->materialRanges.empty() || mesh->materialRanges.back().material != slot) {
            mesh->materialRanges.push_back({index, 0, slot});
        }
        mesh->materialRanges.back().indexCount += count;
        index += count;
    }
    if (textured) {
        addTexcoords(*mesh);
    }
    return true;
}

}  // namespace morph::io
