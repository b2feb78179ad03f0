// Bounded work on any input: crafted images cannot corrupt memory, special files
// cannot block or exhaust the loaders, and oversized files and images are refused
// before they are read or decoded.
#include "base/files.h"
#include "io/image_file.h"
#include "io/io.h"
#include "io/obj.h"
#include "scene/scene.h"
#include "support/flat_png.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

using namespace lanterne;
using lanterne::test::TempDir;

namespace {

// The image crashers live with the fuzzer's findings (the replay test runs them too).
const std::filesystem::path kCrashers =
    std::filesystem::path(LANTERNE_SOURCE_DIR) / "fuzz" / "crashers" / "image";

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

std::string make_fifo(const TempDir& dir, const std::string& name) {
    const std::string path = dir.path(name);
    EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0) << path;
    return path;
}

// Runs `load` and says whether it returned within a few seconds. A loader that
// blocks on the FIFO is released by opening and closing its write end, so that a
// failing test still ends.
template <class Load> bool returns_promptly(const std::vector<std::string>& fifos, Load load) {
    auto done = std::async(std::launch::async, load);
    if (done.wait_for(std::chrono::seconds(5)) == std::future_status::ready)
        return true;
    while (done.wait_for(std::chrono::milliseconds(10)) != std::future_status::ready)
        for (const std::string& fifo : fifos) {
            int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
            if (fd >= 0)
                ::close(fd);
        }
    return false;
}

// PNG chunks as flat_png writes them (length, type, data, CRC).
using test::flat_png_detail::big_endian;
std::string png_chunk(const std::string& type, const std::string& data) {
    return test::flat_png_detail::chunk(type, data);
}

// A valid PNG header for a `side`x`side` RGBA image whose pixel data is a few
// bytes: decoding it would allocate the whole image first.
std::string png_claiming(std::uint32_t side) {
    const std::string ihdr = big_endian(side) + big_endian(side) + std::string("\x08\x06\0\0\0", 5);
    return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) +
           png_chunk("IDAT", std::string("\x78\x9c\x03\0\0\0\0\x01", 8)) + png_chunk("IEND", "");
}

} // namespace

TEST(InputLimits, JpegWithHuffmanTableOverrunIsRejectedNamingTheFile) {
    // Debian 12's stb_image writes past its Huffman table for both of these.
    for (const char* name : {"dht_overflow.jpg", "dht_counts_over_256.jpg"}) {
        const std::string path = (kCrashers / name).string();
        Diagnostics diag;
        Image image = load_image(path, "scene.json", "/materials/a/diffuse", diag);
        EXPECT_TRUE(image.empty()) << name;
        ASSERT_EQ(diag.size(), 1u) << diag.to_string();
        const std::string message = diag.items()[0].to_string();
        EXPECT_TRUE(contains(message, "scene.json: /materials/a/diffuse")) << message;
        EXPECT_TRUE(contains(message, "\"" + path + "\"")) << message;
        EXPECT_TRUE(contains(message, "JPEG")) << message;
    }
    Diagnostics diag;
    load_image((kCrashers / "dht_counts_over_256.jpg").string(), "f", "", diag);
    EXPECT_TRUE(contains(diag.to_string(), "has 510 codes, at most 256")) << diag.to_string();
}

// The fuzzer's findings in stb_image 2.27's PNM reader (a signed overflow reading a
// header number, a heap overrun on a 16-bit file) and PNG reader (a 321-byte file
// whose IDAT claims gigabytes, allocated before the file is checked to hold them).
TEST(InputLimits, FuzzerImageFindingsAreRefusedBeforeStbDecodes) {
    const struct {
        const char* file;
        const char* why;
    } cases[] = {
        {"pnm_header_number_overflow.pnm",
         "it is a PNM file; textures must be PNG, JPEG, TGA or BMP"},
        {"pnm_16bit_overrun.pnm", "it is a PNM file"},
        {"png_chunk_length_beyond_file.png", "truncated PNG: chunk at byte "},
    };
    for (const auto& c : cases) {
        Diagnostics diag;
        Image image =
            load_image((kCrashers / c.file).string(), "scene.json", "/materials/a/diffuse", diag);
        EXPECT_TRUE(image.empty()) << c.file;
        EXPECT_TRUE(contains(diag.to_string(), c.why)) << c.file << ": " << diag.to_string();
    }
}

