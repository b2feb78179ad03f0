// Scene loading: phase 1 (JSON to structs, validation, errors with file and JSON
// pointer), phase 2 (meshes, MTL materials, images, programs), and the state queries.
#include "io/image_file.h"
#include "io/io.h"
#include "scene/scene.h"
#include "scene/state.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

using namespace lanterne;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string data(const std::string& relative) {
    return (fs::path(LANTERNE_TEST_DATA) / relative).lexically_normal().string();
}

using test::TempDir;

// Runs the body with the working directory set to `dir`, restoring it after.
class ScopedCwd {
  public:
    explicit ScopedCwd(const std::string& dir) : saved_(fs::current_path()) {
        fs::current_path(dir);
    }
    ~ScopedCwd() {
        std::error_code ec;
        fs::current_path(saved_, ec);
    }

  private:
    fs::path saved_;
};

// The errors of `json` as a scene, each as "<pointer>: <message>" (the file, a temp
// path, is checked separately).
struct Parsed {
    Scene scene;
    Diagnostics diag;
    std::string file;
    std::vector<std::string> errors; // "pointer: message"
};

Parsed parse_text(const std::string& json) {
    TempDir dir;
    Parsed p;
    p.file = dir.write("scene.json", json);
    p.scene = parse_scene(p.file, p.diag);
    for (const Diagnostic& d : p.diag.items()) {
        EXPECT_EQ(d.file, p.file) << d.to_string();
        p.errors.push_back(d.path + ": " + d.message);
    }
    return p;
}

void expect_vec(const glm::dvec3& actual, const glm::dvec3& expected, double eps = 1e-9) {
    EXPECT_NEAR(actual.x, expected.x, eps);
    EXPECT_NEAR(actual.y, expected.y, eps);
    EXPECT_NEAR(actual.z, expected.z, eps);
}

void expect_vec(const glm::vec3& actual, const glm::vec3& expected, float eps = 1e-6f) {
    EXPECT_NEAR(actual.x, expected.x, eps);
    EXPECT_NEAR(actual.y, expected.y, eps);
    EXPECT_NEAR(actual.z, expected.z, eps);
}

const Material* find_material(const Scene& scene, const std::string& name) {
    for (const Material& m : scene.materials)
        if (m.name == name)
            return &m;
    return nullptr;
}

const Diagnostic* find_error(const Diagnostics& diag, const std::string& pointer) {
    for (const Diagnostic& d : diag.items())
        if (d.path == pointer)
            return &d;
    return nullptr;
}

bool starts_with(const std::string& text, const std::string& prefix) {
    return text.compare(0, prefix.size(), prefix) == 0;
}

// ---------------------------------------------------------------------------
// Phase 1: a valid scene
// ---------------------------------------------------------------------------

