// The files a loaded scene is made of, as the player watches them: the MTL files are
// those the OBJs' mtllib lines name, not guessed from the mesh's name.
#include "scene/scene.h"

#include "io/io.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace lanterne {
namespace {

namespace fs = std::filesystem;

TEST(SceneFiles, MaterialLibrariesAreThoseTheObjNamesFoundOrNot) {
    test::TempDir dir;
    dir.write("materials/shared.mtl", "newmtl red\nKd 1 0 0\n");
    dir.write("crate.mtl", "newmtl decoy\n"); // the old guess: named like the mesh
    dir.write("crate.obj", "mtllib materials/shared.mtl\nmtllib later.mtl\n"
                           "mtllib materials/shared.mtl\n"
                           "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
    dir.write("copy.obj", "mtllib materials/shared.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string file =
        dir.write("scene.json", R"({"objects": [{"mesh": "crate.obj"}, {"mesh": "copy.obj"}]})");
    Diagnostics diag;
    LoadRecord record;
    load_scene(file, diag, {}, &record);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    auto normal = [](const std::string& p) { return fs::path(p).lexically_normal().string(); };
    std::vector<std::string> expected = {normal(dir.path("materials/shared.mtl")),
                                         normal(dir.path("later.mtl"))};
    std::vector<std::string> got;
    for (const std::string& p : record.material_libraries)
        got.push_back(normal(p));
    EXPECT_EQ(got, expected) << "once each, a missing one too, never the decoy";
}

} // namespace
} // namespace lanterne
