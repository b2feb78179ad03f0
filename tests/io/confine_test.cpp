// Loading confined to one folder (--confine): every file a scene, an OBJ's MTL or a
// capture script names must resolve, after symlinks, inside it; a file outside is an
// error where it is named and is never read, so no message quotes it.
#include "base/files.h"
#include "io/io.h"
#include "scene/scene.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

using namespace lanterne;
using lanterne::test::TempDir;

namespace fs = std::filesystem;

namespace {

const fs::path kAssets = fs::path(LANTERNE_TEST_DATA) / "assets";
const std::string kOutside = "that loading is confined to";
// A line of the files outside the folder: no message may quote it.
const std::string kSecret = "SECRET-CONTENT-never-echoed";

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// The error at `file` (and `pointer` or `line`), or null.
const Diagnostic* error_at(const Diagnostics& diag, const std::string& file,
                           const std::string& pointer, int line = 0) {
    for (const Diagnostic& d : diag.items())
        // A JSON pointer's error has its place in the scene too (issue 21).
        if (d.file == file && d.path == pointer && (!pointer.empty() || d.line == line))
            return &d;
    return nullptr;
}

// root/shared is the confinement folder, with a quad, an image and a program
// inside; root holds the same kinds of file outside it.
class Confined : public ::testing::Test {
  protected:
    void SetUp() override {
        shared = tmp.root() / "shared";
        fs::create_directories(shared);
        fs::copy_file(kAssets / "scene_quad.obj", shared / "quad.obj");
        fs::copy_file(kAssets / "scene_diffuse.png", shared / "diffuse.png");
        fs::copy_file(kAssets / "scene_light.vp", shared / "light.vp");
        fs::copy_file(kAssets / "scene_light.fp", shared / "light.fp");
        fs::copy_file(kAssets / "scene_quad.obj", tmp.root() / "secret.obj");
        fs::copy_file(kAssets / "scene_diffuse.png", tmp.root() / "secret.png");
        tmp.write("secret.vp", "!!ARBvp1.0\n" + kSecret + "\nEND\n");
        tmp.write("secret.mtl", "newmtl " + kSecret + "\nKd 1 0 0\n");
        std::string error;
        ASSERT_TRUE(Confinement::create(shared.string(), &options.confinement, &error)) << error;
    }

    // shared/scene.json with one object drawing `mesh`, with `material` when not empty.
    std::string scene_with(const std::string& mesh, const std::string& material = "") {
        std::string json = R"({"camera": {}, "lights": [{"position": [0, 0, 1]}], )";
        if (!material.empty())
            json += R"("materials": {"m": )" + material + "}, ";
        json += R"("objects": [{"mesh": ")" + mesh + "\"" +
                (material.empty() ? "" : R"(, "material": "m")") + "}]}";
        return tmp.write("shared/scene.json", json);
    }

    TempDir tmp;
    fs::path shared;
    LoadOptions options;
};

TEST_F(Confined, FilesInsideTheFolderLoad) {
    fs::create_symlink("quad.obj", shared / "alias.obj"); // a link inside, to a file inside
    fs::create_directories(shared / "maps");
    fs::copy_file(kAssets / "scene_diffuse.png", shared / "maps" / "d.png");
    fs::create_directory_symlink("maps", shared / "textures"); // a folder link inside
    tmp.write("shared/m.obj", "mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
    tmp.write("shared/m.mtl", "newmtl a\nmap_Kd textures/d.png\n");
    const std::string scene = tmp.write("shared/scene.json",
                                        R"({"camera": {}, "lights": [{"position": [0, 0, 1]}],
            "materials": {"m": {"diffuse": "textures/d.png",
                                "program": {"vertex": "light.vp", "fragment": "light.fp"}}},
            "objects": [{"mesh": "alias.obj", "material": "m"}, {"mesh": "m.obj"}]})");
    Diagnostics diag;
    Scene s = load_scene(scene, diag, options);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    EXPECT_EQ(s.meshes.size(), 2u);
    EXPECT_FALSE(s.materials[0].program.vertex_source.empty());
}

TEST_F(Confined, AParentEscapeIsAnErrorAtItsPointer) {
    Diagnostics diag;
    const std::string scene = scene_with("../secret.obj", R"({"diffuse": "../secret.png"})");
    load_scene(scene, diag, options);
    const Diagnostic* mesh = error_at(diag, scene, "/objects/0/mesh");
    ASSERT_NE(mesh, nullptr) << diag.to_string();
    EXPECT_TRUE(
        contains(mesh->message, "is outside the folder \"" + shared.string() + "\" " + kOutside))
        << mesh->message;
    const Diagnostic* image = error_at(diag, scene, "/materials/m/diffuse");
    ASSERT_NE(image, nullptr) << diag.to_string();
    EXPECT_TRUE(contains(image->message, kOutside)) << image->message;
}