TEST(SceneParse, FullSceneParsesEveryValue) {
    const std::string file = data("scenes/full.json");
    Diagnostics diag;
    Scene s = parse_scene(file, diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();

    EXPECT_EQ(s.file, file);
    EXPECT_EQ(s.directory, data("scenes"));

    // Camera, with the orbit's derived center, radius and phase.
    expect_vec(s.camera.position, {1, 2, 6});
    expect_vec(s.camera.target, {0, 0.5, 0});
    expect_vec(s.camera.up, {0, 1, 0});
    EXPECT_DOUBLE_EQ(s.camera.fov_y_deg, 45.0);
    EXPECT_DOUBLE_EQ(s.camera.near.value_or(-1.0), 0.1);
    EXPECT_DOUBLE_EQ(s.camera.far.value_or(-1.0), 50.0);
    ASSERT_TRUE(s.camera.motion.orbit.has_value());
    EXPECT_FALSE(s.camera.motion.path.has_value());
    const Orbit& co = *s.camera.motion.orbit;
    expect_vec(co.center, {0, 2, 0});
    expect_vec(co.axis, {0, 1, 0});
    EXPECT_NEAR(co.radius, std::sqrt(37.0), 1e-12);
    EXPECT_DOUBLE_EQ(co.period_s, 20.0);
    // u = +X, v = cross(Y, X) = -Z; (1, 0, 6) has u = 1, v = -6.
    EXPECT_NEAR(co.phase_deg, std::atan2(-6.0, 1.0) * 180.0 / kPi, 1e-9);

    expect_vec(s.ambient, glm::vec3(0.1f, 0.2f, 0.3f));

    // Textures: deduplicated by (path, flip_green, from_height), in order of first use.
    const std::string diffuse = data("assets/scene_diffuse.png");
    const std::string normal = data("assets/scene_normal.png");
    const std::string height = data("assets/scene_height.png");
    const std::string gloss = data("assets/scene_gloss.png");
    ASSERT_EQ(s.textures.size(), 5u);
    EXPECT_EQ(s.textures[0].path, diffuse);
    EXPECT_EQ(s.textures[1].path, normal);
    EXPECT_TRUE(s.textures[1].flip_green);
    EXPECT_FALSE(s.textures[1].from_height);
    EXPECT_EQ(s.textures[2].path, height);
    EXPECT_FALSE(s.textures[2].from_height);
    EXPECT_EQ(s.textures[3].path, gloss);
    EXPECT_EQ(s.textures[4].path, height);
    EXPECT_TRUE(s.textures[4].from_height);
    EXPECT_FALSE(s.textures[4].flip_green);
    for (const Texture& t : s.textures)
        EXPECT_TRUE(t.image.empty()) << "phase 1 opens no file";

    ASSERT_EQ(s.materials.size(), 2u);
    const Material& stone = s.materials[0];
    EXPECT_EQ(stone.name, "stone");
    EXPECT_EQ(stone.diffuse.kind, Slot::Kind::Texture);
    EXPECT_EQ(stone.diffuse.texture, 0);
    EXPECT_EQ(stone.normal.kind, Slot::Kind::Texture);
    EXPECT_EQ(stone.normal.texture, 1);
    EXPECT_EQ(stone.height.kind, Slot::Kind::Texture);
    EXPECT_EQ(stone.height.texture, 2);
    EXPECT_EQ(stone.gloss.kind, Slot::Kind::Constant);
    expect_vec(stone.gloss.constant, glm::vec3(0.5f, 0.4f, 0.3f));
    EXPECT_EQ(stone.emissive.kind, Slot::Kind::Constant);
    expect_vec(stone.emissive.constant, glm::vec3(0.25f));
    EXPECT_FLOAT_EQ(stone.specular_power, 32.0f);
    EXPECT_FLOAT_EQ(stone.parallax_scale, 0.05f);
    EXPECT_FLOAT_EQ(stone.parallax_bias, -0.025f);
    EXPECT_TRUE(stone.has_program);
    EXPECT_EQ(stone.program.vertex_path, data("assets/scene_light.vp"));
    EXPECT_EQ(stone.program.fragment_path, data("assets/scene_light.fp"));
    EXPECT_TRUE(stone.program.vertex_source.empty());

    const Material& carved = s.materials[1];
    EXPECT_EQ(carved.name, "carved");
    EXPECT_EQ(carved.diffuse.texture, 0); // shared with stone
    EXPECT_EQ(carved.height.texture, 2);
    EXPECT_EQ(carved.gloss.kind, Slot::Kind::Texture);
    EXPECT_EQ(carved.gloss.texture, 3);
    EXPECT_EQ(carved.emissive.kind, Slot::Kind::None); // null
    // No normal slot: derived from the height map.
    EXPECT_EQ(carved.normal.kind, Slot::Kind::Texture);
    EXPECT_EQ(carved.normal.texture, 4);
    EXPECT_FALSE(carved.has_program);
    EXPECT_FLOAT_EQ(carved.specular_power, 8.0f);

    // Objects; the mesh is shared, names default to the mesh's stem.
    ASSERT_EQ(s.mesh_paths.size(), 2u);
    EXPECT_EQ(s.mesh_paths[0], data("assets/scene_quad.obj"));
    EXPECT_EQ(s.mesh_paths[1], data("assets/scene_mtl.obj"));
    EXPECT_TRUE(s.meshes.empty());
    ASSERT_EQ(s.objects.size(), 3u);
    const Object& floor = s.objects[0];
    EXPECT_EQ(floor.name, "floor");
    EXPECT_EQ(floor.mesh_path, data("assets/scene_quad.obj"));
    EXPECT_EQ(floor.mesh, 0);
    EXPECT_EQ(floor.material, 0);
    expect_vec(floor.position, {1, 2, 3});
    expect_vec(floor.rotation_deg, {10, 20, 30});
    expect_vec(floor.scale, {2, 3, 4});
    EXPECT_FLOAT_EQ(floor.uv_scale.x, 4.0f);
    EXPECT_FLOAT_EQ(floor.uv_scale.y, 2.0f);
    const Object& second = s.objects[1];
    EXPECT_EQ(second.name, "scene_quad");
    EXPECT_EQ(second.mesh, 0);
    EXPECT_EQ(second.material, 1);
    expect_vec(second.scale, {0.5, 0.5, 0.5});
    EXPECT_FLOAT_EQ(second.uv_scale.x, 3.0f);
    EXPECT_FLOAT_EQ(second.uv_scale.y, 3.0f);
    EXPECT_EQ(s.objects[2].name, "scene_mtl");
    EXPECT_EQ(s.objects[2].mesh, 1);
    EXPECT_EQ(s.objects[2].material, -1);

    // Lights.
    ASSERT_EQ(s.lights.size(), 2u);
    const Light& sun = s.lights[0];
    EXPECT_EQ(sun.name, "sun");
    expect_vec(sun.position, {0, 5, 0});
    expect_vec(sun.color, {1, 0.9, 0.8});
    EXPECT_DOUBLE_EQ(sun.intensity, 2.0);
    EXPECT_DOUBLE_EQ(sun.radius, 12.0);
    ASSERT_TRUE(sun.motion.orbit.has_value());
    expect_vec(sun.motion.orbit->center, {0, 3, 0});
    expect_vec(sun.motion.orbit->axis, {0, 0, 1});
    EXPECT_DOUBLE_EQ(sun.motion.orbit->radius, 4.0);
    EXPECT_DOUBLE_EQ(sun.motion.orbit->period_s, 8.0);
    EXPECT_DOUBLE_EQ(sun.motion.orbit->phase_deg, 90.0);
    ASSERT_TRUE(sun.pulse.has_value());
    EXPECT_DOUBLE_EQ(sun.pulse->amplitude, 0.5);
    EXPECT_DOUBLE_EQ(sun.pulse->period_s, 2.0);
    EXPECT_DOUBLE_EQ(sun.pulse->phase_deg, 30.0);
    ASSERT_TRUE(sun.color_path.has_value());
    ASSERT_EQ(sun.color_path->keys.size(), 3u);
    EXPECT_DOUBLE_EQ(sun.color_path->keys[1].time, 1.0);
    expect_vec(sun.color_path->keys[1].value, {0, 1, 0});
    EXPECT_EQ(sun.color_path->interpolation, Interpolation::Step);
    EXPECT_TRUE(sun.color_path->loop);

    const Light& second_light = s.lights[1];
    EXPECT_EQ(second_light.name, "light1");
    expect_vec(second_light.position, {1, 1, 1});
    EXPECT_FALSE(second_light.motion.orbit.has_value());
    ASSERT_TRUE(second_light.motion.path.has_value());
    EXPECT_EQ(second_light.motion.path->interpolation, Interpolation::CatmullRom);
    EXPECT_FALSE(second_light.motion.path->loop);
    ASSERT_EQ(second_light.motion.path->keys.size(), 3u);
    EXPECT_DOUBLE_EQ(second_light.motion.path->keys[2].time, 3.0);
    expect_vec(second_light.motion.path->keys[2].value, {1, 2, 0});
    EXPECT_FALSE(second_light.pulse.has_value());
    EXPECT_FALSE(second_light.color_path.has_value());
}

TEST(SceneParse, DefaultsApplied) {
    Diagnostics diag;
    Scene s = parse_scene(data("scenes/minimal.json"), diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    expect_vec(s.camera.position, {0, 1.6, 4});
    expect_vec(s.camera.target, {0, 1, 0});
    expect_vec(s.camera.up, {0, 1, 0});
    EXPECT_DOUBLE_EQ(s.camera.fov_y_deg, 60.0);
    // Not given: fitted to the bounds at each frame (tests/scene/fitted_depth_test.cpp).
    EXPECT_FALSE(s.camera.near.has_value());
    EXPECT_FALSE(s.camera.far.has_value());
    EXPECT_FALSE(s.camera.motion.orbit || s.camera.motion.path);
    expect_vec(s.ambient, glm::vec3(0.08f, 0.08f, 0.1f));
    EXPECT_TRUE(s.materials.empty());
    EXPECT_TRUE(s.lights.empty());
    EXPECT_TRUE(s.textures.empty());
    ASSERT_EQ(s.objects.size(), 1u);
    const Object& o = s.objects[0];
    EXPECT_EQ(o.name, "scene_quad");
    EXPECT_EQ(o.material, -1);
    expect_vec(o.position, {0, 0, 0});
    expect_vec(o.rotation_deg, {0, 0, 0});
    expect_vec(o.scale, {1, 1, 1});
    EXPECT_FLOAT_EQ(o.uv_scale.x, 1.0f);
    EXPECT_FLOAT_EQ(o.uv_scale.y, 1.0f);

    Parsed p = parse_text(R"({"materials": {"plain": {}}, "lights": [{}, {"animation": {}}],
                              "camera": {"animation": {}}})");
    ASSERT_TRUE(p.errors.empty()) << p.diag.to_string();
    ASSERT_EQ(p.scene.materials.size(), 1u);
    const Material& m = p.scene.materials[0];
    EXPECT_EQ(m.diffuse.kind, Slot::Kind::Constant);
    expect_vec(m.diffuse.constant, glm::vec3(1.0f));
    EXPECT_EQ(m.normal.kind, Slot::Kind::None);
    EXPECT_EQ(m.height.kind, Slot::Kind::None);
    EXPECT_EQ(m.gloss.kind, Slot::Kind::None);
    EXPECT_EQ(m.emissive.kind, Slot::Kind::None);
    EXPECT_FLOAT_EQ(m.specular_power, 8.0f);
    EXPECT_FLOAT_EQ(m.parallax_scale, 0.04f);
    EXPECT_FLOAT_EQ(m.parallax_bias, -0.02f);
    EXPECT_FALSE(m.has_program);
    ASSERT_EQ(p.scene.lights.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        const Light& l = p.scene.lights[i];
        EXPECT_EQ(l.name, "light" + std::to_string(i));
        expect_vec(l.position, {0, 0, 0});
        expect_vec(l.color, {1, 1, 1});
        EXPECT_DOUBLE_EQ(l.intensity, 1.0);
        EXPECT_DOUBLE_EQ(l.radius, 5.0);
        EXPECT_FALSE(l.motion.orbit || l.motion.path || l.pulse || l.color_path);
    }
    EXPECT_FALSE(p.scene.camera.motion.orbit || p.scene.camera.motion.path);
}

// Shadows are opt-in per light (a scene written before them costs what it cost) and
// opt-out per object.
TEST(SceneParse, ShadowKeys) {
    Parsed p =
        parse_text(R"({"objects": [{"mesh": "a.obj"}, {"mesh": "a.obj", "cast_shadows": false}],
                              "lights": [{}, {"shadows": true}]})");
    ASSERT_TRUE(p.errors.empty()) << p.diag.to_string();
    EXPECT_TRUE(p.scene.objects[0].cast_shadows);
    EXPECT_FALSE(p.scene.objects[1].cast_shadows);
    EXPECT_FALSE(p.scene.lights[0].shadows);
    EXPECT_TRUE(p.scene.lights[1].shadows);

    Parsed wrong = parse_text(R"({"objects": [{"mesh": "a.obj", "cast_shadow": false}],
                                  "lights": [{"shadows": 1}, {"shadow": true}]})");
    EXPECT_EQ(wrong.errors,
              (std::vector<std::string>{
                  "/objects/0/cast_shadow: unknown key \"cast_shadow\"; did you mean "
                  "\"cast_shadows\"?",
                  "/lights/0/shadows: must be true or false, got 1",
                  "/lights/1/shadow: unknown key \"shadow\"; did you mean \"shadows\"?",
              }));
}

TEST(SceneParse, AnimationDefaults) {
    Parsed p = parse_text(R"({"lights": [
        {"animation": {"orbit": {}, "pulse": {}}},
        {"animation": {"path": {"keys": [[0, 1, 2, 3]]}}}]})");
    ASSERT_TRUE(p.errors.empty()) << p.diag.to_string();
    const Light& a = p.scene.lights[0];
    ASSERT_TRUE(a.motion.orbit);
    expect_vec(a.motion.orbit->center, {0, 0, 0});
    expect_vec(a.motion.orbit->axis, {0, 1, 0});
    EXPECT_DOUBLE_EQ(a.motion.orbit->radius, 1.0);
    EXPECT_DOUBLE_EQ(a.motion.orbit->period_s, 10.0);
    EXPECT_DOUBLE_EQ(a.motion.orbit->phase_deg, 0.0);
    ASSERT_TRUE(a.pulse);
    EXPECT_DOUBLE_EQ(a.pulse->amplitude, 0.0);
    EXPECT_DOUBLE_EQ(a.pulse->period_s, 1.0);
    EXPECT_DOUBLE_EQ(a.pulse->phase_deg, 0.0);
    const Light& b = p.scene.lights[1];
    ASSERT_TRUE(b.motion.path);
    EXPECT_EQ(b.motion.path->interpolation, Interpolation::Linear);
    EXPECT_FALSE(b.motion.path->loop);
    ASSERT_EQ(b.motion.path->keys.size(), 1u);
    expect_vec(b.motion.path->keys[0].value, {1, 2, 3});
}

TEST(SceneParse, DefaultNamesStayUnique) {
    Parsed p = parse_text(R"({"objects": [
        {"mesh": "a/crate.obj"}, {"mesh": "b/crate.obj"}, {"mesh": "crate.obj", "name": "crate"},
        {"mesh": "crate.obj"}],
      "lights": [{"name": "light1"}, {}, {}]})");
    ASSERT_TRUE(p.errors.empty()) << p.diag.to_string();
    std::vector<std::string> names;
    for (const Object& o : p.scene.objects)
        names.push_back(o.name);
    EXPECT_EQ(names, (std::vector<std::string>{"crate#0", "crate#1", "crate", "crate#3"}));
    EXPECT_EQ(p.scene.mesh_paths.size(), 3u); // a/crate.obj, b/crate.obj, crate.obj
    EXPECT_EQ(p.scene.objects[2].mesh, p.scene.objects[3].mesh);
    ASSERT_EQ(p.scene.lights.size(), 3u);
    EXPECT_EQ(p.scene.lights[0].name, "light1");
    EXPECT_EQ(p.scene.lights[1].name, "light1#1");
    EXPECT_EQ(p.scene.lights[2].name, "light2");
}

