// make_content: writes the procedural textures and models the example scenes use.
//
//   make_content [output-directory]      (default: content)
//
// The generators are engine/content's (content.h); this program writes their
// output: textures/*.png through the engine's PNG writer, models/*.obj and the
// crate's MTL through its atomic file writer. Deterministic, so two runs give
// byte-identical files.

#include "base/files.h"
#include "content/content.h"
#include "io/image_file.h"

#include <stb_image_write.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
namespace content = lanterne::content;

[[noreturn]] void fail(const std::string& error) {
    std::fprintf(stderr, "make_content: %s\n", error.c_str());
    std::exit(1);
}

void write_textures(const fs::path& dir) {
    // The committed textures were encoded at stb's highest compression.
    stbi_write_png_compression_level = 9;
    for (const content::TextureFile& t : content::textures()) {
        const std::string path = (dir / t.file).string();
        std::string error;
        if (!lanterne::write_png_atomic(path, t.width, t.height, 3, t.rgb.data(), &error))
            fail(error);
        std::printf("%s\n", path.c_str());
    }
}

void write_models(const fs::path& dir) {
    std::vector<content::ModelFile> files;
    std::string error;
    if (!content::model_files(&files, &error))
        fail(error);
    for (const content::ModelFile& m : files) {
        const std::string path = (dir / m.file).string();
        if (!lanterne::write_file_atomic(path, m.text, &error))
            fail(error);
        std::printf("%s\n", path.c_str());
    }
}

} // namespace

int main(int argc, char** argv) {
    if (argc > 2 ||
        (argc == 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help"))) {
        std::fprintf(stderr, "usage: make_content [output-directory]   (default: content)\n");
        return argc > 2 ? 2 : 0;
    }
    fs::path root = argc == 2 ? fs::path(argv[1]) : fs::path("content");
    fs::path tex = root / "textures", models = root / "models";
    std::error_code ec;
    fs::create_directories(tex, ec);
    fs::create_directories(models, ec);
    if (!fs::is_directory(tex) || !fs::is_directory(models)) {
        std::fprintf(stderr, "make_content: cannot create %s\n", root.string().c_str());
        return 1;
    }
    write_textures(tex);
    write_models(models);
    return 0;
}
