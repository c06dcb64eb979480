// How vkmorph includes tinygltf (Debian's header-only /usr/include/tiny_gltf.h, v2.7.0), in the
// one place every user shares: tinygltf_impl.cpp (which defines TINYGLTF_IMPLEMENTATION first)
// and the glTF reader (io/gltf/context.h). The options change inline code of the header (TinyGLTF's
// default callbacks), so they must be the same in every translation unit (the one-definition rule).
//
// - No stb_image / stb_image_write in tinygltf: it never decodes an image. io/gltf/resources.cpp
//   installs an image callback that only keeps the bytes of data: URI images, and
//   io/gltf/materials.cpp decodes the images that drawn primitives use (io/texture_image.h: PNG
//   and JPEG, size-checked before decoding) from those bytes, from buffer views it has checked,
//   or from files read through the same sandbox as buffers.
// - TINYGLTF_NO_EXTERNAL_IMAGE: tinygltf never opens an external image file, so a texture URI
//   reaches the file system only through that sandbox.
//
// tinygltf is third-party code that does not build cleanly under our warning flags, so its
// warnings are silenced around the include only.
#pragma once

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