TEST(SceneParse, PathsResolveRelativeToTheSceneFile) {
    TempDir dir;
    dir.write("levels/one/scene.json", R"({
        "materials": {"m": {"diffuse": "../tex/./a.png", "gloss": "/abs/gloss.png",
                            "program": {"vertex": "p/x.vp", "fragment": "../p/x.fp"}}},
        "objects": [{"mesh": "meshes/../box.obj", "material": "m"}]})");
    ScopedCwd cwd(dir.path(""));
    Diagnostics diag;
    Scene s = parse_scene("levels/one/scene.json", diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    EXPECT_EQ(s.file, "levels/one/scene.json");
    EXPECT_EQ(s.directory, "levels/one");
    ASSERT_EQ(s.textures.size(), 2u);
    EXPECT_EQ(s.textures[0].path, "levels/tex/a.png"); // stays relative
    EXPECT_EQ(s.textures[1].path, "/abs/gloss.png");
    EXPECT_EQ(s.materials[0].program.vertex_path, "levels/one/p/x.vp");
    EXPECT_EQ(s.materials[0].program.fragment_path, "levels/p/x.fp");
    ASSERT_EQ(s.mesh_paths.size(), 1u);
    EXPECT_EQ(s.mesh_paths[0], "levels/one/box.obj");
    EXPECT_EQ(s.objects[0].mesh_path, "levels/one/box.obj");
    EXPECT_EQ(s.objects[0].name, "box");

    // A scene in the working directory: paths are plain relative names.
    dir.write("top.json", R"({"objects": [{"mesh": "box.obj"}]})");
    Diagnostics diag2;
    Scene top = parse_scene("top.json", diag2);
    ASSERT_TRUE(diag2.empty()) << diag2.to_string();
    EXPECT_EQ(top.mesh_paths[0], "box.obj");
    EXPECT_EQ(top.directory, ".");
}

TEST(SceneParse, TexturesDeduplicatedByPathAndFlags) {
    Parsed p = parse_text(R"({"materials": {
        "a": {"diffuse": "t.png", "normal": "n.png"},
        "b": {"diffuse": "t.png", "gloss": "./t.png", "normal": "n.png", "normal_green": "down"},
        "c": {"normal": "n.png", "normal_green": "up", "height": "n.png"},
        "d": {"height": "n.png"}}})");
    ASSERT_TRUE(p.errors.empty()) << p.diag.to_string();
    const Scene& s = p.scene;
    // t.png; n.png; n.png flipped; n.png derived from height.
    ASSERT_EQ(s.textures.size(), 4u);
    EXPECT_EQ(s.materials[0].diffuse.texture, 0);
    EXPECT_EQ(s.materials[1].diffuse.texture, 0);
    EXPECT_EQ(s.materials[1].gloss.texture, 0);
    EXPECT_EQ(s.materials[0].normal.texture, 1);
    EXPECT_EQ(s.materials[1].normal.texture, 2);
    EXPECT_TRUE(s.textures[2].flip_green);
    EXPECT_EQ(s.materials[2].normal.texture, 1); // "up" is not flipped
    EXPECT_EQ(s.materials[2].height.texture, 1); // a height map shares the plain texture
    EXPECT_EQ(s.materials[3].height.texture, 1);
    EXPECT_EQ(s.materials[3].normal.texture, 3);
    EXPECT_TRUE(s.textures[3].from_height);
    EXPECT_EQ(s.textures[3].path, s.textures[1].path);
    EXPECT_FALSE(s.textures[0].flip_green || s.textures[0].from_height);
}

TEST(SceneParse, HeightIsDepthMarksTheHeightMapAndItsDerivedNormalMap) {
    Parsed p = parse_text(R"({"materials": {
        "depth": {"height": "d.png", "height_is_depth": true},
        "height": {"height": "d.png", "height_is_depth": false},
        "constant": {"height": 0.25, "height_is_depth": true}}})");
    ASSERT_TRUE(p.errors.empty()) << p.diag.to_string();
    const Scene& s = p.scene;
    const Texture& depth = s.textures[std::size_t(s.materials[0].height.texture)];
    const Texture& derived = s.textures[std::size_t(s.materials[0].normal.texture)];
    EXPECT_TRUE(depth.depth);
    EXPECT_TRUE(derived.depth && derived.from_height);
    // The same file read as heights is another texture, not the inverted one.
    EXPECT_NE(s.materials[1].height.texture, s.materials[0].height.texture);
    EXPECT_FALSE(s.textures[std::size_t(s.materials[1].height.texture)].depth);
    // A constant depth of 0.25 is a height of 0.75.
    EXPECT_FLOAT_EQ(s.materials[2].height.constant.x, 0.75f);

    Parsed bad = parse_text(R"({"materials": {"m": {"height_is_depth": "yes",
        "height_is_dept": true}}})");
    EXPECT_EQ(bad.errors,
              (std::vector<std::string>{
                  "/materials/m/height_is_dept: unknown key \"height_is_dept\"; did you mean "
                  "\"height_is_depth\"?",
                  "/materials/m/height_is_depth: must be true or false, got \"yes\""}));
}