TEST_F(Confined, AnAbsolutePathOutsideIsRefused) {
    Diagnostics diag;
    const std::string scene = scene_with((tmp.root() / "secret.obj").string());
    load_scene(scene, diag, options);
    const Diagnostic* mesh = error_at(diag, scene, "/objects/0/mesh");
    ASSERT_NE(mesh, nullptr) << diag.to_string();
    EXPECT_TRUE(contains(mesh->message, kOutside)) << mesh->message;
}

TEST_F(Confined, AMissingFileOutsideIsOutsideNotMissing) {
    // Whether a file exists outside the folder is none of the scene's business.
    Diagnostics diag;
    const std::string scene = scene_with("../nothing/here.obj");
    load_scene(scene, diag, options);
    const Diagnostic* mesh = error_at(diag, scene, "/objects/0/mesh");
    ASSERT_NE(mesh, nullptr) << diag.to_string();
    EXPECT_TRUE(contains(mesh->message, kOutside)) << mesh->message;
}

TEST_F(Confined, AFileSymlinkOutOfTheFolderIsRefused) {
    fs::create_symlink(tmp.root() / "secret.obj", shared / "link.obj");
    Diagnostics diag;
    const std::string scene = scene_with("link.obj");
    load_scene(scene, diag, options);
    const Diagnostic* mesh = error_at(diag, scene, "/objects/0/mesh");
    ASSERT_NE(mesh, nullptr) << diag.to_string();
    EXPECT_TRUE(contains(mesh->message, kOutside)) << mesh->message;
    // Where the link leads is not said.
    EXPECT_FALSE(contains(mesh->message, "secret")) << mesh->message;
}

// A symlink planted inside could otherwise probe what exists outside: one to a missing
// file and one to an existing file (or to a folder that cannot be searched) must read
// the same.
TEST_F(Confined, SymlinksOutTellNothingOfWhatExistsThere) {
    fs::create_symlink(tmp.root() / "secret.obj", shared / "exists.obj");
    fs::create_symlink(tmp.root() / "no-such.obj", shared / "dangling.obj");
    fs::create_symlink("../missing-folder/x.obj", shared / "dangling-relative.obj");
    // Folder links: to a folder outside that exists, and to one that does not.
    fs::create_directory_symlink(tmp.root(), shared / "folder");
    fs::create_directory_symlink(tmp.root() / "no-such-folder", shared / "no-folder");
    std::string exists, dangling, relative, in_folder, in_no_folder;
    for (auto [link, out] :
         {std::pair{"exists.obj", &exists}, std::pair{"dangling.obj", &dangling},
          std::pair{"dangling-relative.obj", &relative}, std::pair{"folder/none.obj", &in_folder},
          std::pair{"no-folder/none.obj", &in_no_folder}}) {
        std::string bytes;
        EXPECT_FALSE(read_regular_file((shared / link).string(), kMaxMeshBytes, &bytes, out,
                                       options.confinement))
            << link;
    }
    EXPECT_TRUE(contains(exists, kOutside)) << exists;
    EXPECT_EQ(dangling, exists);
    EXPECT_EQ(relative, exists);
    EXPECT_EQ(in_folder, exists);
    EXPECT_EQ(in_no_folder, exists);
}

// The kernel follows a folder link before "..": link/../x is beside the link's target,
// not beside the link, and that is the file the check must judge.
TEST_F(Confined, ParentAfterAFolderLinkIsJudgedWhereItLeads) {
    fs::create_directories(tmp.root() / "elsewhere" / "sub");
    fs::create_directory_symlink(tmp.root() / "elsewhere" / "sub", shared / "sub");
    fs::copy_file(kAssets / "scene_quad.obj", tmp.root() / "elsewhere" / "quad.obj");
    // Spelled, shared/sub/../quad.obj is shared/quad.obj (which exists, inside); opened,
    // it is elsewhere/quad.obj, outside.
    std::string bytes, why;
    EXPECT_FALSE(read_regular_file((shared / "sub" / ".." / "quad.obj").string(), kMaxMeshBytes,
                                   &bytes, &why, options.confinement));
    EXPECT_TRUE(contains(why, kOutside)) << why;
    EXPECT_TRUE(bytes.empty());
}

