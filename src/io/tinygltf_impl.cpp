// The one translation unit that compiles tinygltf's implementation (Debian's header-only
// /usr/include/tiny_gltf.h, v2.7.0; libtinygltf.so is not linked, so the options below are ours).
//
// - No stb_image / stb_image_write: vkmorph draws geometry only, so images are never decoded;
//   io/gltf_loader.cpp installs a no-op image callback (tinygltf requires one for images stored in
//   buffer views).
// - TINYGLTF_NO_EXTERNAL_IMAGE: external image files are never opened, so a texture URI cannot
//   make the loader touch the file system at all.
// - The file system is reached only through the callbacks gltf_loader.cpp installs, which confine
//   external buffers to the asset's folder (CVE-2022-3008 came from the default path expansion).
//
// gltf_loader.cpp defines the same TINYGLTF_NO_* options before its include: they change inline
// code of the header, which must be the same in every translation unit.
//
// tinygltf is third-party code that does not build cleanly under our warning flags, so its
// warnings are silenced here and in gltf_loader.cpp only, around the include.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <tiny_gltf.h>
#pragma GCC diagnostic pop