TEST(SceneAssets, ADepthMapIsLoadedAsHeights) {
    TempDir dir;
    // A 4x4 ramp: red 0, 60, 120, 180 across; white is deep in a depth map.
    std::vector<std::uint8_t> pixels;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            pixels.insert(pixels.end(),
                          {std::uint8_t(60 * x), std::uint8_t(60 * x), std::uint8_t(60 * x), 255});
    std::string error;
    ASSERT_TRUE(write_png_atomic(dir.path("d.png"), 4, 4, 4, pixels.data(), &error)) << error;
    dir.write("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
    auto load_with = [&](bool is_depth) {
        const std::string file = dir.write(
            "scene.json",
            std::string(R"({"materials": {"m": {"height": "d.png", "height_is_depth": )") +
                (is_depth ? "true" : "false") +
                R"(}}, "objects": [{"mesh": "m.obj", "material": "m"}]})");
        Diagnostics diag;
        Scene s = load_scene(file, diag);
        EXPECT_TRUE(diag.empty()) << diag.to_string();
        return s;
    };
    const Scene depth = load_with(true), height = load_with(false);
    const Image& d = depth.textures[std::size_t(depth.materials[0].height.texture)].image;
    const Image& h = height.textures[std::size_t(height.materials[0].height.texture)].image;
    ASSERT_EQ(d.rgba.size(), h.rgba.size());
    for (std::size_t i = 0; i < d.rgba.size(); ++i)
        EXPECT_EQ(int(d.rgba[i]), i % 4 == 3 ? 255 : 255 - int(h.rgba[i])) << i;
    // The derived normal maps tilt opposite ways along the ramp (x of the normal).
    const Image& nd = depth.textures[std::size_t(depth.materials[0].normal.texture)].image;
    const Image& nh = height.textures[std::size_t(height.materials[0].normal.texture)].image;
    const std::size_t texel = (1 * 4 + 1) * 4; // (1, 1): inside the ramp
    EXPECT_LT(int(nh.rgba[texel]), 128);
    EXPECT_GT(int(nd.rgba[texel]), 128);
}

// ---------------------------------------------------------------------------
// Phase 1: errors
// ---------------------------------------------------------------------------

TEST(SceneParse, MalformedJsonReportsLineAndColumn) {
    const std::string file = data("scenes/malformed.json");
    Diagnostics diag;
    Scene s = parse_scene(file, diag);
    ASSERT_EQ(diag.size(), 1u) << diag.to_string();
    const Diagnostic& d = diag.items()[0];
    // Line 3 is `    {"radius": 2,}`: the '}' at column 18 is where a key was expected.
    EXPECT_EQ(d.file, file);
    EXPECT_EQ(d.line, 3);
    EXPECT_EQ(d.column, 18);
    EXPECT_EQ(d.location().to_string(), file + ":3:18");
    EXPECT_EQ(d.path, "");
    EXPECT_EQ(d.message,
              "invalid JSON: syntax error while parsing object key - unexpected '}'; expected "
              "string literal");
    EXPECT_TRUE(s.objects.empty());

    struct Case {
        std::string text;
        std::string where;   // ":line:col"
        std::string message; // prefix
    };
    const Case cases[] = {
        {"", ":1:1", "invalid JSON: syntax error while parsing value - unexpected end of input"},
        {"{\"a\": 1", ":1:8", "invalid JSON: syntax error while parsing object - unexpected end"},
        {"{\n\n  \"camera\": tru\n}", ":3:16",
         "invalid JSON: syntax error while parsing value - invalid literal"},
        {"[1] x", ":1:5", "invalid JSON: syntax error while parsing value - invalid literal"},
        {"{\"a\": \"x\ny\"}", ":1:9",
         "invalid JSON: syntax error while parsing value - invalid string"},
        {"{\"a\": \"\xff\"}", ":1:8",
         "invalid JSON: syntax error while parsing value - invalid string: ill-formed UTF-8"},
        {"{\"a\": NaN}", ":1:7",
         "invalid JSON: syntax error while parsing value - invalid literal"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        Parsed bad;
        {
            TempDir dir;
            bad.file = dir.write("bad.json", c.text);
            bad.scene = parse_scene(bad.file, bad.diag);
        }
        ASSERT_EQ(bad.diag.size(), 1u) << bad.diag.to_string();
        EXPECT_EQ(bad.diag.items()[0].file, bad.file);
        EXPECT_EQ(bad.diag.items()[0].location().to_string(), bad.file + c.where);
        EXPECT_EQ(bad.diag.items()[0].path, "");
        EXPECT_TRUE(starts_with(bad.diag.items()[0].message, c.message))
            << bad.diag.items()[0].message;
    }
}

// Issue 21: one 1e400 hid every other error of the file behind "invalid JSON". It is an
// error at its place, and the parse goes on to the file's other errors; the checks of
// the value (a radius must be at most ...) say nothing of the stand-in read instead.
TEST(SceneParse, ANumberOutOfRangeIsAnErrorAtItsPlaceAndTheOtherErrorsFollow) {
    TempDir dir;
    const std::string file =
        dir.write("big.json", "{\"lights\": [{\"radius\": 1e999},\n {\"radius\": -2, \"radus\": 1,"
                              " \"position\": [0, -1e999, 0]}]}");
    Diagnostics diag;
    parse_scene(file, diag);
    EXPECT_EQ(
        diag.to_string(),
        file + ":1:24: /lights/0/radius: number 1e999 is out of range (largest is 1.8e308)\n" +
            file +
            ":2:45: /lights/1/position/1: number -1e999 is out of range (smallest is "
            "-1.8e308)\n" +
            file + ":2:17: /lights/1/radus: unknown key \"radus\"; did you mean \"radius\"?\n" +
            file + ":2:13: /lights/1/radius: must be a positive number, got -2\n");
    EXPECT_EQ(diag.size(), 4u);
}

TEST(SceneParse, MissingOrUnreadableSceneFile) {
    TempDir dir;
    const std::string missing = dir.path("nope.json");
    Diagnostics diag;
    EXPECT_NO_THROW(parse_scene(missing, diag));
    ASSERT_EQ(diag.size(), 1u);
    EXPECT_EQ(diag.items()[0].to_string(), missing + ": cannot read scene file: no such file");

    Diagnostics diag2;
    parse_scene(dir.path(""), diag2);
    ASSERT_EQ(diag2.size(), 1u);
    EXPECT_EQ(diag2.items()[0].message, "cannot read scene file: it is a directory");

    // load_scene stops there too.
    Diagnostics diag3;
    Scene s = load_scene(missing, diag3);
    EXPECT_EQ(diag3.size(), 1u);
    EXPECT_TRUE(s.meshes.empty());
}

TEST(SceneParse, UnknownKeyWithSuggestion) {
    const std::string file = data("scenes/unknown_key.json");
    Diagnostics diag;
    parse_scene(file, diag);
    ASSERT_EQ(diag.size(), 1u) << diag.to_string();
    EXPECT_EQ(diag.items()[0].file, file);
    EXPECT_EQ(diag.items()[0].path, "/lights/1/radus");
    // At the key, line 4 column 22, so that an editor jumps there (issue 21).
    EXPECT_EQ(diag.items()[0].to_string(),
              file + ":4:22: /lights/1/radus: unknown key \"radus\"; did you mean \"radius\"?");

    Parsed p = parse_text(R"({"camera": {"fov": 40, "wobble": 1}, "materails": {},
        "materials": {"m": {"difuse": "a.png", "normal_gren": "up"}},
        "objects": [{"mesh": "a.obj", "rotation": [0, 0, 0]}]})");
    EXPECT_EQ(p.errors,
              (std::vector<std::string>{
                  "/materails: unknown key \"materails\"; did you mean \"materials\"?",
                  "/camera/fov: unknown key \"fov\"",
                  "/camera/wobble: unknown key \"wobble\"",
                  "/materials/m/difuse: unknown key \"difuse\"; did you mean \"diffuse\"?",
                  "/materials/m/normal_gren: unknown key \"normal_gren\"; did you mean "
                  "\"normal_green\"?",
                  "/objects/0/rotation: unknown key \"rotation\"",
              }));
}

TEST(SceneParse, ReadmeExampleMessage) {
    TempDir dir;
    dir.write("scene.json", R"({"lights": [{"radius": 1}, {"radius": -2}]})");
    ScopedCwd cwd(dir.path(""));
    Diagnostics diag;
    parse_scene("scene.json", diag);
    ASSERT_EQ(diag.size(), 1u);
    EXPECT_EQ(diag.to_string(),
              "scene.json:1:39: /lights/1/radius: must be a positive number, got -2\n");
}

TEST(SceneParse, WrongTypes) {
    Parsed p = parse_text(R"({
        "camera": {"position": "here", "up": [0, "1", 0], "near": "close", "animation": []},
        "ambient": "dim",
        "materials": {"a": null, "b": {"diffuse": {"r": 1}, "normal": true, "specular_power": "8",
                                       "program": "x.vp"},
                      "c": {"program": {"vertex": 1}}},
        "objects": [null, 3, {"mesh": 7, "material": 1, "name": "", "scale": "big",
                              "uv_scale": [1, 2, 3], "position": [1, 2]}],
        "lights": [[], {"name": 5, "color": "red", "intensity": null, "radius": true,
                        "animation": {"orbit": [], "pulse": 1, "color": {"keys": [[0, 1, 1]]}}}]})");
    EXPECT_EQ(
        p.errors,
        (std::vector<std::string>{
            "/camera/position: must be an array of 3 numbers, got \"here\"",
            "/camera/up: must be an array of 3 numbers, got [0,\"1\",0]",
            "/camera/near: must be a positive number, got \"close\"",
            "/camera/animation: must be an object, got []",
            "/ambient: must be a non-negative number or an array of 3 numbers, got \"dim\"",
            "/materials/a: must be an object, got null",
            "/materials/b/diffuse: must be a texture path, a color [r, g, b], a number or "
            "null, got {\"r\":1}",
            "/materials/b/normal: must be a texture path, a color [r, g, b], a number or "
            "null, got true",
            "/materials/b/specular_power: must be a positive number, got \"8\"",
            "/materials/b/program: must be an object, got \"x.vp\"",
            "/materials/c/program/vertex: must be a non-empty path to an ARB program file, "
            "got 1",
            "/materials/c/program: missing required key \"fragment\"",
            "/objects/0: must be an object, got null",
            "/objects/1: must be an object, got 3",
            "/objects/2/mesh: must be a non-empty path to an OBJ file, got 7",
            "/objects/2/material: must be the name of a material, got 1",
            "/objects/2/name: must be a non-empty string, got \"\"",
            "/objects/2/position: must be an array of 3 numbers, got [1,2]",
            "/objects/2/scale: must be a non-zero number or an array of 3 numbers, got \"big\"",
            "/objects/2/uv_scale: must be a non-zero number or an array of 2 numbers, got "
            "[1,2,3]",
            "/lights/0: must be an object, got []",
            "/lights/1/name: must be a non-empty string, got 5",
            "/lights/1/color: must be an array of 3 numbers, got \"red\"",
            "/lights/1/intensity: must be a non-negative number, got null",
            "/lights/1/radius: must be a positive number, got true",
            "/lights/1/animation/orbit: must be an object, got []",
            "/lights/1/animation/pulse: must be an object, got 1",
            "/lights/1/animation/color/keys/0: must be an array of 4 numbers [t, r, g, b], "
            "got [0,1,1]",
        }));

    // The top level must be an object.
    Parsed top = parse_text("[1, 2]");
    EXPECT_EQ(top.errors,
              (std::vector<std::string>{": the scene must be a JSON object, got [1,2]"}));
    EXPECT_EQ(top.diag.items()[0].to_string(),
              top.file + ": the scene must be a JSON object, got [1,2]");
    Parsed lists =
        parse_text(R"({"objects": {}, "lights": "none", "materials": [], "camera": null})");
    EXPECT_EQ(lists.errors, (std::vector<std::string>{
                                "/camera: must be an object, got null",
                                "/materials: must be an object of name -> material, got []",
                                "/objects: must be an array of objects, got {}",
                                "/lights: must be an array of lights, got \"none\"",
                            }));
}