// The kernel refuses "missing/../x", "file/../x" and "file/": so does the confined
// reader, rather than tidying them into a path that opens; and a walk through folders
// outside is "outside" whatever they hold.
TEST_F(Confined, PathsTheKernelRefusesStayRefused) {
    const std::string inside = shared.string();
    for (const std::string& path :
         {inside + "/missing/../diffuse.png", inside + "/quad.obj/../diffuse.png",
          inside + "/diffuse.png/"}) {
        std::string bytes, why;
        EXPECT_FALSE(read_regular_file(path, kMaxImageBytes, &bytes, &why, options.confinement))
            << path;
        EXPECT_FALSE(contains(why, kOutside)) << path << ": " << why;
    }
    const std::string through = (tmp.root() / "no-such" / ".." / "shared" / "diffuse.png").string();
    std::string bytes, why;
    EXPECT_FALSE(read_regular_file(through, kMaxImageBytes, &bytes, &why, options.confinement));
    EXPECT_TRUE(contains(why, kOutside)) << why;
}

TEST_F(Confined, AFolderSymlinkOutOfTheFolderIsRefused) {
    fs::create_directories(tmp.root() / "elsewhere");
    fs::copy_file(kAssets / "scene_quad.obj", tmp.root() / "elsewhere" / "quad.obj");
    fs::create_directory_symlink(tmp.root() / "elsewhere", shared / "sub");
    Diagnostics diag;
    const std::string scene = scene_with("sub/quad.obj");
    load_scene(scene, diag, options);
    const Diagnostic* mesh = error_at(diag, scene, "/objects/0/mesh");
    ASSERT_NE(mesh, nullptr) << diag.to_string();
    EXPECT_TRUE(contains(mesh->message, kOutside)) << mesh->message;
}

TEST_F(Confined, AFolderBesideItWhoseNameStartsTheSameIsOutside) {
    fs::create_directories(tmp.root() / "shared-old");
    fs::copy_file(kAssets / "scene_quad.obj", tmp.root() / "shared-old" / "quad.obj");
    Diagnostics diag;
    const std::string scene = scene_with("../shared-old/quad.obj");
    load_scene(scene, diag, options);
    ASSERT_NE(error_at(diag, scene, "/objects/0/mesh"), nullptr) << diag.to_string();
}

TEST_F(Confined, AnUnusedTextureOutsideIsRefusedToo) {
    // Only opened to check it exists, as unused textures are: still refused.
    const std::string scene = tmp.write("shared/scene.json",
                                        R"({"camera": {}, "lights": [{"position": [0, 0, 1]}],
            "materials": {"unused": {"diffuse": "../secret.png"}},
            "objects": [{"mesh": "quad.obj"}]})");
    Diagnostics diag;
    load_scene(scene, diag, options);
    const Diagnostic* image = error_at(diag, scene, "/materials/unused/diffuse");
    ASSERT_NE(image, nullptr) << diag.to_string();
    EXPECT_TRUE(contains(image->message, kOutside)) << image->message;
}

