// The header-only libraries the engine uses, compiled here with the engine's flags
// instead of linked from Debian's shared libraries (libstb, libtinyobjloader), so that
// the sanitizers and libFuzzer's coverage see into them: the JPEG overrun of issue 11
// was in stb_image. Same headers as the shared build, so the same decoder.
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