TEST(SceneParse, OutOfRangeValues) {
    struct Case {
        std::string json;
        std::string error; // "pointer: message"
    };
    const std::string L = R"({"lights": [{"animation": )";
    const Case cases[] = {
        {R"({"camera": {"fov_y_deg": 180}})",
         "/camera/fov_y_deg: must be a number in (0, 180), got 180"},
        {R"({"camera": {"fov_y_deg": 0}})",
         "/camera/fov_y_deg: must be a number in (0, 180), got 0"},
        {R"({"camera": {"fov_y_deg": -30.5}})",
         "/camera/fov_y_deg: must be a number in (0, 180), got -30.5"},
        {R"({"camera": {"near": -1}})", "/camera/near: must be a positive number, got -1"},
        {R"({"camera": {"near": 0}})", "/camera/near: must be a positive number, got 0"},
        {R"({"camera": {"near": 1, "far": 1}})",
         "/camera/far: must be greater than near (1), got 1"},
        {R"({"camera": {"near": 0.5, "far": 0.25}})",
         "/camera/far: must be greater than near (0.5), got 0.25"},
        // A near alone is no error: far is fitted beyond it (scene/state.h).
        {R"({"camera": {"near": 200, "far": 100}})",
         "/camera/far: must be greater than near (200), got 100"},
        {R"({"camera": {"up": [0, 0, 0]}})", "/camera/up: must be a non-zero vector, got [0,0,0]"},
        {R"({"camera": {"position": [0, 1, 0]}})", "/camera: position and target must differ"},
        {R"({"ambient": [0, 0, -1]})", "/ambient/2: must be a non-negative number, got -1"},
        {R"({"ambient": [1e300, 0, 0]})",
         "/ambient/0: must be a number within single-precision range, got 1e+300"},
        {R"({"lights": [{"intensity": -0.5}]})",
         "/lights/0/intensity: must be a non-negative number, got -0.5"},
        {R"({"lights": [{"radius": 0}]})", "/lights/0/radius: must be a positive number, got 0"},
        {R"({"lights": [{"color": [1, -1, 1]}]})",
         "/lights/0/color/1: must be a non-negative number, got -1"},
        {L + R"({"orbit": {"axis": [0, 0, 0]}}}]})",
         "/lights/0/animation/orbit/axis: must be a non-zero vector, got [0,0,0]"},
        {L + R"({"orbit": {"period_s": 0}}}]})",
         "/lights/0/animation/orbit/period_s: must be a positive number, got 0"},
        {L + R"({"orbit": {"radius": -1}}}]})",
         "/lights/0/animation/orbit/radius: must be a non-negative number, got -1"},
        {L + R"({"pulse": {"period_s": -1}}}]})",
         "/lights/0/animation/pulse/period_s: must be a positive number, got -1"},
        {L + R"({"path": {}}}]})", "/lights/0/animation/path: missing required key \"keys\""},
        {L + R"({"path": {"keys": []}}}]})",
         "/lights/0/animation/path/keys: must be a non-empty array of [t, x, y, z] keys, got []"},
        {L + R"({"path": {"keys": [[0, 1, 2]]}}}]})",
         "/lights/0/animation/path/keys/0: must be an array of 4 numbers [t, x, y, z], got "
         "[0,1,2]"},
        {L + R"({"path": {"keys": [[0, 0, 0, 0], [1, 0, 0, 0], [1, 0, 0, 0]]}}}]})",
         "/lights/0/animation/path/keys/2/0: key times must be strictly increasing: got 1 after 1"},
        {L + R"({"path": {"keys": [[2, 0, 0, 0], [0.5, 0, 0, 0]]}}}]})",
         "/lights/0/animation/path/keys/1/0: key times must be strictly increasing: got 0.5 after "
         "2"},
        {L + R"({"path": {"keys": [[0, 0, 0, 0]], "loop": true}}}]})",
         "/lights/0/animation/path/loop: a looping path needs at least 2 keys, got 1"},
        {L + R"({"path": {"keys": [[0, 0, 0, 0]], "loop": 1}}}]})",
         "/lights/0/animation/path/loop: must be true or false, got 1"},
        {L + R"({"path": {"keys": [[0, 0, 0, 0]], "interpolation": "linar"}}}]})",
         "/lights/0/animation/path/interpolation: must be one of \"step\", \"linear\", "
         "\"catmull-rom\", got \"linar\"; did you mean \"linear\"?"},
        {L + R"({"path": {"keys": [[0, 0, 0, 0]], "interpolation": "cubic"}}}]})",
         "/lights/0/animation/path/interpolation: must be one of \"step\", \"linear\", "
         "\"catmull-rom\", got \"cubic\""},
        {L + R"({"path": {"keys": [[0, 0, 0, 0]], "interpolation": 2}}}]})",
         "/lights/0/animation/path/interpolation: must be one of \"step\", \"linear\", "
         "\"catmull-rom\", got 2"},
        {L + R"({"color": {"keys": [[0, 1, -1, 0]]}}}]})",
         "/lights/0/animation/color/keys/0/2: must be a non-negative number, got -1"},
        {L + R"({"orbit": {}, "path": {"keys": [[0, 0, 0, 0]]}}}]})",
         "/lights/0/animation: may have \"orbit\" or \"path\", not both"},
        {R"({"camera": {"animation": {"orbit": {}, "path": {"keys": [[0, 0, 0, 0]]}}}})",
         "/camera/animation: may have \"orbit\" or \"path\", not both"},
        {R"({"camera": {"animation": {"orbit": {"period_s": 0}}}})",
         "/camera/animation/orbit/period_s: must be a positive number, got 0"},
        {R"({"materials": {"m": {"normal_green": "dwn"}}})",
         "/materials/m/normal_green: must be one of \"up\", \"down\", got \"dwn\"; did you mean "
         "\"down\"?"},
        {R"({"materials": {"m": {"specular_power": 0}}})",
         "/materials/m/specular_power: must be a positive number, got 0"},
        {R"({"materials": {"m": {"gloss": -1}}})",
         "/materials/m/gloss: must be a non-negative number, got -1"},
        {R"({"materials": {"m": {"emissive": [0, 0.5, -0.5]}}})",
         "/materials/m/emissive/2: must be a non-negative number, got -0.5"},
        {R"({"materials": {"m": {"diffuse": ""}}})",
         "/materials/m/diffuse: must be a texture path, a color [r, g, b], a number or null, got "
         "\"\""},
        {R"({"materials": {"m": {"program": {"fragment": "x.fp"}}}})",
         "/materials/m/program: missing required key \"vertex\""},
        {R"({"materials": {"m": {"program": {"vertex": "", "fragment": "x.fp"}}}})",
         "/materials/m/program/vertex: must be a non-empty path to an ARB program file, got \"\""},
        {R"({"objects": [{"mesh": "a.obj", "scale": 0}]})",
         "/objects/0/scale: must be a non-zero number, got 0"},
        {R"({"objects": [{"mesh": "a.obj", "scale": [1, 0, 1]}]})",
         "/objects/0/scale/1: must be a non-zero number, got 0"},
        {R"({"objects": [{"mesh": "a.obj", "uv_scale": [0, 1]}]})",
         "/objects/0/uv_scale/0: must be a non-zero number, got 0"},
        {R"({"objects": [{"mesh": ""}]})",
         "/objects/0/mesh: must be a non-empty path to an OBJ file, got \"\""},
        {R"({"objects": [{"name": "x"}]})", "/objects/0: missing required key \"mesh\""},
        {R"({"objects": [{"mesh": "a.obj", "name": "x"}, {"mesh": "b.obj", "name": "x"}]})",
         "/objects/1/name: duplicate object name \"x\" (also at /objects/0/name)"},
        {R"({"lights": [{"name": "key"}, {}, {"name": "key"}]})",
         "/lights/2/name: duplicate light name \"key\" (also at /lights/0/name)"},
        {R"({"materials": {"m": {}, "m": {}}})",
         "/materials/m: duplicate key \"m\"; a key may appear only once in an object"},
        {R"({"lights": [{"radius": 1, "radius": 2}]})",
         "/lights/0/radius: duplicate key \"radius\"; a key may appear only once in an object"},
        {R"({"materials": {"a/b~c": {"gloss": -1}}})",
         "/materials/a~1b~0c/gloss: must be a non-negative number, got -1"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.json);
        Parsed p = parse_text(c.json);
        EXPECT_EQ(p.errors, std::vector<std::string>{c.error});
    }
}

TEST(SceneParse, LongValuesAreTruncatedInMessages) {
    std::string long_string(500, 'x');
    Parsed p = parse_text(R"({"lights": [{"color": ")" + long_string + R"("}],
        "ambient": [[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20], 0, 0]})");
    ASSERT_EQ(p.errors.size(), 2u);
    EXPECT_EQ(p.errors[0], "/ambient: must be a non-negative number or an array of 3 numbers, got "
                           "[[1,2,3,4,5,6,7,8,9,10,11,12,13,14,15...");
    EXPECT_EQ(p.errors[1], "/lights/0/color: must be an array of 3 numbers, got \"" +
                               std::string(36, 'x') + "...");
}

TEST(SceneParse, AllErrorsOfTheFileAreReported) {
    const std::string file = data("scenes/many_errors.json");
    Diagnostics diag;
    EXPECT_NO_THROW(parse_scene(file, diag));
    std::vector<std::string> expected = {
        "/camera/fov_y_deg: must be a number in (0, 180), got 200",
        "/camera/near: must be a positive number, got 0",
        "/ambient/1: must be a non-negative number, got -0.1",
        "/materials/stone/diffuse: must be a texture path, a color [r, g, b], a number or null, "
        "got [1,0]",
        "/materials/stone/gloss: must be a texture path, a color [r, g, b], a number or null, got "
        "{\"r\":1}",
        "/materials/stone/normal_green: must be one of \"up\", \"down\", got \"sideways\"",
        "/materials/stone/specular_power: must be a positive number, got 0",
        "/objects/0: missing required key \"mesh\"",
        "/objects/0/material: no material named \"stoen\"; did you mean \"stone\"?",
        "/objects/1/scale/1: must be a non-zero number, got 0",
        "/objects/1/uv_scale: must be a non-zero number, got 0",
        "/lights/0/intensity: must be a non-negative number, got -1",
        "/lights/1/color: must be an array of 3 numbers, got \"red\"",
        "/lights/1/radius: must be a positive number, got -2",
    };
    ASSERT_EQ(diag.size(), expected.size()) << diag.to_string();
    EXPECT_EQ(diag.size(), 14u);
    // Each at its line and column (issue 21); the places are tested in errors_test.
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const Diagnostic& d = diag.items()[i];
        EXPECT_EQ(d.file, file);
        EXPECT_GT(d.line, 0) << d.to_string();
        EXPECT_EQ(d.path + ": " + d.message, expected[i]);
    }

    // load_scene does not go on to phase 2 (the mesh exists, but nothing is loaded).
    Diagnostics diag2;
    Scene s = load_scene(file, diag2);
    EXPECT_EQ(diag2.size(), 14u);
    EXPECT_TRUE(s.meshes.empty());
}