TEST_F(Confined, AnMtlMapOutsideIsAnErrorAtItsLine) {
    // A missing map is only a warning; one outside the folder fails the load.
    const std::string obj =
        tmp.write("shared/m.obj", "mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
    const std::string mtl = tmp.write("shared/m.mtl", "newmtl a\nKd 1 1 1\nmap_Kd ../secret.png\n");
    Diagnostics diag;
    load_scene(scene_with("m.obj"), diag, options);
    const Diagnostic* map = error_at(diag, mtl, "", 3);
    ASSERT_NE(map, nullptr) << diag.to_string();
    EXPECT_EQ(map->message, "map_Kd \"../secret.png\" is outside the folder \"" + shared.string() +
                                "\" " + kOutside);
    EXPECT_EQ(diag.size(), 1u) << diag.to_string();
}

TEST_F(Confined, AnMtllibOutsideIsAnErrorAtItsLine) {
    const std::string obj = tmp.write(
        "shared/m.obj", "# a model\nmtllib ../secret.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
    Diagnostics diag;
    Scene s = load_scene(scene_with("m.obj"), diag, options);
    const Diagnostic* library = error_at(diag, obj, "", 2);
    ASSERT_NE(library, nullptr) << diag.to_string();
    EXPECT_EQ(library->message, "mtllib \"../secret.mtl\" is outside the folder \"" +
                                    shared.string() + "\" " + kOutside);
    // Never read: neither the scan nor tinyobj's reader saw its material.
    EXPECT_FALSE(contains(diag.to_string() + diag.warnings_to_string(), kSecret));
    for (const Material& m : s.materials)
        EXPECT_FALSE(contains(m.name, kSecret));
}

TEST_F(Confined, AProgramOutsideIsRefusedBeforeItIsRead) {
    Diagnostics diag;
    const std::string scene = scene_with(
        "quad.obj", R"({"program": {"vertex": "../secret.vp", "fragment": "light.fp"}})");
    Scene s = load_scene(scene, diag, options);
    const Diagnostic* vertex = error_at(diag, scene, "/materials/m/program/vertex");
    ASSERT_NE(vertex, nullptr) << diag.to_string();
    EXPECT_TRUE(contains(vertex->message, kOutside)) << vertex->message;
    // The text the GL loader would quote a line of, on a compile error, was never read.
    EXPECT_TRUE(s.materials.at(0).program.vertex_source.empty());
    EXPECT_FALSE(contains(diag.to_string(), kSecret));
}

TEST_F(Confined, TheSceneFileItselfMustBeInside) {
    // Malformed JSON outside: its parse error would quote the text it stopped at.
    const std::string scene = tmp.write("scene.json", "{\"camera\": " + kSecret + "}");
    Diagnostics diag;
    load_scene(scene, diag, options);
    const Diagnostic* file = error_at(diag, scene, "");
    ASSERT_NE(file, nullptr) << diag.to_string();
    EXPECT_TRUE(contains(file->message, "cannot read scene file: is outside")) << file->message;
    EXPECT_FALSE(contains(diag.to_string(), kSecret)) << diag.to_string();
}

TEST_F(Confined, ACaptureScriptOutsideIsRefusedUnread) {
    const std::string script = tmp.write("script.json", "{\"frames\": " + kSecret + "}");
    Diagnostics diag;
    parse_capture_script(script, Camera{}, diag, options);
    const Diagnostic* file = error_at(diag, script, "");
    ASSERT_NE(file, nullptr) << diag.to_string();
    EXPECT_TRUE(contains(file->message, "cannot read capture script: is outside")) << file->message;
    EXPECT_FALSE(contains(diag.to_string(), kSecret)) << diag.to_string();

    // The same script inside loads.
    Diagnostics inside;
    parse_capture_script(tmp.write("shared/script.json", R"({"frames": [{"time": 1}]})"), Camera{},
                         inside, options);
    EXPECT_TRUE(inside.empty()) << inside.to_string();
}

TEST_F(Confined, TheFolderMayBeGivenThroughASymlink) {
    fs::create_directory_symlink(shared, tmp.root() / "link-to-shared");
    LoadOptions linked;
    std::string error;
    ASSERT_TRUE(
        Confinement::create((tmp.root() / "link-to-shared").string(), &linked.confinement, &error))
        << error;
    EXPECT_EQ(linked.confinement.folder(), (tmp.root() / "link-to-shared").string());
    Diagnostics diag;
    load_scene(scene_with("quad.obj"), diag, linked);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    Diagnostics through_link;
    load_scene((tmp.root() / "link-to-shared" / "scene.json").string(), through_link, linked);
    EXPECT_TRUE(through_link.empty()) << through_link.to_string();
    Diagnostics escape;
    load_scene(scene_with("../secret.obj"), escape, linked);
    EXPECT_TRUE(escape.contains(kOutside)) << escape.to_string();
}

TEST_F(Confined, AFolderThatDoesNotExistOrIsAFileIsRefused) {
    Confinement confinement;
    std::string error;
    EXPECT_FALSE(Confinement::create((tmp.root() / "nope").string(), &confinement, &error));
    EXPECT_EQ(error, "no such folder");
    EXPECT_FALSE(Confinement::create((tmp.root() / "secret.obj").string(), &confinement, &error));
    EXPECT_EQ(error, "not a folder");
    EXPECT_FALSE(confinement.active());
}

TEST_F(Confined, TheBoundedReaderRefusesAFileOutside) {
    // The one reader every loader goes through refuses, whichever loader forgets.
    std::string bytes, error;
    EXPECT_FALSE(
        read_regular_file(tmp.path("secret.vp"), 1024, &bytes, &error, options.confinement));
    EXPECT_TRUE(contains(error, kOutside)) << error;
    EXPECT_TRUE(bytes.empty());
    EXPECT_FALSE(readable_regular_file(tmp.path("secret.vp"), &error, options.confinement));
    EXPECT_TRUE(contains(error, kOutside)) << error;
    EXPECT_TRUE(read_regular_file((shared / "light.vp").string(), 1024, &bytes, &error,
                                  options.confinement))
        << error;
    EXPECT_FALSE(bytes.empty());
    // Unconfined, the same file reads.
    EXPECT_TRUE(read_regular_file(tmp.path("secret.vp"), 1024, &bytes, &error)) << error;
}

TEST(Unconfined, ScenesMayNameAnyReadableFile) {
    // The default trusts the scene's author: the same escape loads.
    TempDir tmp;
    fs::copy_file(kAssets / "scene_quad.obj", tmp.root() / "quad.obj");
    const std::string scene =
        tmp.write("shared/scene.json", R"({"camera": {}, "lights": [{"position": [0, 0, 1]}],
                                          "objects": [{"mesh": "../quad.obj"}]})");
    Diagnostics diag;
    load_scene(scene, diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
}

} // namespace
