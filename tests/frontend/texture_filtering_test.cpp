// Which draws need mipmaps (engine/lighting/texture_filtering.h), without a GL
// context: the texel density of a mesh, the bound on texels per pixel against
// the exact footprint of pixels on the plane, and the draws it marks.
#include "frontend/texture_filtering.h"
#include "scene/builder.h"
#include "scene/state.h"
#include "support/quad_mesh.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

using namespace lanterne;

namespace {

constexpr int kWidth = 1600, kHeight = 1000;
constexpr int kTextureSide = 256;

// The quad (quad_mesh.h), or `mesh`, its material sampling one 256x256 texture:
// 128 texels per meter.
Scene textured_quad(double camera_distance, Mesh mesh = test::quad_mesh()) {
    Scene scene;
    scene.file = "texture_filtering_test.json";
    SceneBuilder builder(scene);
    Material m;
    m.name = "stone";
    m.diffuse.kind = Slot::Kind::Texture;
    m.diffuse.texture = builder.add_texture("stone.png");
    Image& image = scene.textures[std::size_t(m.diffuse.texture)].image;
    image.width = image.height = kTextureSide;
    Object o;
    o.name = "quad";
    o.mesh = builder.add_mesh("quad.obj", std::move(mesh));
    o.material = builder.add_material(m);
    builder.add_object(o);
    Light l;
    l.position = {0.0, 0.0, 0.5};
    l.radius = 10.0;
    builder.add_light(l);
    builder.finish();
    scene.camera.position = {0.0, 0.0, camera_distance};
    scene.camera.target = {0.0, 0.0, 0.0};
    return scene;
}

FramePlan plan_of(const Scene& scene, const CullData& cull) {
    FrameView view;
    view.camera = camera_at(scene.camera, 0.0);
    view.width = kWidth;
    view.height = kHeight;
    return plan_frame(scene, cull, RenderSettings{}, view, RenderToggles{});
}

struct Marked {
    bool ambient_minified = true, light_minified = true;
};
Marked mark(const Scene& scene) {
    CullData cull = build_cull_data(scene);
    FramePlan plan = plan_of(scene, cull);
    mark_magnified_draws(plan, cull, texel_density(scene, cull));
    EXPECT_EQ(plan.ambient.size(), 1u);
    EXPECT_EQ(plan.lights.at(0).interactions.size(), 1u);
    return {plan.ambient.at(0).minified, plan.lights.at(0).interactions.at(0).minified};
}

// The focal length in pixels of the default 60-degree camera at kHeight rows.
double focal_pixels() {
    return 0.5 * kHeight / std::tan(glm::radians(30.0));
}

TEST(TexelDensity, IsTheTextureSideOverTheMetersItSpans) {
    Scene scene = textured_quad(5.0);
    EXPECT_NEAR(texel_density(scene, build_cull_data(scene)).per_submesh[0][0], 128.0, 1e-9);
    // Stretched 2x along x: a meter spans half the texels that way, as many the other.
    scene.objects[0].scale = {2.0, 1.0, 1.0};
    EXPECT_NEAR(texel_density(scene, build_cull_data(scene)).per_submesh[0][0], 128.0, 1e-9);
    scene.objects[0].scale = glm::dvec3(2.0);
    EXPECT_NEAR(texel_density(scene, build_cull_data(scene)).per_submesh[0][0], 64.0, 1e-9);
    scene.objects[0].uv_scale = {3.0f, 1.0f};
    EXPECT_NEAR(texel_density(scene, build_cull_data(scene)).per_submesh[0][0], 192.0, 1e-9);
    scene.materials[0].diffuse = Slot{};
    EXPECT_EQ(texel_density(scene, build_cull_data(scene)).per_submesh[0][0], 0.0);
}

TEST(TexelsPerPixel, FaceOnTheBoundIsDepthTimesTheFarthestCornerOverFocalTimesHeight) {
    const double d = 5.0;
    Scene scene = textured_quad(d);
    CullData cull = build_cull_data(scene);
    FramePlan plan = plan_of(scene, cull);
    const Cluster& c = cull.objects[0].submeshes[0].at(0);
    ASSERT_TRUE(c.flat);
    // Face on: depth d everywhere, the plane d away, the corners sqrt(2 + d^2).
    EXPECT_NEAR(texels_per_pixel_bound(c, 128.0, plan),
                128.0 * d * std::sqrt(2.0 + d * d) / (focal_pixels() * d), 1e-9);
}

// The exact texels one pixel step spans where a pixel's ray meets the plane z =
// 0, found by casting the rays through it and its neighbours.
double exact_texels_per_pixel(const FramePlan& plan, double px, double py) {
    const glm::dmat4 inverse = glm::inverse(plan.projection * plan.view);
    auto hit = [&](double x, double y) {
        const glm::dvec2 ndc(2.0 * x / kWidth - 1.0, 2.0 * y / kHeight - 1.0);
        glm::dvec4 far = inverse * glm::dvec4(ndc, 1.0, 1.0);
        const glm::dvec3 direction = glm::dvec3(far) / far.w - plan.eye;
        const double t = -plan.eye.z / direction.z;
        return glm::dvec2(plan.eye + t * direction) * 0.5 * double(kTextureSide);
    };
    const glm::dvec2 p = hit(px, py);
    return std::max(glm::length(hit(px + 1, py) - p), glm::length(hit(px, py + 1) - p));
}

TEST(TexelsPerPixel, BoundsTheExactFootprintFromObliqueViews) {
    const glm::dvec3 eyes[] = {{0, 0, 3}, {2.5, 0.5, 1.5}, {-1, -3, 0.8}, {0.3, 0.2, 9}};
    for (const glm::dvec3& eye : eyes) {
        Scene scene = textured_quad(5.0);
        scene.camera.position = eye;
        CullData cull = build_cull_data(scene);
        FramePlan plan = plan_of(scene, cull);
        const double bound =
            texels_per_pixel_bound(cull.objects[0].submeshes[0].at(0), 128.0, plan);
        double most = 0.0;
        const glm::dmat4 to_clip = plan.projection * plan.view;
        for (int i = 0; i <= 40; ++i)
            for (int j = 0; j <= 40; ++j) {
                const glm::dvec4 clip = to_clip * glm::dvec4(-1 + i / 20.0, -1 + j / 20.0, 0, 1);
                if (clip.w <= 0.0)
                    continue;
                const double x = (clip.x / clip.w * 0.5 + 0.5) * kWidth;
                const double y = (clip.y / clip.w * 0.5 + 0.5) * kHeight;
                if (x < 0 || y < 0 || x > kWidth - 1 || y > kHeight - 1)
                    continue;
                most = std::max(most, exact_texels_per_pixel(plan, x, y));
            }
        EXPECT_GT(most, 0.0);
        EXPECT_LE(most, bound) << "eye " << eye.x << " " << eye.y << " " << eye.z;
        // Conservative, not useless: within 3x of the exact peak at these views.
        EXPECT_LT(bound, 3.0 * most) << "eye " << eye.x << " " << eye.y << " " << eye.z;
    }
}

TEST(MarkMagnifiedDraws, NearFaceOnIsMagnifiedFarIsNot) {
    // At 1000 rows: 0.77 texels per pixel at most from 5 m, 1.2 from 8 m.
    Marked near = mark(textured_quad(5.0));
    EXPECT_FALSE(near.ambient_minified);
    EXPECT_FALSE(near.light_minified);
    Marked far = mark(textured_quad(8.0));
    EXPECT_TRUE(far.ambient_minified);
    EXPECT_TRUE(far.light_minified);
}

TEST(MarkMagnifiedDraws, EdgeOnAndCurvedSurfacesKeepMipmaps) {
    Scene edge_on = textured_quad(5.0);
    edge_on.camera.position = {0.0, -5.0, 0.0}; // in the quad's plane
    edge_on.camera.target = {0.0, 0.0, 0.0};
    edge_on.camera.up = {0.0, 0.0, 1.0};
    edge_on.lights[0].position = {0.0, -1.0, 0.5};
    EXPECT_TRUE(mark(edge_on).ambient_minified);
    Mesh bent_quad = test::quad_mesh();
    bent_quad.vertices[2].position.z = 0.5; // no longer one plane
    bent_quad.bounds_max.z = 0.5;
    Scene bent = textured_quad(5.0, bent_quad);
    EXPECT_TRUE(mark(bent).ambient_minified);
}

} // namespace