TEST(InputLimits, TheRareStbFormatsAreRefusedByTheirSignature) {
    TempDir dir;
    const struct {
        const char* header;
        std::size_t size;
        const char* format;
    } cases[] = {{"8BPS\0\1", 6, "PSD"},          {"\x53\x80\xF6\x34PICT", 8, "Softimage PIC"},
                 {"P5\n1 1\n255\n\0", 12, "PNM"}, {"P6\n1 1\n255\n\0\0\0", 14, "PNM"},
                 {"GIF89a\1\0\1\0", 10, "GIF"},   {"#?RADIANCE\n", 11, "Radiance HDR"},
                 {"#?RGBE\n", 7, "Radiance HDR"}};
    for (const auto& c : cases) {
        Diagnostics diag;
        load_image(dir.write("x.img", std::string(c.header, c.size)), "f", "", diag);
        EXPECT_TRUE(contains(diag.to_string(), std::string("it is a ") + c.format + " file"))
            << c.format << ": " << diag.to_string();
    }
}

TEST(InputLimits, PngChunksAreWalkedBeforeStb) {
    TempDir dir;
    const std::uint8_t pixels[16] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 9, 9, 9, 255};
    const std::string ok = dir.path("ok.png");
    std::string error;
    ASSERT_TRUE(write_png_atomic(ok, 2, 2, 4, pixels, &error)) << error;
    std::string good;
    ASSERT_TRUE(read_regular_file(ok, kMaxImageBytes, &good, &error)) << error;
    {
        Diagnostics diag;
        EXPECT_FALSE(load_image(ok, "f", "", diag).empty()) << diag.to_string();
    }
    // An IDAT claiming 4 GB in a file of a few dozen bytes.
    const std::string header = good.substr(0, 8 + 25);
    const std::string huge = header + big_endian(0xFFFFFFF0u) + "IDAT" + std::string(16, '\0');
    // A chunk that stops before its checksum, and one cut inside its header.
    const std::string no_crc = good.substr(0, good.size() - 12 - 2);
    const std::string cut_header = good.substr(0, 8 + 25 + 5);
    const struct {
        std::string bytes;
        const char* why;
    } cases[] = {{huge, "chunk at byte 33 claims 4294967280 bytes, 16 remain"},
                 {no_crc, "truncated PNG"},
                 {cut_header, "truncated PNG: chunk header cut short at byte 33"}};
    for (const auto& c : cases) {
        Diagnostics diag;
        load_image(dir.write("bad.png", c.bytes), "f", "", diag);
        EXPECT_TRUE(contains(diag.to_string(), c.why)) << c.why << ": " << diag.to_string();
    }
}

// The same files reached through an OBJ's MTL, as a downloaded model brings them:
// a warning at the MTL line, and the model still loads without the image.
TEST(InputLimits, JpegCrasherThroughAnMtlIsAWarningAndTheModelLoads) {
    TempDir dir;
    std::filesystem::copy(kCrashers / "dht_overflow.jpg", dir.path("bad.jpg"));
    dir.write("m.mtl", "newmtl a\nKd 1 1 1\nmap_Kd bad.jpg\n");
    dir.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                       "usemtl a\nf 1/1 2/2 3/3\n");
    Diagnostics diag;
    Scene scene =
        load_scene(dir.write("s.json", R"({"camera": {}, "lights": [{"position": [0, 0, 1]}],
                                "objects": [{"mesh": "m.obj"}]})"),
                   diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    ASSERT_EQ(diag.warnings().size(), 1u) << diag.warnings_to_string();
    EXPECT_EQ(diag.warnings()[0].line, 3);
    EXPECT_TRUE(contains(diag.warnings()[0].message, "JPEG")) << diag.warnings()[0].message;
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(scene.meshes[0].triangle_count(), 1u);
}

TEST(InputLimits, FifoAsImageMeshOrSceneFailsWithoutBlocking) {
    TempDir dir;
    const std::string fifo = make_fifo(dir, "pipe");
    Diagnostics image_diag, mesh_diag, scene_diag;
    EXPECT_TRUE(returns_promptly({fifo}, [&] { load_image(fifo, "s.json", "/x", image_diag); }));
    EXPECT_TRUE(returns_promptly({fifo}, [&] {
        ObjModel model;
        load_obj(fifo, "s.json", "/objects/0/mesh", model, mesh_diag);
    }));
    EXPECT_TRUE(returns_promptly({fifo}, [&] { parse_scene(fifo, scene_diag); }));
    for (Diagnostics* diag : {&image_diag, &mesh_diag, &scene_diag}) {
        EXPECT_FALSE(diag->empty());
        EXPECT_TRUE(contains(diag->to_string(), fifo)) << diag->to_string();
        EXPECT_TRUE(contains(diag->to_string(), "is a FIFO (named pipe), not a regular file"))
            << diag->to_string();
    }
}

