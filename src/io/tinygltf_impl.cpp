// The one translation unit that compiles tinygltf's implementation; libtinygltf.so is not
// linked, so the options in io/tinygltf_include.h are ours. The file system is reached only
// through the callbacks gltf_loader.cpp installs, which confine external buffers to the asset's
// folder (CVE-2022-3008 came from tinygltf's default path expansion).
#define TINYGLTF_IMPLEMENTATION
#include "io/tinygltf_include.h"
