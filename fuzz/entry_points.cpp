#include "entry_points.h"

#include "base/diagnostics.h"
#include "gl/program_error.h"
#include "io/image_file.h"
#include "io/io.h"
#include "io/obj.h"
#include "report/report.h"
#include "scene/scene.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace lanterne::fuzz {

namespace fs = std::filesystem;

namespace {

void write_bytes(const std::string& path, const void* data, std::size_t size) {
    // Not write_file_atomic: its fsync would cost more than a run of the target.
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0)
        throw std::runtime_error("fuzz: cannot write " + path);
}

void write_text(const std::string& path, const std::string& text) {
    write_bytes(path, text.data(), text.size());
}

// This process's folder of fuzzed files, with the scene's small real assets; removed
// at exit. Private per process, so that libFuzzer's parallel jobs do not share files.
class Folder {
  public:
    Folder() {
        std::string pattern = (fs::temp_directory_path() / "lanterne_fuzz_XXXXXX").string();
        if (!::mkdtemp(pattern.data()))
            throw std::runtime_error("fuzz: cannot create a folder in " +
                                     fs::temp_directory_path().string());
        dir_ = pattern;
        write_text(path("model.obj"), "mtllib model.mtl\n"
                                      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                      "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                      "usemtl painted\nf 1/1 2/2 3/3\n"
                                      "usemtl carved\nf 1/1 3/3 4/4\n");
        write_text(path("model.mtl"), "newmtl painted\nKd 0.5 0.25 0.125\nNs 32\n"
                                      "map_Kd -s 2 2 diffuse.png\n"
                                      "newmtl carved\nbump -bm 2 height.png\n");
        write_image("diffuse.png", [](int x, int y, int c) { return (x * 60 + y * 20 + c * 80); });
        write_image("height.png", [](int x, int y, int) { return (x ^ y) * 60; });
        write_text(path("light.vp"), "!!ARBvp1.0\nMOV result.position, vertex.position;\nEND\n");
        write_text(path("light.fp"), "!!ARBfp1.0\nMOV result.color, fragment.color;\nEND\n");
    }
    ~Folder() {
        std::error_code ignored;
        fs::remove_all(dir_, ignored);
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }

  private:
    template <class Texel> void write_image(const std::string& name, Texel texel) {
        constexpr int kSide = 4;
        std::uint8_t rgba[kSide * kSide * 4];
        for (int y = 0; y < kSide; ++y)
            for (int x = 0; x < kSide; ++x)
                for (int c = 0; c < 4; ++c)
                    rgba[(y * kSide + x) * 4 + c] =
                        static_cast<std::uint8_t>(c == 3 ? 255 : texel(x, y, c) & 0xFF);
        std::string error;
        if (!write_png_atomic(path(name), kSide, kSide, 4, rgba, &error))
            throw std::runtime_error("fuzz: " + error);
    }
    fs::path dir_;
};

const Folder& folder() {
    static const Folder instance;
    return instance;
}

// Every message is formatted, as `lanterne check` would print it.
// Formats every message, as a program prints it, and checks what a terminal would
// get: no control character but the newlines that end the lines, whatever bytes the
// input put in its names (a finding aborts, so the fuzzer keeps it).
void print_nowhere(const Diagnostics& diag) {
    for (const std::string& text : {diag.to_string(), diag.warnings_to_string()})
        for (char c : text) {
            const auto byte = static_cast<unsigned char>(c);
            if ((byte < 0x20 && c != '\n') || byte == 0x7f) {
                std::fprintf(stderr, "a message holds control byte 0x%02x:\n%s", byte,
                             printable(text, true).c_str());
                std::abort();
            }
        }
}

} // namespace

int fuzz_scene(const std::uint8_t* data, std::size_t size) {
    const std::string path = folder().path("scene.json");
    write_bytes(path, data, size);
    Diagnostics diag;
    Scene scene = load_scene(path, diag);
    print_nowhere(diag);
    return 0;
}

int fuzz_capture_script(const std::uint8_t* data, std::size_t size) {
    const std::string path = folder().path("capture.json");
    write_bytes(path, data, size);
    Diagnostics diag;
    CaptureScript script = parse_capture_script(path, Camera{}, diag);
    print_nowhere(diag);
    return 0;
}

int fuzz_report(const std::uint8_t* data, std::size_t size) {
    const std::string path = folder().path("report.json");
    write_bytes(path, data, size);
    nlohmann::json report, merged;
    std::string error;
    if (report::read_report(path, &report, &error) &&
        report::merge_capture_reports({path}, {report}, true, &merged, &error))
        (void)merged.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
    return 0;
}

int fuzz_obj_mtl(const std::uint8_t* data, std::size_t size) {
    const std::string input(reinterpret_cast<const char*>(data), size);
    const std::size_t split = input.find(kObjMtlSeparator);
    const std::string obj = input.substr(0, split);
    const std::string mtl =
        split == std::string::npos ? "" : input.substr(split + std::strlen(kObjMtlSeparator));
    const std::string obj_path = folder().path("fuzzed.obj");
    write_text(obj_path, obj);
    write_text(folder().path("fuzzed.mtl"), mtl);
    Diagnostics diag;
    ObjModel model;
    if (load_obj(obj_path, "scene.json", "/objects/0/mesh", model, diag))
        apply_mtl_uv_transforms(model.materials, model.mesh);
    print_nowhere(diag);
    return 0;
}

int fuzz_image(const std::uint8_t* data, std::size_t size) {
    const std::string path = folder().path("image");
    write_bytes(path, data, size);
    Diagnostics diag;
    Image image = load_image(path, "scene.json", "/materials/0/diffuse", diag);
    print_nowhere(diag);
    // The per-pixel passes are linear in the pixels the decoder already allocated: on
    // the largest images they only slow the fuzzer down.
    constexpr long long kPassPixels = 1 << 16;
    if (image.empty() || static_cast<long long>(image.width) * image.height > kPassPixels)
        return 0;
    Image copy = image;
    flip_green(copy);
    invert_colors(copy);
    volatile float mean = mean_color(copy).x;
    (void)mean;
    Image normals = normal_map_from_height(image, 3.0f);
    Image small = downscaled_to_fit(normals, 7);
    volatile float texel = small.texel(small.width, -1).y;
    (void)texel;
    return 0;
}

int fuzz_program_error(const std::uint8_t* data, std::size_t size) {
    int position = -1;
    if (size >= 4) {
        position = static_cast<int>(std::uint32_t(data[0]) | std::uint32_t(data[1]) << 8 |
                                    std::uint32_t(data[2]) << 16 | std::uint32_t(data[3]) << 24);
        data += 4;
        size -= 4;
    }
    const std::string rest(reinterpret_cast<const char*>(data), size);
    const std::size_t nul = rest.find('\0');
    gl::ProgramError error;
    error.file = "light.fp";
    error.driver_message = rest.substr(0, nul);
    const std::string source = nul == std::string::npos ? "" : rest.substr(nul + 1);
    gl::locate_program_error(source, position, &error);
    volatile std::size_t length = error.to_string().size();
    (void)length;
    return 0;
}

const std::vector<Target>& targets() {
    static const std::vector<Target> all = {
        {"scene", fuzz_scene}, {"capture_script", fuzz_capture_script}, {"obj_mtl", fuzz_obj_mtl},
        {"image", fuzz_image}, {"program_error", fuzz_program_error},   {"report", fuzz_report},
    };
    return all;
}

} // namespace lanterne::fuzz