TEST(InputLimits, FifoAsProgramOrUnusedTextureFailsWithoutBlocking) {
    TempDir dir;
    make_fifo(dir, "unused.png");
    make_fifo(dir, "light.vp");
    const std::string fragment = dir.write("light.fp", "!!ARBfp1.0\nEND\n");
    dir.write("quad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string scene = dir.write("scene.json", R"({
  "materials": {
    "unused": {"diffuse": "unused.png"},
    "programmed": {"program": {"vertex": "light.vp", "fragment": "light.fp"}}
  },
  "objects": [{"mesh": "quad.obj", "material": "programmed"}]
})");
    Diagnostics diag;
    EXPECT_TRUE(returns_promptly({dir.path("unused.png"), dir.path("light.vp")},
                                 [&] { load_scene(scene, diag); }));
    const std::string report = diag.to_string();
    EXPECT_TRUE(contains(report, "/materials/unused/diffuse: cannot read image \"" +
                                     dir.path("unused.png") + "\": is a FIFO"))
        << report;
    EXPECT_TRUE(contains(report, "/materials/programmed/program/vertex: cannot read vertex "
                                 "program \"" +
                                     dir.path("light.vp") + "\": is a FIFO"))
        << report;
}

TEST(InputLimits, DeviceAsImageOrMeshIsRejected) {
    Diagnostics image_diag, mesh_diag;
    EXPECT_TRUE(load_image("/dev/zero", "s.json", "/x", image_diag).empty());
    ObjModel model;
    EXPECT_FALSE(load_obj("/dev/zero", "s.json", "/y", model, mesh_diag));
    EXPECT_EQ(image_diag.items().at(0).message,
              "cannot read image \"/dev/zero\": is a device, not a regular file");
    EXPECT_EQ(mesh_diag.items().at(0).message,
              "cannot read OBJ \"/dev/zero\": is a device, not a regular file");
}

TEST(InputLimits, FileOverItsLimitIsRejectedBeforeReading) {
    TempDir dir;
    const std::string small = dir.write("small.txt", "0123456789");
    std::string bytes, error;
    EXPECT_TRUE(read_regular_file(small, 10, &bytes, &error)) << error;
    EXPECT_EQ(bytes, "0123456789");
    EXPECT_FALSE(read_regular_file(small, 9, &bytes, &error));
    EXPECT_EQ(error, "is 10 bytes, more than the 9 bytes limit");

    // Sparse: 300 MiB claimed, no disk used. A reader that reads first and checks
    // after would allocate all of it.
    const std::string huge = dir.write("huge.png", "");
    std::filesystem::resize_file(huge, 300 * kMiB);
    Diagnostics diag;
    EXPECT_TRUE(load_image(huge, "s.json", "/x", diag).empty());
    EXPECT_EQ(diag.items().at(0).message,
              "cannot read image \"" + huge + "\": is 300 MiB, more than the 256 MiB limit");
}

TEST(InputLimits, ImageClaimingTooManyPixelsIsRejectedFromItsHeader) {
    TempDir dir;
    const std::string bomb = dir.write("bomb.png", png_claiming(16384));
    EXPECT_LT(std::filesystem::file_size(bomb), 100u);
    Diagnostics diag;
    EXPECT_TRUE(load_image(bomb, "s.json", "/materials/a/diffuse", diag).empty());
    ASSERT_EQ(diag.size(), 1u);
    EXPECT_EQ(diag.items()[0].message,
              "cannot decode image \"" + bomb +
                  "\": it is 16384x16384 pixels, more than the limit "
                  "of 67108864 pixels (8192x8192; --max-image-pixels raises it)");

    // Within the budget the same header decodes as far as its data goes.
    const std::string fine = dir.write("fine.png", png_claiming(2));
    Diagnostics fine_diag;
    load_image(fine, "f", "", fine_diag);
    EXPECT_FALSE(contains(fine_diag.to_string(), "more than the limit")) << fine_diag.to_string();
}

// The budget is the caller's: a load option lowers or raises it, and phase 2 applies it
// to every image a scene names.
TEST(InputLimits, ThePixelLimitIsALoadOption) {
    TempDir dir;
    const std::string bomb = dir.write("bomb.png", png_claiming(16384));
    Diagnostics raised;
    load_image(bomb, "f", "", raised, {}, 16384LL * 16384);
    EXPECT_FALSE(contains(raised.to_string(), "more than the limit")) << raised.to_string();

    const std::filesystem::path diffuse =
        std::filesystem::path(LANTERNE_TEST_DATA) / "assets" / "scene_diffuse.png";
    const std::string scene = dir.write(
        "s.json",
        R"({"camera": {}, "lights": [{"position": [0, 0, 1]}], "materials": {"m": {"diffuse": ")" +
            diffuse.string() + R"("}}, "objects": [{"mesh": ")" +
            (diffuse.parent_path() / "scene_quad.obj").string() + R"(", "material": "m"}]})");
    int w = 0, h = 0;
    {
        Diagnostics diag;
        Image image = load_image(diffuse.string(), "f", "", diag);
        ASSERT_FALSE(image.empty()) << diag.to_string();
        w = image.width;
        h = image.height;
    }
    LoadOptions exact;
    exact.max_image_pixels = static_cast<long long>(w) * h;
    Diagnostics fits;
    load_scene(scene, fits, exact);
    EXPECT_TRUE(fits.empty()) << fits.to_string();
    LoadOptions lower = exact;
    lower.max_image_pixels -= 1;
    Diagnostics refused;
    load_scene(scene, refused, lower);
    EXPECT_TRUE(contains(refused.to_string(),
                         "/materials/m/diffuse: cannot decode image \"" + diffuse.string() +
                             "\": it is " + std::to_string(w) + "x" + std::to_string(h) +
                             " pixels, more than the limit of " +
                             std::to_string(exact.max_image_pixels - 1) + " pixels\n"))
        << refused.to_string();
}

