// SceneBuilder: the invariants a loaded scene keeps, written once for the JSON
// loader and for scenes built in code.
#include "content/content.h"
#include "scene/builder.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace lanterne;

namespace {

// A mesh of two submeshes (two materials of an OBJ).
Mesh two_part_mesh() {
    Mesh mesh = content::to_mesh(content::cube(1));
    Submesh first = mesh.submeshes[0], second = first;
    first.index_count = 18;
    second.first_index = 18;
    second.index_count = first.index_count;
    mesh.submeshes = {first, second};
    return mesh;
}

Material named(const std::string& name) {
    Material m;
    m.name = name;
    return m;
}

Object object_on(int mesh, int material, const std::string& name = "thing") {
    Object o;
    o.name = name;
    o.mesh = mesh;
    o.material = material;
    return o;
}

} // namespace

TEST(SceneBuilder, ResolvesSubmeshMaterialsFromTheObjectMaterial) {
    Scene scene;
    SceneBuilder builder(scene);
    builder.add_material(named("a"));
    int b = builder.add_material(named("b"));
    int mesh = builder.add_mesh("<two parts>", two_part_mesh());
    builder.add_object(object_on(mesh, b));
    builder.finish();
    ASSERT_EQ(scene.objects.size(), 1u);
    EXPECT_EQ(scene.objects[0].submesh_materials, (std::vector<int>{b, b}));
    EXPECT_EQ(scene.objects[0].mesh_path, "<two parts>");
}

TEST(SceneBuilder, RejectsAnObjectWhoseMaterialIsOutOfRange) {
    Scene scene;
    SceneBuilder builder(scene);
    builder.add_material(named("only"));
    int mesh = builder.add_mesh("<cube>", content::to_mesh(content::cube(1)));
    EXPECT_THROW(builder.add_object(object_on(mesh, 1)), std::invalid_argument);
    EXPECT_THROW(builder.add_object(object_on(mesh, -2)), std::invalid_argument);
    EXPECT_TRUE(scene.objects.empty());
    // Changed behind the builder's back, finish() still catches it.
    builder.add_object(object_on(mesh, 0));
    scene.objects[0].material = 5;
    EXPECT_THROW(builder.finish(), std::logic_error);
}

TEST(SceneBuilder, RejectsAnObjectWhoseMeshIsOutOfRange) {
    Scene scene;
    SceneBuilder builder(scene);
    int material = builder.add_material(named("m"));
    EXPECT_THROW(builder.add_object(object_on(0, material)), std::invalid_argument);
}

TEST(SceneBuilder, RegistersEachTextureOncePerPathAndFlags) {
    Scene scene;
    SceneBuilder builder(scene);
    bool added = false;
    int a = builder.add_texture("t.png", false, false, &added);
    EXPECT_TRUE(added);
    EXPECT_EQ(builder.add_texture("t.png", false, false, &added), a);
    EXPECT_FALSE(added);
    EXPECT_NE(builder.add_texture("t.png", true, false), a);
    EXPECT_NE(builder.add_texture("t.png", false, true), a);
    EXPECT_EQ(scene.textures.size(), 3u);
    builder.finish();

    // A texture pushed twice behind the builder's back is caught.
    scene.textures.push_back(scene.textures[0]);
    EXPECT_THROW(SceneBuilder(scene).finish(), std::logic_error);
}

TEST(SceneBuilder, ObjectsWithoutMaterialNeedOnePerSubmesh) {
    Scene scene;
    SceneBuilder builder(scene);
    int mesh = builder.add_mesh("<two parts>", two_part_mesh());
    builder.add_object(object_on(mesh, -1));
    EXPECT_THROW(builder.finish(), std::logic_error);
    int fallback = builder.default_material();
    EXPECT_EQ(builder.default_material(), fallback); // made once
    EXPECT_EQ(scene.materials[static_cast<std::size_t>(fallback)].name, "default");
    scene.objects[0].submesh_materials = {fallback, fallback};
    builder.finish();
}

TEST(SceneBuilder, MeshesComeInOrderOfFirstUse) {
    Scene scene;
    SceneBuilder builder(scene);
    int material = builder.add_material(named("m"));
    builder.add_mesh("<first>", content::to_mesh(content::cube(1)));
    int second = builder.add_mesh("<second>", content::to_mesh(content::cube(1)));
    builder.add_object(object_on(second, material));
    EXPECT_THROW(builder.finish(), std::logic_error);
}

TEST(SceneBuilder, RejectsASlotWithAMissingTexture) {
    Scene scene;
    SceneBuilder builder(scene);
    Material m = named("m");
    m.diffuse.kind = Slot::Kind::Texture;
    m.diffuse.texture = 0;
    builder.add_material(std::move(m));
    EXPECT_THROW(builder.finish(), std::logic_error);
    builder.add_texture("diffuse.png");
    builder.finish();
}

TEST(SceneBuilder, FillsMeshesThatPhaseOneNamed) {
    Scene scene;
    scene.mesh_paths = {"a.obj"};
    SceneBuilder builder(scene);
    ASSERT_EQ(scene.meshes.size(), 1u);
    builder.set_mesh(0, content::to_mesh(content::cube(2)));
    EXPECT_EQ(scene.meshes[0].triangle_count(), 48u);
    EXPECT_THROW(builder.set_mesh(1, Mesh{}), std::invalid_argument);
}

TEST(SceneBuilder, TheGeneratedHallKeepsEveryInvariant) {
    content::HallOptions options;
    options.objects = 30;
    options.lights = 4;
    options.big_mesh_triangles = 2000;
    options.content_dir = LANTERNE_SOURCE_DIR "/content";
    Diagnostics diag;
    Scene hall = content::make_hall(options, diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    EXPECT_NO_THROW(SceneBuilder(hall).finish());
}
