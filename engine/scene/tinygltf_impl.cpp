// The one translation unit that compiles tinygltf. Images are decoded by OpenImageIO
// through the loader hook (gltf_loader.cpp), so tinygltf's bundled stb_image is left out;
// Debian's libtinygltf shared library (built with stb_image) is deliberately not linked.
// TINYGLTF_NO_STB_IMAGE and TINYGLTF_NO_STB_IMAGE_WRITE are set for the whole target.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