// Issue 20: the scene's images are summed from their headers before any is decoded:
// the MTL maps of a mesh drawn without a material of its own count, and a file named
// twice counts once.
TEST(InputLimits, TheScenesImageBudgetCountsMtlMapsAndEachFileOnce) {
    TempDir dir;
    const std::filesystem::path assets = std::filesystem::path(LANTERNE_TEST_DATA) / "assets";
    // scene_mtl.obj's MTL maps: scene_diffuse.png 4x4, scene_gloss.png 2x2 and
    // scene_height.png 4x4; the JSON material names scene_diffuse.png again.
    const std::string scene = dir.write(
        "s.json", R"({"camera": {}, "lights": [{"position": [0, 0, 1]}], "materials": {"m": )"
                  R"({"diffuse": ")" +
                      (assets / "scene_diffuse.png").string() + R"("}}, "objects": [{"mesh": ")" +
                      (assets / "scene_mtl.obj").string() + R"("}, {"mesh": ")" +
                      (assets / "scene_quad.obj").string() + R"(", "material": "m"}]})");
    LoadOptions fits;
    fits.max_total_image_pixels = 16 + 4 + 16;
    Diagnostics fit;
    load_scene(scene, fit, fits);
    EXPECT_TRUE(fit.empty()) << fit.to_string();

    LoadOptions over = fits;
    over.max_total_image_pixels -= 1;
    Diagnostics refused;
    load_scene(scene, refused, over);
    ASSERT_EQ(refused.size(), 1u) << refused.to_string();
    const std::string message = refused.items()[0].message;
    EXPECT_TRUE(contains(message, "3 images decode to 36 pixels together, more than the limit of "
                                  "35 pixels for a scene (--max-total-image-pixels): "))
        << message;
    for (const char* name :
         {"scene_diffuse.png\" 4x4", "scene_gloss.png\" 2x2", "scene_height.png\" 4x4"})
        EXPECT_TRUE(contains(message, name)) << message;
}

// Without keep_images (lanterne check) every image is decoded, so a corrupt one is
// an error as always, and freed: the textures keep their size, which the precision
// warnings read, and no pixels.
TEST(InputLimits, ALoadThatKeepsNoImagesKeepsTheirSizes) {
    const std::filesystem::path assets = std::filesystem::path(LANTERNE_TEST_DATA) / "assets";
    TempDir dir;
    auto scene_with = [&](const std::string& image) {
        return dir.write("s.json",
                         R"({"camera": {}, "lights": [{"position": [0, 0, 1]}], "materials": )"
                         R"({"m": {"diffuse": ")" +
                             image + R"("}}, "objects": [{"mesh": ")" +
                             (assets / "scene_quad.obj").string() + R"(", "material": "m"}]})");
    };
    LoadOptions options;
    options.keep_images = false;
    Diagnostics diag;
    Scene scene = load_scene(scene_with((assets / "scene_diffuse.png").string()), diag, options);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    ASSERT_EQ(scene.textures.size(), 1u);
    EXPECT_EQ(scene.textures[0].image.width, 4);
    EXPECT_EQ(scene.textures[0].image.height, 4);
    EXPECT_TRUE(scene.textures[0].image.rgba.empty());

    Diagnostics corrupt;
    load_scene(scene_with((assets / "scene_truncated.png").string()), corrupt, options);
    EXPECT_TRUE(contains(corrupt.to_string(), "/materials/m/diffuse: cannot decode image"))
        << corrupt.to_string();
}
