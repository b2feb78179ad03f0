// The load-time warnings of scene/precision.h: texture coordinates and triangles
// beyond what float interpolation carries (issue 19), each on either side of its
// limit, and the scene they are written for.
#include "scene/builder.h"
#include "scene/precision.h"
#include "support/quad_mesh.h"

#include <gtest/gtest.h>

namespace lanterne::test {
namespace {

// The quad scaled by `size` (meters) with UVs times `uv`, textured by a `texels`
// wide image, lit by a point light of `radius`.
Scene quad_scene(double size, float uv, int texels, double radius) {
    Scene scene;
    scene.file = "precision.json";
    SceneBuilder builder(scene);
    Mesh mesh = quad_mesh();
    for (Vertex& v : mesh.vertices)
        v.uv *= uv;
    const int texture = builder.add_texture("stone.png");
    scene.textures[std::size_t(texture)].image.width = texels;
    scene.textures[std::size_t(texture)].image.height = 8;
    Material m;
    m.name = "stone";
    m.diffuse.kind = Slot::Kind::Texture;
    m.diffuse.texture = texture;
    Object o;
    o.name = "floor";
    o.where.pointer = "/objects/0";
    o.mesh = builder.add_mesh("<quad>", mesh);
    o.material = builder.add_material(m);
    o.scale = glm::dvec3(size * 0.5);
    builder.add_object(o);
    Light lamp;
    lamp.name = "lamp";
    lamp.radius = radius;
    builder.add_light(lamp);
    builder.finish();
    return scene;
}

std::vector<std::string> warnings(const Scene& scene) {
    Diagnostics diag;
    warn_float_precision(scene, diag);
    std::vector<std::string> out;
    for (const Diagnostic& d : diag.warnings())
        out.push_back(d.to_string());
    return out;
}

TEST(FloatPrecision, TextureCoordinatesWarnOnceTheirStepIsHalfATexel) {
    // |u| * 2^-24 * 1024 = 0.5 at u = 8192.
    EXPECT_TRUE(warnings(quad_scene(1.0, 8000.0f, 1024, 5.0)).empty());
    const auto w = warnings(quad_scene(1.0, 1e5f, 1024, 5.0));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("precision.json: /objects/0: texture coordinates reach 1e+05"),
              std::string::npos)
        << w[0];
    EXPECT_NE(w[0].find("\"stone.png\" (1024 wide)"), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("keep |uv| under 8192"), std::string::npos) << w[0];
    // The same UVs on a 64-texel texture step by 0.38 texels: no warning.
    EXPECT_TRUE(warnings(quad_scene(1.0, 1e5f, 64, 5.0)).empty());
}

TEST(FloatPrecision, TrianglesWarnBeyond65536LightRadii) {
    // The quad's diagonal is its side times sqrt(2).
    EXPECT_TRUE(warnings(quad_scene(65536.0 * 6.5 / 1.5, 1.0f, 64, 6.5)).empty());
    const auto w = warnings(quad_scene(1e7, 1.0f, 64, 6.5));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("/objects/0: triangles up to 1.41e+07 long"), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("radius of light \"lamp\" (6.5)"), std::string::npos) << w[0];
    // Scale-free: the same scene 1e6 times larger, light and all, is as good.
    EXPECT_TRUE(warnings(quad_scene(1e6 * 65536.0 * 6.5 / 1.5, 1.0f, 64, 6.5e6)).empty());
}

} // namespace
} // namespace lanterne::test
