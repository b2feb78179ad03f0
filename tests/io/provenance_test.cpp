// Provenance: every entity the loader creates carries where the scene names it (file
// and JSON pointer), so that errors found after parsing, such as the back end's
// refusal of a mesh or a texture, name that place.
#include "io/image_file.h"
#include "io/io.h"
#include "scene/builder.h"
#include "scene/scene.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using namespace lanterne;
using test::TempDir;

const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";

void write_png(const std::string& path) {
    const std::vector<std::uint8_t> pixels(2 * 2 * 4, 200);
    std::string error;
    ASSERT_TRUE(write_png_atomic(path, 2, 2, 4, pixels.data(), &error)) << error;
}

struct Loaded {
    TempDir dir;
    std::string file;
    Scene scene;
};

// One object with a JSON material and texture, one whose material and texture come
// from its OBJ's MTL file, and one light.
void load_named_scene(Loaded& out) {
    write_png(out.dir.path("d.png"));
    write_png(out.dir.path("k.png"));
    out.dir.write("a.obj", std::string(kTriangle) + "f 1/1 2/2 3/3\n");
    out.dir.write("b.mtl", "newmtl m\nmap_Kd k.png\n");
    out.dir.write("b.obj", std::string("mtllib b.mtl\n") + kTriangle + "usemtl m\nf 1/1 2/2 3/3\n");
    out.file = out.dir.write("scene.json", R"({"materials": {"stone": {"diffuse": "d.png"}},
        "objects": [{"mesh": "a.obj", "material": "stone"}, {"mesh": "b.obj"}],
        "lights": [{"position": [0, 2, 2]}]})");
    Diagnostics diag;
    out.scene = load_scene(out.file, diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
}

const Texture& texture_named(const Scene& scene, const std::string& file) {
    for (const Texture& t : scene.textures)
        if (t.path.size() >= file.size() &&
            t.path.compare(t.path.size() - file.size(), file.size(), file) == 0)
            return t;
    ADD_FAILURE() << "no texture " << file;
    static const Texture none;
    return none;
}

TEST(Provenance, EveryEntityTheLoaderMakesCarriesItsFileAndPointer) {
    Loaded l;
    load_named_scene(l);
    const Scene& s = l.scene;
    ASSERT_EQ(s.objects.size(), 2u);
    EXPECT_EQ(s.objects[0].where.file, l.file);
    EXPECT_EQ(s.objects[0].where.pointer, "/objects/0");
    EXPECT_EQ(s.objects[1].where.pointer, "/objects/1");
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.lights[0].where.file, l.file);
    EXPECT_EQ(s.lights[0].where.pointer, "/lights/0");
    EXPECT_EQ(s.materials.at(0).where.pointer, "/materials/stone");
    ASSERT_EQ(s.mesh_sources.size(), s.mesh_paths.size());
    EXPECT_EQ(s.mesh_sources[0].file, l.file);
    EXPECT_EQ(s.mesh_sources[0].pointer, "/objects/0/mesh");
    EXPECT_EQ(s.mesh_sources[1].pointer, "/objects/1/mesh");

    const Texture& named = texture_named(s, "d.png");
    EXPECT_EQ(named.where.file, l.file);
    EXPECT_EQ(named.where.pointer, "/materials/stone/diffuse");
    // The MTL file's texture and material: where the scene names their OBJ.
    const Texture& from_mtl = texture_named(s, "k.png");
    EXPECT_EQ(from_mtl.where.file, l.file);
    EXPECT_EQ(from_mtl.where.pointer, "/objects/1/mesh");
    bool mtl_material = false;
    for (const Material& m : s.materials)
        if (m.name == "b/m") {
            mtl_material = true;
            EXPECT_EQ(m.where.pointer, "/objects/1/mesh");
        }
    EXPECT_TRUE(mtl_material);
}

// What the back end reports when the GPU refuses a mesh's buffers or a texture
// (Renderer's upload_meshes and upload_textures): the scene file and the pointer.
TEST(Provenance, AnErrorAfterLoadingNamesTheJsonPointer) {
    Loaded l;
    load_named_scene(l);
    Diagnostics diag;
    report_at(diag, mesh_source(l.scene, 1), "the GPU refused this mesh's buffers");
    report_at(diag, texture_source(texture_named(l.scene, "d.png")),
              "the GPU refused this texture");
    ASSERT_EQ(diag.items().size(), 2u);
    EXPECT_EQ(diag.items()[0].to_string(),
              l.file + ": /objects/1/mesh: the GPU refused this mesh's buffers");
    EXPECT_EQ(diag.items()[1].to_string(),
              l.file + ": /materials/stone/diffuse: the GPU refused this texture");
}

// A scene built in code has no scene file to point into: the mesh's or the image's
// own file is named, as before provenance.
TEST(Provenance, WithoutOneTheErrorNamesTheAssetsOwnFile) {
    Scene scene;
    scene.file = "built in code";
    SceneBuilder builder(scene);
    builder.add_mesh("<generated box>", Mesh{});
    builder.finish();
    Texture texture;
    texture.path = "wall.png";
    Diagnostics diag;
    report_at(diag, mesh_source(scene, 0), "refused");
    report_at(diag, texture_source(texture), "refused");
    report_at(diag, mesh_source(scene, 5), "refused");
    ASSERT_EQ(diag.items().size(), 3u);
    EXPECT_EQ(diag.items()[0].to_string(), "<generated box>: refused");
    EXPECT_EQ(diag.items()[1].to_string(), "wall.png: refused");
    EXPECT_EQ(diag.items()[2].to_string(), "built in code: refused");
}

// Phase 2 reports from the same provenance: an image that does not decode, at the
// pointer that named it.
TEST(Provenance, PhaseTwoReportsAnUnreadableImageAtItsPointer) {
    TempDir dir;
    dir.write("d.png", "not a png");
    dir.write("a.obj", std::string(kTriangle) + "f 1/1 2/2 3/3\n");
    const std::string file =
        dir.write("scene.json", R"({"materials": {"stone": {"diffuse": "d.png"}},
        "objects": [{"mesh": "a.obj", "material": "stone"}]})");
    Diagnostics diag;
    load_scene(file, diag);
    ASSERT_EQ(diag.items().size(), 1u) << diag.to_string();
    EXPECT_EQ(diag.items()[0].file, file);
    EXPECT_EQ(diag.items()[0].path, "/materials/stone/diffuse");
}

} // namespace
