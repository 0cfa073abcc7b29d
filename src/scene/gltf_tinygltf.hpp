#pragma once
// Internal to crossray_scene: the one way to include tinygltf, so that every translation unit
// sees the same configuration (gltf_tinygltf.cpp compiles the implementation with it).
// tinygltf never decodes images (the texture library does, with OIIO) and never reads an
// image file: images are resolved by gltf_files.cpp, which also installs the only file
// callbacks tinygltf uses.
#ifndef TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE
#endif
#ifndef TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#endif
#ifndef TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#endif

#include <tiny_gltf.h>