TEST(SceneParse, UndefinedMaterial) {
    Parsed p = parse_text(R"({"materials": {"stone": {}, "brass": {}},
        "objects": [{"mesh": "a.obj", "material": "stoen"}, {"mesh": "a.obj", "material": "wood"},
                    {"mesh": "a.obj", "material": "brass"}]})");
    EXPECT_EQ(p.errors,
              (std::vector<std::string>{
                  "/objects/0/material: no material named \"stoen\"; did you mean \"stone\"?",
                  "/objects/1/material: no material named \"wood\"",
              }));
    EXPECT_EQ(p.scene.objects[2].material, 1);

    Parsed none = parse_text(R"({"objects": [{"mesh": "a.obj", "material": "stone"}]})");
    EXPECT_EQ(
        none.errors,
        (std::vector<std::string>{
            "/objects/0/material: no material named \"stone\" (the scene defines no materials)"}));
}

TEST(SceneParse, NeverThrowsOnOddInput) {
    std::string deep(20000, '[');
    deep += std::string(20000, ']');
    const std::vector<std::string> inputs = {
        "null",
        "42",
        "\"scene\"",
        "{}",
        "\xEF\xBB\xBF{}", // BOM
        R"({"camera": [], "ambient": null, "materials": null, "objects": null, "lights": null})",
        R"({"lights": [null, 1, "x", [], {"animation": null}, {"animation": {"orbit": null, "path": null}}]})",
        R"({"lights": [{"animation": {"path": {"keys": null}, "color": {"keys": [null, [], [1, 2, 3, 4, 5]]}}}]})",
        R"({"materials": {"m": {"diffuse": [null, null, null], "program": null, "normal_green": null}}})",
        R"({"objects": [{"mesh": null, "scale": [], "uv_scale": null, "material": null}]})",
        R"({"camera": {"position": [1e308, -1e308, 1e308], "target": [-1e308, 1e308, -1e308],
                       "animation": {"orbit": {"axis": [1e308, 1e308, 0]}}}})",
        R"({"camera": {"position": [1e308, 0, 0], "target": [-1e308, 0, 0], "animation": {"orbit": {}}}})",
        R"({"lights": [{"radius": 18446744073709551616, "intensity": -9223372036854775809}]})",
        "{\"unknown\": " + deep + "}",
        "{\"camera\": " + deep + "}",
        deep,
    };
    for (const std::string& input : inputs) {
        SCOPED_TRACE(input.substr(0, 80));
        Parsed p;
        EXPECT_NO_THROW(p = parse_text(input));
        for (const std::string& e : p.errors)
            EXPECT_LT(e.size(), 300u) << e;
    }
    // Spot checks on a few.
    EXPECT_EQ(parse_text("{}").errors.size(), 0u);
    EXPECT_EQ(parse_text("\xEF\xBB\xBF{}").errors.size(), 0u);
    // 20,000 levels is past kMaxJsonDepth: refused before parsing, not a deep walk.
    EXPECT_EQ(
        parse_text("{\"unknown\": " + deep + "}").errors,
        (std::vector<std::string>{": invalid JSON: nested deeper than 256 arrays and objects"}));
    const std::string shallow = std::string(200, '[') + std::string(200, ']');
    EXPECT_EQ(parse_text("{\"unknown\": " + shallow + "}").errors,
              (std::vector<std::string>{"/unknown: unknown key \"unknown\""}));
    EXPECT_EQ(
        parse_text(
            R"({"lights": [{"radius": 18446744073709551616, "intensity": -9223372036854775809}]})")
            .errors,
        (std::vector<std::string>{
            "/lights/0/intensity: must be a non-negative number, got "
            "-9.223372036854776e+18",
            "/lights/0/radius: must be at most 1e+18 (so that its square "
            "stays finite in single precision), got 1.8446744073709552e+19"}));
    // Coordinates beyond kMaxCoordinate are refused where they are written, before an
    // orbit could derive an infinite radius from them.
    EXPECT_EQ(
        parse_text(
            R"({"camera": {"position": [1e308, 0, 0], "target": [-1e308, 0, 0], "animation": {"orbit": {}}}})")
            .errors,
        (std::vector<std::string>{
            "/camera/position/0: must have a magnitude of at most 1e+18 (so that its square stays "
            "finite in single precision), got 1e+308",
            "/camera/target/0: must have a magnitude of at most 1e+18 (so that its square stays "
            "finite in single precision), got -1e+308"}));
}

// ---------------------------------------------------------------------------
// Phase 2
// ---------------------------------------------------------------------------

TEST(SceneAssets, FullSceneLoads) {
    const std::string file = data("scenes/full.json");
    Diagnostics diag;
    Scene s = load_scene(file, diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();

    ASSERT_EQ(s.meshes.size(), 2u);
    EXPECT_EQ(s.meshes[0].vertices.size(), 4u);
    EXPECT_EQ(s.meshes[0].triangle_count(), 2u);
    ASSERT_EQ(s.meshes[0].submeshes.size(), 1u);
    EXPECT_EQ(s.meshes[1].submeshes.size(), 3u);

    // Textures: every image loaded; none added by the MTL (all shared).
    ASSERT_EQ(s.textures.size(), 5u);
    for (const Texture& t : s.textures) {
        EXPECT_FALSE(t.image.empty()) << t.path;
    }
    EXPECT_EQ(s.textures[0].image.width, 4);
    EXPECT_EQ(s.textures[0].image.height, 4);
    EXPECT_EQ(s.textures[3].image.width, 2);

    // normal_green "down": the green channel is flipped at load (100 -> 155).
    const Image& normal = s.textures[1].image;
    ASSERT_EQ(normal.rgba.size(), 4u * 4u * 4u);
    EXPECT_EQ(normal.rgba[0], 128);
    EXPECT_EQ(normal.rgba[1], 155);
    EXPECT_EQ(normal.rgba[2], 255);

    // Derived normal map: normal_map_from_height of the height image.
    const Image& height = s.textures[2].image;
    const Image& derived = s.textures[4].image;
    Image expected = normal_map_from_height(height);
    EXPECT_EQ(derived.width, expected.width);
    EXPECT_EQ(derived.height, expected.height);
    EXPECT_EQ(derived.rgba, expected.rgba);
    EXPECT_NE(derived.rgba, height.rgba);
    EXPECT_EQ(height.rgba[0], 0); // the height map itself is left as it is
    EXPECT_EQ(height.rgba[4], 80);

    // The custom program's text.
    const Material& stone = s.materials[0];
    EXPECT_EQ(stone.program.vertex_source.rfind("!!ARBvp1.0", 0), 0u);
    EXPECT_EQ(stone.program.fragment_source.rfind("!!ARBfp1.0", 0), 0u);

    // JSON materials: one material for every submesh.
    EXPECT_EQ(s.objects[0].submesh_materials, std::vector<int>{0});
    EXPECT_EQ(s.objects[1].submesh_materials, std::vector<int>{1});

    // MTL materials of scene_mtl.obj, then "default" for its faces with no material.
    ASSERT_EQ(s.materials.size(), 5u);
    const Material* painted = find_material(s, "scene_mtl/painted");
    const Material* carved = find_material(s, "scene_mtl/carved");
    const Material* fallback = find_material(s, "default");
    ASSERT_TRUE(painted && carved && fallback);
    EXPECT_EQ(s.materials[2].name, "scene_mtl/painted");
    EXPECT_EQ(s.materials[3].name, "scene_mtl/carved");
    EXPECT_EQ(s.materials[4].name, "default");
    // Submeshes in order of first use: no material, painted, carved.
    EXPECT_EQ(s.objects[2].submesh_materials, (std::vector<int>{4, 2, 3}));
    ASSERT_EQ(s.meshes[1].submeshes[0].mtl_material, -1);

    // painted: map_Kd, map_Ks (shared with the JSON textures), Ns 32, Ke 0.
    EXPECT_EQ(painted->diffuse.kind, Slot::Kind::Texture);
    EXPECT_EQ(painted->diffuse.texture, 0);
    EXPECT_EQ(painted->gloss.kind, Slot::Kind::Texture);
    EXPECT_EQ(painted->gloss.texture, 3);
    EXPECT_EQ(painted->normal.kind, Slot::Kind::None);
    EXPECT_EQ(painted->height.kind, Slot::Kind::None);
    EXPECT_EQ(painted->emissive.kind, Slot::Kind::None);
    EXPECT_FLOAT_EQ(painted->specular_power, 32.0f);
    // carved: Kd constant, Ks 0 -> no gloss, Ke constant, disp -> height + derived normal, Ns 0.
    EXPECT_EQ(carved->diffuse.kind, Slot::Kind::Constant);
    expect_vec(carved->diffuse.constant, glm::vec3(0.6f));
    EXPECT_EQ(carved->gloss.kind, Slot::Kind::None);
    EXPECT_EQ(carved->emissive.kind, Slot::Kind::Constant);
    expect_vec(carved->emissive.constant, glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(carved->height.kind, Slot::Kind::Texture);
    EXPECT_EQ(carved->height.texture, 2);
    EXPECT_EQ(carved->normal.kind, Slot::Kind::Texture);
    EXPECT_EQ(carved->normal.texture, 4);
    EXPECT_FLOAT_EQ(carved->specular_power, 8.0f);
    // default: diffuse 0.8, no gloss.
    EXPECT_EQ(fallback->diffuse.kind, Slot::Kind::Constant);
    expect_vec(fallback->diffuse.constant, glm::vec3(0.8f));
    EXPECT_EQ(fallback->gloss.kind, Slot::Kind::None);
}

TEST(SceneAssets, MtlMaterialsConvertedOncePerMesh) {
    TempDir dir;
    const std::string assets = data("assets");
    // Ks only (no map_Ks) -> constant gloss; map_Ke -> emissive texture; norm -> normal;
    // disp with a normal map -> no derived normal.
    dir.write("m.mtl", "newmtl shiny\nKd 0.1 0.2 0.3\nKs 0.5 0.5 0.25\nNs 64\nmap_Ke glow.png\n"
                       "norm n.png\ndisp h.png\n");
    dir.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl shiny\nf 1 2 3\n");
    dir.write("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    // 4x4 images written by the engine's own PNG writer.
    std::vector<std::uint8_t> pixels(4 * 4 * 4, 200);
    std::string error;
    for (const char* name : {"glow.png", "n.png", "h.png"})
        ASSERT_TRUE(write_png_atomic(dir.path(name), 4, 4, 4, pixels.data(), &error)) << error;
    const std::string file = dir.write("scene.json", R"({
        "materials": {"red": {"diffuse": [1, 0, 0]}},
        "objects": [{"mesh": "m.obj"}, {"mesh": "m.obj", "name": "again"},
                    {"mesh": "m.obj", "material": "red"},
                    {"mesh": "plain.obj"}, {"mesh": "plain.obj"}]})");
    Diagnostics diag;
    Scene s = load_scene(file, diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    std::vector<std::string> names;
    for (const Material& m : s.materials)
        names.push_back(m.name);
    EXPECT_EQ(names, (std::vector<std::string>{"red", "m/shiny", "default"}));
    EXPECT_EQ(s.objects[0].submesh_materials, std::vector<int>{1});
    EXPECT_EQ(s.objects[1].submesh_materials, std::vector<int>{1});
    EXPECT_EQ(s.objects[2].submesh_materials, std::vector<int>{0});
    EXPECT_EQ(s.objects[3].submesh_materials, std::vector<int>{2});
    EXPECT_EQ(s.objects[4].submesh_materials, std::vector<int>{2});
    const Material& shiny = s.materials[1];
    EXPECT_EQ(shiny.diffuse.kind, Slot::Kind::Constant);
    expect_vec(shiny.diffuse.constant, glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(shiny.gloss.kind, Slot::Kind::Constant);
    expect_vec(shiny.gloss.constant, glm::vec3(0.5f, 0.5f, 0.25f));
    ASSERT_EQ(shiny.emissive.kind, Slot::Kind::Texture);
    EXPECT_EQ(s.textures[static_cast<std::size_t>(shiny.emissive.texture)].path,
              (fs::path(dir.path("glow.png"))).lexically_normal().string());
    ASSERT_EQ(shiny.normal.kind, Slot::Kind::Texture);
    EXPECT_FALSE(s.textures[static_cast<std::size_t>(shiny.normal.texture)].from_height);
    EXPECT_EQ(fs::path(s.textures[static_cast<std::size_t>(shiny.normal.texture)].path).filename(),
              "n.png");
    ASSERT_EQ(shiny.height.kind, Slot::Kind::Texture);
    EXPECT_FLOAT_EQ(shiny.specular_power, 64.0f);
    EXPECT_EQ(s.textures.size(), 3u);
    for (const Texture& t : s.textures)
        EXPECT_EQ(t.image.width, 4) << t.path;
    (void)assets;
}

TEST(SceneAssets, FailingAssetsReportedAtTheirJsonPointer) {
    const std::string file = data("scenes/missing_assets.json");
    Diagnostics diag;
    Scene s = load_scene(file, diag);
    // An error in an OBJ file is at its own file (and line), the scene value that
    // names it under the message.
    const std::string garbage = data("assets/scene_garbage.obj");
    for (const Diagnostic& d : diag.items()) {
        if (d.file != garbage) {
            EXPECT_EQ(d.file, file) << d.to_string();
        }
    }

    struct Expected {
        std::string pointer;
        std::string message_start;
    };
    const Expected expected[] = {
        {"/objects/0/mesh", "cannot read OBJ \"" + data("assets/no_such_mesh.obj") + "\""},
        {"/objects/1/mesh", "cannot parse OBJ \"" + data("assets/scene_garbage.obj") + "\""},
        {"/materials/missing/diffuse",
         "cannot read image \"" + data("assets/no_such_texture.png") + "\""},
        {"/materials/truncated/diffuse",
         "cannot decode image \"" + data("assets/scene_truncated.png") + "\""},
        {"/materials/text/normal",
         "cannot decode image \"" + data("assets/scene_not_image.png") + "\""},
        {"/materials/programmed/program/vertex",
         "cannot read vertex program \"" + data("assets/no_such.vp") + "\": no such file"},
    };
    for (const Expected& e : expected) {
        // The garbage OBJ may be refused as unparsable or as having no faces.
        if (e.pointer == "/objects/1/mesh") {
            EXPECT_TRUE(diag.contains("the mesh of " + file)) << diag.to_string();
            EXPECT_TRUE(diag.contains(garbage + ": ")) << diag.to_string();
            continue;
        }
        const Diagnostic* d = find_error(diag, e.pointer);
        ASSERT_NE(d, nullptr) << e.pointer << "\n" << diag.to_string();
        EXPECT_TRUE(starts_with(d->message, e.message_start)) << d->message;
    }
    // One error per failing asset: the garbage OBJ is used twice but reported once.
    EXPECT_EQ(diag.size(), 6u) << diag.to_string();

    ASSERT_EQ(s.meshes.size(), 3u); // parallel to mesh_paths, empty on failure
    EXPECT_TRUE(s.meshes[0].vertices.empty());
    EXPECT_TRUE(s.meshes[1].vertices.empty());
    EXPECT_FALSE(s.meshes[2].vertices.empty());
    EXPECT_TRUE(s.objects[0].submesh_materials.empty());
    EXPECT_EQ(s.objects[2].submesh_materials, std::vector<int>{2});
    const Material* programmed = find_material(s, "programmed");
    ASSERT_TRUE(programmed);
    EXPECT_FALSE(programmed->program.fragment_source.empty()); // the readable one is still read
}

// An image an MTL file names is the OBJ's business, not the scene's: a missing one
// is a warning at its MTL line and the slot is left as if absent (the diffuse falls
// back to Kd), so a model with one missing image still renders.
TEST(SceneAssets, MissingMtlImageIsAWarningAtItsLine) {
    TempDir dir;
    const std::string mtl = dir.write("m.mtl", "newmtl a\nmap_Kd missing.png\nKd 0.5 0.25 1\n");
    dir.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    const std::string file =
        dir.write("scene.json", R"({"camera": {}, "lights": [{"position": [0, 0, 1]}],
                         "objects": [{"mesh": "q.obj"}, {"mesh": "m.obj"}, {"mesh": "m.obj"}]})");
    dir.write("q.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    Diagnostics diag;
    Scene s = load_scene(file, diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    ASSERT_EQ(diag.warnings().size(), 1u) << diag.warnings_to_string();
    EXPECT_EQ(diag.warnings()[0].file, mtl);
    EXPECT_EQ(diag.warnings()[0].line, 2);
    EXPECT_NE(diag.warnings()[0].message.find("missing.png"), std::string::npos);
    const Material* a = find_material(s, "m/a");
    ASSERT_TRUE(a);
    EXPECT_EQ(a->diffuse.kind, Slot::Kind::Constant);
    EXPECT_EQ(a->diffuse.constant, glm::vec3(0.5f, 0.25f, 1.0f));
    EXPECT_TRUE(s.textures.empty());
}

// A texture the scene JSON names stays an error, even when an MTL names it too.
TEST(SceneAssets, MissingJsonImageStaysAnError) {
    TempDir dir;
    dir.write("m.mtl", "newmtl a\nmap_Kd missing.png\n");
    dir.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    const std::string file = dir.write("scene.json",
                                       R"({"materials": {"j": {"diffuse": "missing.png"}},
            "objects": [{"mesh": "m.obj"}, {"mesh": "m.obj", "material": "j"}]})");
    Diagnostics diag;
    load_scene(file, diag);
    ASSERT_EQ(diag.size(), 1u) << diag.to_string();
    EXPECT_EQ(diag.items()[0].path, "/materials/j/diffuse");
}

TEST(SceneAssets, HeightFileFailureReportedOnce) {
    TempDir dir;
    dir.write("q.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string file = dir.write(
        "scene.json",
        R"({"materials": {"m": {"height": "nope.png"}}, "objects": [{"mesh": "q.obj", "material": "m"}]})");
    Diagnostics diag;
    Scene s = load_scene(file, diag);
    ASSERT_EQ(diag.size(), 1u) << diag.to_string();
    EXPECT_EQ(diag.items()[0].path, "/materials/m/height");
    ASSERT_EQ(s.textures.size(), 2u);
    EXPECT_TRUE(s.textures[0].image.empty());
    EXPECT_TRUE(s.textures[1].image.empty());
}

// ---------------------------------------------------------------------------
// State at a time
// ---------------------------------------------------------------------------

TEST(SceneState, CameraOrbitDefaultPhaseStartsAtRest) {
    struct Case {
        glm::dvec3 position, target, axis;
    };
    const Case cases[] = {
        {{1, 2, 6}, {0, 0.5, 0}, {0, 1, 0}},     {{0, 1.6, 4}, {0, 1, 0}, {0, 1, 0}},
        {{-3, 0.5, -2}, {1, 1, 1}, {0, 1, 0}},   {{0, 5, 3}, {0, 0, 0}, {1, 0, 0}}, // reference +Z
        {{2, -1, 4}, {0.5, 0, 0}, {-2, 0.1, 0}}, // reference +Z, axis near -X
        {{1, 2, 3}, {-1, 0, 2}, {0.3, 1, -0.2}}, {{5, 5, 5}, {0, 0, 0}, {1, 1, 0}},
        {{0, 0, 7}, {0, 0, 0}, {0, 0, -1}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(testing::Message()
                     << c.position.x << "," << c.position.y << "," << c.position.z << " axis "
                     << c.axis.x << "," << c.axis.y << "," << c.axis.z);
        char json[512];
        std::snprintf(
            json, sizeof json,
            R"({"camera": {"position": [%.17g, %.17g, %.17g], "target": [%.17g, %.17g, %.17g],
                         "animation": {"orbit": {"axis": [%.17g, %.17g, %.17g], "period_s": 7}}}})",
            c.position.x, c.position.y, c.position.z, c.target.x, c.target.y, c.target.z, c.axis.x,
            c.axis.y, c.axis.z);
        Parsed p = parse_text(json);
        ASSERT_TRUE(p.errors.empty()) << p.diag.to_string();
        const Camera& cam = p.scene.camera;
        ASSERT_TRUE(cam.motion.orbit);
        CameraState at0 = camera_at(cam, 0.0);
        expect_vec(at0.position, c.position, 1e-9);
        // A full period later, the same place; half a period, the opposite side of the axis.
        expect_vec(camera_at(cam, 7.0).position, c.position, 1e-9);
        const Orbit& o = *cam.motion.orbit;
        glm::dvec3 a = glm::normalize(c.axis);
        // The center lies on the axis through the target, at the camera's height.
        glm::dvec3 off = o.center - c.target;
        expect_vec(off - a * glm::dot(off, a), {0, 0, 0}, 1e-12);
        EXPECT_NEAR(glm::dot(c.position - o.center, a), 0.0, 1e-12);
        EXPECT_NEAR(o.radius, glm::length(c.position - o.center), 1e-12);
        glm::dvec3 half = camera_at(cam, 3.5).position;
        expect_vec(half, 2.0 * o.center - c.position, 1e-9);
        // The camera keeps looking at the target.
        expect_vec(camera_at(cam, 1.0).target, c.target);
    }

    // Explicit radius and phase are kept.
    Parsed p = parse_text(R"({"camera": {"position": [3, 0, 0], "target": [0, 0, 0],
        "animation": {"orbit": {"radius": 2, "phase_deg": 90, "center": [0, 1, 0]}}}})");
    ASSERT_TRUE(p.errors.empty()) << p.diag.to_string();
    EXPECT_DOUBLE_EQ(p.scene.camera.motion.orbit->radius, 2.0);
    EXPECT_DOUBLE_EQ(p.scene.camera.motion.orbit->phase_deg, 90.0);
    expect_vec(p.scene.camera.motion.orbit->center, {0, 1, 0});
    // +X at 0, v = cross(Y, X) = -Z at 90 degrees.
    expect_vec(camera_at(p.scene.camera, 0.0).position, {0, 1, -2});
}

TEST(SceneState, CameraAtCopiesTheRest) {
    Camera c;
    c.position = {1, 2, 3};
    c.target = {4, 5, 6};
    c.up = {0, 0, 1};
    c.fov_y_deg = 33;
    c.near = 0.5;
    c.far = 70;
    CameraState s = camera_at(c, 12.0);
    expect_vec(s.position, {1, 2, 3});
    expect_vec(s.target, {4, 5, 6});
    expect_vec(s.up, {0, 0, 1});
    EXPECT_DOUBLE_EQ(s.fov_y_deg, 33);
    EXPECT_DOUBLE_EQ(s.near, 0.5);
    EXPECT_DOUBLE_EQ(s.far, 70);
    Path path;
    path.keys = {{0.0, {0, 0, 0}}, {2.0, {2, 4, 6}}};
    c.motion.path = path;
    expect_vec(camera_at(c, 1.0).position, {1, 2, 3});
    expect_vec(camera_at(c, 5.0).position, {2, 4, 6});
}

TEST(SceneState, LightAtWithPulseOrbitAndColorPath) {
    Diagnostics diag;
    Scene s = parse_scene(data("scenes/full.json"), diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    const Light& sun = s.lights[0];
    // Orbit about +Z, center (0,3,0), radius 4, phase 90: u = +X, v = cross(Z, X) = +Y.
    LightState at0 = light_at(sun, 0.0);
    expect_vec(at0.position, {0, 7, 0});
    expect_vec(light_at(sun, 2.0).position, {-4, 3, 0}); // a quarter of 8 s later
    EXPECT_DOUBLE_EQ(at0.radius, 12.0);
    // Pulse: 2 * (1 + 0.5 sin(2 pi t / 2 + 30 deg)).
    for (double t : {0.0, 0.25, 0.7, 1.5}) {
        double expected = 2.0 * (1.0 + 0.5 * std::sin(2.0 * kPi * t / 2.0 + 30.0 * kPi / 180.0));
        EXPECT_NEAR(light_at(sun, t).intensity, expected, 1e-9) << t;
    }
    // Color: step path, looping over [0, 2).
    expect_vec(light_at(sun, 0.5).color, {1, 0, 0});
    expect_vec(light_at(sun, 1.5).color, {0, 1, 0});
    expect_vec(light_at(sun, 2.5).color, {1, 0, 0});

    // A light with nothing animated is its rest state.
    Light still;
    still.position = {1, 2, 3};
    still.color = {0.5, 0.25, 1};
    still.intensity = 3;
    still.radius = 7;
    LightState st = light_at(still, 42.0);
    expect_vec(st.position, {1, 2, 3});
    expect_vec(st.color, {0.5, 0.25, 1});
    EXPECT_DOUBLE_EQ(st.intensity, 3.0);
    EXPECT_DOUBLE_EQ(st.radius, 7.0);

    // Linear color path replaces the color; catmull-rom overshoot below zero is clamped.
    Light l;
    l.intensity = 2.0;
    Path linear;
    linear.keys = {{0.0, {1, 0, 0}}, {2.0, {0, 0, 1}}};
    l.color_path = linear;
    expect_vec(light_at(l, 1.0).color, {0.5, 0, 0.5});
    Path overshoot;
    overshoot.interpolation = Interpolation::CatmullRom;
    overshoot.keys = {{0.0, {0, 0, 0}}, {1.0, {0, 0, 0}}, {2.0, {1, 1, 1}}};
    ASSERT_LT(path_value(overshoot, 0.5).x, 0.0) << "the test needs an overshoot";
    l.color_path = overshoot;
    LightState lo = light_at(l, 0.5);
    expect_vec(lo.color, {0, 0, 0});
    // Pulse never negative, amplitude > 1.
    l.pulse = Pulse{3.0, 1.0, 0.0};
    EXPECT_GE(light_at(l, 0.75).intensity, 0.0);
    EXPECT_NEAR(light_at(l, 0.25).intensity, 2.0 * 4.0, 1e-9);
}

TEST(SceneState, ObjectTransformOrder) {
    Object o;
    o.position = {1, 2, 3};
    o.rotation_deg = {90, 90, 0};
    o.scale = {2, 1, 1};
    glm::dmat4 m = object_transform(o);
    // X is applied first: S then Rx then Ry then Rz then T.
    // (1,0,0) -> S (2,0,0) -> Rx (2,0,0) -> Ry(90) (0,0,-2) -> T (1,2,1).
    expect_vec(glm::dvec3(m * glm::dvec4(1, 0, 0, 1)), {1, 2, 1}, 1e-12);
    // (0,1,0) -> Rx(90) (0,0,1) -> Ry(90) (1,0,0) -> T (2,2,3).
    expect_vec(glm::dvec3(m * glm::dvec4(0, 1, 0, 1)), {2, 2, 3}, 1e-12);
    // Directions are not translated.
    expect_vec(glm::dvec3(m * glm::dvec4(0, 1, 0, 0)), {1, 0, 0}, 1e-12);

    // Z last: rotation (0, 90, 90), point (0,0,1) -> Ry (1,0,0) -> Rz (0,1,0).
    Object z;
    z.rotation_deg = {0, 90, 90};
    expect_vec(glm::dvec3(object_transform(z) * glm::dvec4(0, 0, 1, 1)), {0, 1, 0}, 1e-12);
    // Identity by default.
    EXPECT_EQ(object_transform(Object{}), glm::dmat4(1.0));
    // Scale with a negative component mirrors.
    Object mirror;
    mirror.scale = {-1, 1, 1};
    expect_vec(glm::dvec3(object_transform(mirror) * glm::dvec4(3, 4, 5, 1)), {-3, 4, 5});
}

TEST(SceneState, AnAnimatedCameraPassingAlongItsUpStillHasAView) {
    Camera camera;
    camera.position = {0, 5, 0};
    camera.target = {0, 0, 0};
    camera.up = {0, 1, 0}; // the parser rejects this at rest; a path may reach it
    CameraState state = camera_at(camera, 0.0);
    glm::dvec3 forward = glm::normalize(state.target - state.position);
    EXPECT_GT(glm::length(glm::cross(forward, glm::normalize(state.up))), 0.5);
}

} // namespace
