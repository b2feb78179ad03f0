// The reference renderer (engine/reference): hand-computed pixels of tiny
// scenes, visibility rules, texture sampling, the BVH against brute force, the
// silhouette mask and the error figures, and the PFM writer.
#include "io/io.h"
#include "reference/bvh.h"
#include "reference/reference.h"
#include "reference/sampling.h"
#include "scene/builder.h"
#include "scene/state.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

using namespace lanterne;
namespace fs = std::filesystem;

namespace {

constexpr double kTol = 1e-9;
constexpr int kSize = 5; // odd: the center pixel's ray is the view axis
constexpr std::size_t kCenter = (kSize / 2) * kSize + kSize / 2;

using Rgba = std::array<std::uint8_t, 4>;

// A quad in z = 0 spanning [-half, half]^2, facing +Z (counter-clockwise seen
// from +Z unless `flip`), uv (0,0) at the bottom-left, tangent +X, bitangent +Y.
Mesh quad_mesh(float half = 1.0f, bool flip = false) {
    Mesh mesh;
    const glm::vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const glm::vec2& c : corners) {
        Vertex v;
        v.position = glm::vec3(c * half, 0.0f);
        v.normal = {0.0f, 0.0f, 1.0f};
        v.uv = (c + 1.0f) * 0.5f;
        v.tangent = {1.0f, 0.0f, 0.0f, 1.0f};
        mesh.vertices.push_back(v);
    }
    mesh.indices = flip ? std::vector<std::uint32_t>{0, 2, 1, 0, 3, 2}
                        : std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3};
    mesh.submeshes.push_back({0, 6, -1});
    mesh.bounds_min = {-half, -half, 0.0f};
    mesh.bounds_max = {half, half, 0.0f};
    return mesh;
}

Slot constant(glm::vec3 c) {
    Slot s;
    s.kind = Slot::Kind::Constant;
    s.constant = c;
    return s;
}

// A 2x2 image; texels in file order: top-left, top-right, bottom-left, bottom-right.
Image image2x2(Rgba tl, Rgba tr, Rgba bl, Rgba br) {
    Image image;
    image.width = 2;
    image.height = 2;
    for (const Rgba& t : {tl, tr, bl, br})
        image.rgba.insert(image.rgba.end(), t.begin(), t.end());
    return image;
}

using Textures = std::vector<Texture>;

// A slot of texture "texture<n>" of `image`, n its index in `textures` and in the
// scene that quad_scene builds with them.
Slot texture(Textures& textures, Image image) {
    Texture t;
    t.path = "texture" + std::to_string(textures.size());
    t.image = std::move(image);
    textures.push_back(std::move(t));
    Slot s;
    s.kind = Slot::Kind::Texture;
    s.texture = int(textures.size()) - 1;
    return s;
}

glm::dvec3 rgb(const Rgba& t) {
    return glm::dvec3(t[0], t[1], t[2]) / 255.0;
}

Light light(glm::dvec3 position, glm::dvec3 color, double intensity, double radius) {
    Light l;
    l.position = position;
    l.color = color;
    l.intensity = intensity;
    l.radius = radius;
    return l;
}

// One quad (object 0, mesh 0) of one material, with `textures` and `lights`,
// through the SceneBuilder.
Scene quad_scene(const Material& material, const std::vector<Light>& lights = {},
                 const Textures& textures = {}, bool flip = false) {
    Scene scene;
    scene.ambient = {0.125f, 0.25f, 0.0625f};
    SceneBuilder builder(scene);
    for (const Texture& t : textures)
        scene.textures[std::size_t(builder.add_texture(t))].image = t.image;
    Object object;
    object.name = "quad";
    object.mesh = builder.add_mesh("quad", quad_mesh(1.0f, flip));
    object.material = builder.add_material(material);
    builder.add_object(object);
    for (const Light& l : lights)
        builder.add_light(l);
    builder.finish();
    return scene;
}

// Looks at the quad's center from `position`, 90 degree vertical field of view.
CameraState camera_at_origin(glm::dvec3 position = {0.0, 0.0, 2.0}) {
    CameraState c;
    c.position = position;
    c.target = {0.0, 0.0, 0.0};
    c.up = {0.0, 1.0, 0.0};
    c.fov_y_deg = 90.0;
    c.near = 0.05;
    c.far = 100.0;
    return c;
}

glm::dvec3 pixel(const ReferenceImage& image, std::size_t i) {
    return {image.rgb[3 * i], image.rgb[3 * i + 1], image.rgb[3 * i + 2]};
}

void expect_rgb(const glm::dvec3& actual, const glm::dvec3& expected, double tol = kTol) {
    EXPECT_NEAR(actual.r, expected.r, tol);
    EXPECT_NEAR(actual.g, expected.g, tol);
    EXPECT_NEAR(actual.b, expected.b, tol);
}

ReferenceOptions no_attenuation() {
    ReferenceOptions o;
    o.attenuation = false;
    o.threads = 1;
    return o;
}

glm::dvec3 ambient(const Scene& scene) {
    return glm::dvec3(scene.ambient);
}

// ---- hand-computed pixels ----

TEST(ReferenceShading, DiffuseOnlyCenterPixel) {
    Material m;
    m.diffuse = constant({0.75f, 0.5f, 0.25f});
    const glm::dvec3 lp(0.3, 0.4, 1.2), lc(0.9, 0.7, 0.5);
    Scene scene = quad_scene(m, {light(lp, lc, 1.1, 5.0)});
    ReferenceImage image =
        render_reference(scene, camera_at_origin(), 0.0, kSize, kSize, no_attenuation());

    // P = (0,0,0), frame = world axes: L_ts = normalize(L), n = (0,0,1).
    const glm::dvec3 d(0.75, 0.5, 0.25);
    const double ndl = lp.z / glm::length(lp);
    glm::dvec3 expected = ambient(scene) * d + lc * 1.1 * (ndl * d);
    expect_rgb(pixel(image, kCenter), expected);
    EXPECT_EQ(image.object[kCenter], 0);
    EXPECT_TRUE(image.triangle[kCenter] == 0 || image.triangle[kCenter] == 1);
    EXPECT_NEAR(image.depth[kCenter], 2.0, kTol);
}

TEST(ReferenceShading, DiffuseTextureSampledAtCenter) {
    Material m;
    const Rgba a{40, 80, 120, 255}, b{200, 10, 60, 255}, c{90, 250, 30, 255}, e{10, 20, 240, 255};
    Textures t;
    m.diffuse = texture(t, image2x2(a, b, c, e));
    const Scene scene = quad_scene(m, {light({0.0, 0.0, 1.0}, {1.0, 1.0, 1.0}, 0.5, 5.0)}, t);
    ReferenceImage image =
        render_reference(scene, camera_at_origin(), 0.0, kSize, kSize, no_attenuation());
    // uv (0.5, 0.5) on a 2x2 texture is the mean of the four texels; ndl = 1.
    glm::dvec3 d = (rgb(a) + rgb(b) + rgb(c) + rgb(e)) / 4.0;
    expect_rgb(pixel(image, kCenter), ambient(scene) * d + 0.5 * d);
}

TEST(ReferenceShading, SpecularCenterPixel) {
    Material m;
    m.diffuse = constant({0.75f, 0.5f, 0.25f});
    m.gloss = constant({0.5f, 0.25f, 0.125f});
    m.specular_power = 16.0f;
    const glm::dvec3 lp(0.3, 0.4, 1.2), lc(0.9, 0.7, 0.5);
    Scene scene = quad_scene(m, {light(lp, lc, 1.1, 5.0)});
    ReferenceImage image =
        render_reference(scene, camera_at_origin(), 0.0, kSize, kSize, no_attenuation());

    const glm::dvec3 d(0.75, 0.5, 0.25), g(0.5, 0.25, 0.125);
    const glm::dvec3 l = lp / glm::length(lp), v(0.0, 0.0, 1.0);
    const glm::dvec3 h = (l + v) / glm::length(l + v);
    const double spec = std::pow(h.z, 16.0);
    glm::dvec3 expected = ambient(scene) * d + lc * 1.1 * (l.z * d + spec * g);
    ASSERT_GT(expected.r, 1.0); // clamped
    ASSERT_LT(expected.g, 1.0);
    expect_rgb(pixel(image, kCenter), glm::clamp(expected, 0.0, 1.0));

    ReferenceOptions off = no_attenuation();
    off.specular = false;
    ReferenceImage plain = render_reference(scene, camera_at_origin(), 0.0, kSize, kSize, off);
    expect_rgb(pixel(plain, kCenter), ambient(scene) * d + lc * 1.1 * (l.z * d));
}

// With the camera off the axis, parallax shifts the diffuse lookup by
// (h * scale + bias) * V_ts.xy; the 2x2 texture's bilinear value there is
// written out by hand: near uv (0.5, 0.5) the four texels blend with weights
// 0.5 + 2 * du and 0.5 + 2 * dv.
struct ParallaxCase {
    Rgba tl{40, 80, 120, 255}, tr{200, 10, 60, 255}, bl{90, 250, 30, 255}, br{10, 20, 240, 255};
    glm::dvec3 eye{0.6, 0.3, 2.0};
    glm::dvec3 lp{-0.2, 0.5, 1.5}, lc{0.8, 0.9, 1.0};

    glm::dvec3 bilinear_near_center(glm::dvec2 uv) const {
        double ax = uv.x * 2.0 - 0.5, ay = uv.y * 2.0 - 0.5; // in (0, 1) near the center
        // GL row 0 is the image's bottom row.
        return (1 - ax) * (1 - ay) * rgb(bl) + ax * (1 - ay) * rgb(br) + (1 - ax) * ay * rgb(tl) +
               ax * ay * rgb(tr);
    }
    glm::dvec3 expected(const Scene& scene, const Material& m, double h) const {
        glm::dvec3 v = eye / glm::length(eye); // P = (0,0,0), frame = world axes
        double shift = h * double(m.parallax_scale) + double(m.parallax_bias);
        glm::dvec2 uv2 = glm::dvec2(0.5) + shift * glm::dvec2(v.x, v.y);
        glm::dvec3 d0 = (rgb(tl) + rgb(tr) + rgb(bl) + rgb(br)) / 4.0;
        double ndl = lp.z / glm::length(lp);
        return ambient(scene) * d0 + lc * (ndl * bilinear_near_center(uv2));
    }
};

TEST(ReferenceShading, ParallaxFromConstantHeight) {
    ParallaxCase pc;
    Textures t;
    Material m;
    m.height = constant({0.9f, 0.0f, 0.0f});
    m.parallax_scale = 0.25f; // large, so the shift is well resolved
    m.parallax_bias = -0.0625f;
    m.diffuse = texture(t, image2x2(pc.tl, pc.tr, pc.bl, pc.br));
    Scene s = quad_scene(m, {light(pc.lp, pc.lc, 1.0, 5.0)}, t);
    ReferenceImage image =
        render_reference(s, camera_at_origin(pc.eye), 0.0, kSize, kSize, no_attenuation());
    glm::dvec3 expected = pc.expected(s, m, double(0.9f));
    expect_rgb(pixel(image, kCenter), expected);
    // And the shift is real: without parallax the lookup stays at the center.
    ReferenceOptions off = no_attenuation();
    off.parallax = false;
    ReferenceImage flat = render_reference(s, camera_at_origin(pc.eye), 0.0, kSize, kSize, off);
    EXPECT_GT(glm::length(pixel(flat, kCenter) - expected), 1e-3);
    expect_rgb(pixel(flat, kCenter),
               pc.expected(s, m, -double(m.parallax_bias) / double(m.parallax_scale)));
}

TEST(ReferenceShading, ParallaxFromHeightTexture) {
    ParallaxCase pc;
    Textures t;
    Material m;
    m.parallax_scale = 0.25f;
    m.parallax_bias = -0.0625f;
    m.diffuse = texture(t, image2x2(pc.tl, pc.tr, pc.bl, pc.br));
    // Red 40, 80, 120, 200: 110 / 255 at the center.
    m.height =
        texture(t, image2x2({40, 0, 0, 255}, {80, 0, 0, 255}, {120, 0, 0, 255}, {200, 0, 0, 255}));
    Scene s = quad_scene(m, {light(pc.lp, pc.lc, 1.0, 5.0)}, t);
    ReferenceImage image =
        render_reference(s, camera_at_origin(pc.eye), 0.0, kSize, kSize, no_attenuation());
    expect_rgb(pixel(image, kCenter), pc.expected(s, m, 110.0 / 255.0));
}

TEST(ReferenceShading, NormalMapTexel) {
    Textures t;
    Material m;
    m.diffuse = constant({0.5f, 0.75f, 1.0f});
    // Mean at the center: (155, 121, 235).
    m.normal = texture(t, image2x2({150, 128, 230, 255}, {170, 100, 240, 255}, {160, 140, 220, 255},
                                   {140, 116, 250, 255}));
    const glm::dvec3 lp(0.7, -0.4, 1.1), lc(1.0, 0.5, 0.25);
    Scene s = quad_scene(m, {light(lp, lc, 0.9, 5.0)}, t);
    ReferenceImage image =
        render_reference(s, camera_at_origin(), 0.0, kSize, kSize, no_attenuation());

    glm::dvec3 n = glm::dvec3(155.0, 121.0, 235.0) / 255.0 * 2.0 - 1.0;
    n /= glm::length(n);
    const glm::dvec3 l = lp / glm::length(lp), d(0.5, 0.75, 1.0);
    const double ndl = std::max(glm::dot(n, l), 0.0);
    expect_rgb(pixel(image, kCenter), ambient(s) * d + lc * 0.9 * (ndl * d));

    ReferenceOptions off = no_attenuation();
    off.normal_maps = false;
    ReferenceImage flat = render_reference(s, camera_at_origin(), 0.0, kSize, kSize, off);
    expect_rgb(pixel(flat, kCenter), ambient(s) * d + lc * 0.9 * (l.z * d));
}

TEST(ReferenceShading, ConstantNormalIsNormalized) {
    Material m;
    m.diffuse = constant({1.0f, 1.0f, 1.0f});
    m.normal = constant({0.0f, 3.0f, 4.0f}); // normalized: (0, 0.6, 0.8)
    Scene s = quad_scene(m, {light({0.0, 0.0, 1.0}, {0.5, 0.5, 0.5}, 1.0, 5.0)});
    ReferenceImage image =
        render_reference(s, camera_at_origin(), 0.0, kSize, kSize, no_attenuation());
    expect_rgb(pixel(image, kCenter), ambient(s) + glm::dvec3(0.5 * 0.8));
}

TEST(ReferenceShading, AttenuationAtKnownDistance) {
    Material m;
    m.diffuse = constant({0.75f, 0.5f, 0.25f});
    Scene s = quad_scene(m, {light({0.0, 0.0, 1.5}, {1.0, 0.8, 0.6}, 1.0, 3.0)});
    ReferenceOptions o;
    o.threads = 1;
    const glm::dvec3 d(0.75, 0.5, 0.25);
    ReferenceImage image = render_reference(s, camera_at_origin(), 0.0, kSize, kSize, o);
    // |L| = 1.5, r = 3: 1 - 0.25; ndl = 1.
    expect_rgb(pixel(image, kCenter), ambient(s) * d + glm::dvec3(1.0, 0.8, 0.6) * 0.75 * d);

    s.lights[0].position = {0.0, 0.0, 3.5}; // beyond the radius: no light
    image = render_reference(s, camera_at_origin(), 0.0, kSize, kSize, o);
    expect_rgb(pixel(image, kCenter), ambient(s) * d);
}

TEST(ReferenceShading, TwoLightsSumThenClampOnce) {
    Material m;
    m.diffuse = constant({1.0f, 1.0f, 1.0f});
    Scene s = quad_scene(m, {light({0.0, 0.0, 1.0}, {1.0, 0.25, 0.0}, 0.8, 5.0),
                             light({0.0, 0.0, 1.0}, {1.0, 0.5, 0.0}, 0.8, 5.0)});
    ReferenceImage image =
        render_reference(s, camera_at_origin(), 0.0, kSize, kSize, no_attenuation());
    // Red: 0.125 + 0.8 + 0.8 = 1.725, clamped to 1; green: 0.25 + 0.2 + 0.4; blue: ambient.
    expect_rgb(pixel(image, kCenter), {1.0, 0.25 + 0.2 + 0.4, 0.0625});
}

TEST(ReferenceShading, EmissiveAddedInAmbientTermOnly) {
    Material m;
    m.diffuse = constant({0.5f, 0.5f, 0.5f});
    m.emissive = constant({0.25f, 0.0f, 0.125f});
    Scene s = quad_scene(m);
    ReferenceOptions o = no_attenuation();
    ReferenceImage image = render_reference(s, camera_at_origin(), 0.0, kSize, kSize, o);
    expect_rgb(pixel(image, kCenter), ambient(s) * 0.5 + glm::dvec3(0.25, 0.0, 0.125));
    o.emissive = false;
    image = render_reference(s, camera_at_origin(), 0.0, kSize, kSize, o);
    expect_rgb(pixel(image, kCenter), ambient(s) * 0.5);
}

TEST(ReferenceShading, NoNanWithLightOnTheSurface) {
    Material m;
    m.diffuse = constant({0.75f, 0.5f, 0.25f});
    m.gloss = constant({0.5f, 0.25f, 0.125f});
    Scene s = quad_scene(m, {light({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, 0.5, 2.0)});
    ReferenceOptions o;
    o.threads = 1;
    ReferenceImage image = render_reference(s, camera_at_origin(), 0.0, kSize, kSize, o);
    for (double v : image.rgb)
        ASSERT_TRUE(std::isfinite(v));
    // L = 0: L_ts stays zero, so the light is on neither side of the surface and
    // the side gate leaves it out, specular included (no NaN, no highlight).
    const glm::dvec3 d(0.75, 0.5, 0.25);
    expect_rgb(pixel(image, kCenter), ambient(s) * d);

    // Every feature from textures, the light still on the surface.
    Textures t;
    Material tm;
    tm.diffuse = texture(t, image2x2({40, 80, 120, 255}, {200, 10, 60, 255}, {90, 250, 30, 255},
                                     {10, 20, 240, 255}));
    tm.normal = texture(t, image2x2({128, 128, 255, 255}, {128, 128, 0, 255}, {0, 0, 0, 255},
                                    {255, 128, 128, 255}));
    tm.height =
        texture(t, image2x2({0, 0, 0, 255}, {255, 0, 0, 255}, {0, 0, 0, 255}, {255, 0, 0, 255}));
    tm.gloss = texture(
        t, image2x2({255, 255, 255, 255}, {0, 0, 0, 255}, {0, 0, 0, 255}, {255, 255, 255, 255}));
    Scene u = quad_scene(tm, {light({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, 1.0, 2.0)}, t);
    image = render_reference(u, camera_at_origin({0.3, 0.2, 2.0}), 0.0, 17, 13, o);
    for (double v : image.rgb)
        ASSERT_TRUE(std::isfinite(v));
}

// ---- visibility ----

TEST(ReferenceVisibility, BackgroundIsZero) {
    Material m;
    m.diffuse = constant({1.0f, 1.0f, 1.0f});
    Scene s = quad_scene(m, {light({0.0, 0.0, 1.0}, {1.0, 1.0, 1.0}, 1.0, 5.0)});
    ReferenceImage image =
        render_reference(s, camera_at_origin(), 0.0, kSize, kSize, no_attenuation());
    // The quad covers ndc [-0.5, 0.5]: the border pixels (ndc +-0.8) see nothing.
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            std::size_t i = std::size_t(y) * kSize + x;
            bool border = x == 0 || y == 0 || x == kSize - 1 || y == kSize - 1;
            EXPECT_EQ(image.object[i] < 0, border) << x << "," << y;
            if (border) {
                expect_rgb(pixel(image, i), glm::dvec3(0.0), 0.0);
                EXPECT_EQ(image.triangle[i], -1);
            }
        }
}

TEST(ReferenceVisibility, BackFacingQuadIsInvisible) {
    Material m;
    m.diffuse = constant({1.0f, 1.0f, 1.0f});
    Scene s = quad_scene(m, {}, {}, /*flip=*/true);
    ReferenceImage image =
        render_reference(s, camera_at_origin(), 0.0, kSize, kSize, no_attenuation());
    for (std::size_t i = 0; i < image.object.size(); ++i)
        EXPECT_EQ(image.object[i], -1);
    for (double v : image.rgb)
        EXPECT_EQ(v, 0.0);
    // Seen from behind, the flipped quad faces the camera.
    image = render_reference(s, camera_at_origin({0.0, 0.0, -2.0}), 0.0, kSize, kSize,
                             no_attenuation());
    EXPECT_EQ(image.object[kCenter], 0);
}

TEST(ReferenceVisibility, NearAndFarClip) {
    Material m;
    m.diffuse = constant({1.0f, 1.0f, 1.0f});
    Scene s = quad_scene(m);
    CameraState c = camera_at_origin();
    c.near = 2.5;
    EXPECT_EQ(render_reference(s, c, 0.0, kSize, kSize).object[kCenter], -1);
    c = camera_at_origin();
    c.far = 1.5;
    EXPECT_EQ(render_reference(s, c, 0.0, kSize, kSize).object[kCenter], -1);
    c.near = 1.9;
    c.far = 2.1;
    EXPECT_EQ(render_reference(s, c, 0.0, kSize, kSize).object[kCenter], 0);
}

TEST(ReferenceVisibility, SubmeshMaterialsAndSceneWideTriangleIds) {
    Material red, green;
    red.diffuse = constant({1.0f, 0.0f, 0.0f});
    green.diffuse = constant({0.0f, 1.0f, 0.0f});
    green.has_program = true; // custom programs get the engine equation
    // Object 0: far out of view; object 1: the visible quad, one submesh per triangle.
    Scene s;
    s.ambient = {1.0f, 1.0f, 1.0f};
    SceneBuilder builder(s);
    const int red_id = builder.add_material(red), green_id = builder.add_material(green);
    Object far;
    far.mesh = builder.add_mesh("quad", quad_mesh());
    far.material = red_id;
    far.position = {100.0, 0.0, 0.0};
    builder.add_object(far);
    Mesh two = quad_mesh();
    two.submeshes = {{0, 3, -1}, {3, 3, -1}};
    Object o;
    o.mesh = builder.add_mesh("two", two);
    o.submesh_materials = {red_id, green_id};
    builder.add_object(o);
    builder.finish();
    ReferenceImage image =
        render_reference(s, camera_at_origin(), 0.0, kSize, kSize, no_attenuation());
    // Pixel (3, 3) sees (0.8, -0.8): triangle 0 of the mesh (lower right); (1, 1) triangle 1.
    std::size_t lower_right = 3 * kSize + 3, upper_left = 1 * kSize + 1;
    EXPECT_EQ(image.object[lower_right], 1);
    EXPECT_EQ(image.triangle[lower_right], 2 + 0);
    EXPECT_EQ(image.triangle[upper_left], 2 + 1);
    expect_rgb(pixel(image, lower_right), {1.0, 0.0, 0.0});
    expect_rgb(pixel(image, upper_left), {0.0, 1.0, 0.0});
}

TEST(ReferenceVisibility, TransformedObjectFrame) {
    // The quad rotated to face +X and scaled non-uniformly; lit along +X.
    Material m;
    m.diffuse = constant({1.0f, 1.0f, 1.0f});
    Scene s = quad_scene(m, {light({1.0, 0.0, 1.0}, {1.0, 1.0, 1.0}, 1.0, 5.0)});
    s.ambient = {0.0f, 0.0f, 0.0f};
    s.objects[0].rotation_deg = {0.0, 90.0, 0.0};
    s.objects[0].scale = {2.0, 0.5, 3.0};
    ReferenceImage image =
        render_reference(s, camera_at_origin({2.0, 0.0, 0.0}), 0.0, kSize, kSize, no_attenuation());
    ASSERT_EQ(image.object[kCenter], 0);
    // N = +X, P = 0: ndl = cos(45 degrees).
    expect_rgb(pixel(image, kCenter), glm::dvec3(std::sqrt(0.5)));
}

TEST(ReferenceThreads, ThreadCountDoesNotChangeTheOutput) {
    Textures t;
    Material m;
    m.diffuse = texture(t, image2x2({40, 80, 120, 255}, {200, 10, 60, 255}, {90, 250, 30, 255},
                                    {10, 20, 240, 255}));
    m.normal = texture(t, image2x2({150, 128, 230, 255}, {170, 100, 240, 255}, {160, 140, 220, 255},
                                   {140, 116, 250, 255}));
    m.height =
        texture(t, image2x2({40, 0, 0, 255}, {80, 0, 0, 255}, {120, 0, 0, 255}, {200, 0, 0, 255}));
    m.gloss = constant({0.5f, 0.5f, 0.5f});
    Scene s = quad_scene(m,
                         {light({0.3, 0.4, 1.2}, {0.9, 0.7, 0.5}, 1.1, 3.0),
                          light({-0.5, 0.1, 0.6}, {0.2, 0.4, 1.0}, 2.0, 2.0)},
                         t);
    ReferenceOptions o;
    o.threads = 1;
    ReferenceImage one = render_reference(s, camera_at_origin({0.4, -0.3, 1.7}), 0.0, 41, 29, o);
    o.threads = 2;
    ReferenceImage two = render_reference(s, camera_at_origin({0.4, -0.3, 1.7}), 0.0, 41, 29, o);
    o.threads = 3;
    ReferenceImage three = render_reference(s, camera_at_origin({0.4, -0.3, 1.7}), 0.0, 41, 29, o);
    EXPECT_EQ(one.threads_used, 1);
    EXPECT_EQ(two.threads_used, 2);
    EXPECT_GE(one.seconds, 0.0);
    for (const ReferenceImage* other : {&two, &three}) {
        EXPECT_TRUE(
            std::memcmp(one.rgb.data(), other->rgb.data(), one.rgb.size() * sizeof(double)) == 0);
        EXPECT_EQ(one.object, other->object);
        EXPECT_EQ(one.triangle, other->triangle);
        EXPECT_TRUE(std::memcmp(one.depth.data(), other->depth.data(),
                                one.depth.size() * sizeof(double)) == 0);
    }
    std::size_t hits =
        std::count_if(one.object.begin(), one.object.end(), [](int o) { return o >= 0; });
    EXPECT_GT(hits, 100u);
}

TEST(ReferenceScene, FixtureLoadedFromJson) {
    Diagnostics diag;
    Scene scene = load_scene(std::string(LANTERNE_TEST_DATA) + "/reference/quad.json", diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    CameraState camera = camera_at(scene.camera, 0.0);
    ReferenceImage image = render_reference(scene, camera, 0.0, kSize, kSize);
    // The fixture: a unit quad at z = 0, camera at z = 2, diffuse (0.5, 0.25, 0.75),
    // ambient (0.125, 0.125, 0.125), a white light of intensity 0.5 at (0, 0, 1), radius 2.
    ASSERT_EQ(image.object[kCenter], 0);
    const glm::dvec3 d(0.5, 0.25, 0.75);
    expect_rgb(pixel(image, kCenter), 0.125 * d + 0.5 * 0.75 * d);
    EXPECT_EQ(image.object[0], -1);
}

// ---- texture sampling ----

TEST(ReferenceSampling, BilinearMatchesTheGlRuleOn2x2) {
    const Rgba tl{0, 40, 80, 255}, tr{100, 140, 180, 255}, bl{200, 220, 240, 255},
        br{60, 30, 10, 255};
    Image image = image2x2(tl, tr, bl, br);
    auto at = [&](double u, double v) {
        return glm::dvec3(reference::sample_texture(&image, {u, v}));
    };
    // Texel centers: GL row 0 (v = 0.25) is the image's bottom row.
    expect_rgb(at(0.25, 0.25), rgb(bl));
    expect_rgb(at(0.75, 0.25), rgb(br));
    expect_rgb(at(0.25, 0.75), rgb(tl));
    expect_rgb(at(0.75, 0.75), rgb(tr));
    // Midpoints.
    expect_rgb(at(0.5, 0.25), (rgb(bl) + rgb(br)) / 2.0);
    expect_rgb(at(0.25, 0.5), (rgb(bl) + rgb(tl)) / 2.0);
    expect_rgb(at(0.5, 0.5), (rgb(tl) + rgb(tr) + rgb(bl) + rgb(br)) / 4.0);
    expect_rgb(at(0.375, 0.25), 0.75 * rgb(bl) + 0.25 * rgb(br));
    // Wrap (GL_REPEAT): the edges blend with the opposite side.
    expect_rgb(at(0.0, 0.25), (rgb(bl) + rgb(br)) / 2.0);
    expect_rgb(at(1.0, 0.25), (rgb(bl) + rgb(br)) / 2.0);
    expect_rgb(at(0.25, 0.0), (rgb(bl) + rgb(tl)) / 2.0);
    expect_rgb(at(0.25, 1.0), (rgb(bl) + rgb(tl)) / 2.0);
    expect_rgb(at(0.0, 0.0), (rgb(tl) + rgb(tr) + rgb(bl) + rgb(br)) / 4.0);
    expect_rgb(at(-0.25, 0.25), rgb(br));
    expect_rgb(at(1.25, 0.25), rgb(bl));
    expect_rgb(at(3.25, -1.25), rgb(tl));
    expect_rgb(at(-0.125, 0.25), 0.75 * rgb(br) + 0.25 * rgb(bl));
    // Alpha too, and the renderer's white stand-in for a missing image.
    EXPECT_NEAR(reference::sample_texture(&image, {0.5, 0.5}).a, 1.0, kTol);
    Image empty;
    expect_rgb(glm::dvec3(reference::sample_texture(&empty, {0.3, 0.3})), glm::dvec3(1.0), 0.0);
    expect_rgb(glm::dvec3(reference::sample_texture(nullptr, {0.3, 0.3})), glm::dvec3(1.0), 0.0);
}

TEST(ReferenceSampling, NonSquareRowsFlipped) {
    // 3 wide, 2 high: the top image row is GL row 1.
    Image image;
    image.width = 3;
    image.height = 2;
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x)
            image.rgba.insert(image.rgba.end(), {std::uint8_t(10 * x + 100 * y), 0, 0, 255});
    auto red = [&](double u, double v) {
        return reference::sample_texture(&image, {u, v}).r * 255.0;
    };
    EXPECT_NEAR(red(0.5 / 3, 0.75), 0.0, kTol);   // top-left
    EXPECT_NEAR(red(2.5 / 3, 0.25), 120.0, kTol); // bottom-right
    EXPECT_NEAR(red(1.0 / 3, 0.25), 105.0, kTol); // between columns 0 and 1, bottom row
    EXPECT_NEAR(red(0.0, 0.75), 10.0, kTol);      // columns 2 and 0 wrap: (20 + 0) / 2
}

// ---- BVH ----

reference::BvhTriangle random_triangle(std::mt19937_64& rng, int id) {
    std::uniform_real_distribution<double> pos(-5.0, 5.0), edge(-1.0, 1.0);
    glm::dvec3 c(pos(rng), pos(rng), pos(rng));
    reference::BvhTriangle t;
    t.p0 = c + glm::dvec3(edge(rng), edge(rng), edge(rng));
    t.p1 = c + glm::dvec3(edge(rng), edge(rng), edge(rng));
    t.p2 = c + glm::dvec3(edge(rng), edge(rng), edge(rng));
    t.id = id;
    return t;
}

TEST(BvhTest, SameNearestHitAsBruteForce) {
    std::mt19937_64 rng(12345);
    std::vector<reference::BvhTriangle> tris;
    for (int i = 0; i < 4000; ++i)
        tris.push_back(random_triangle(rng, i));
    reference::Bvh bvh;
    bvh.build(tris);
    EXPECT_EQ(bvh.triangle_count(), tris.size());
    EXPECT_GT(bvh.node_count(), 1u);
    std::uniform_real_distribution<double> pos(-8.0, 8.0), target(-5.0, 5.0);
    int hits = 0;
    for (int i = 0; i < 3000; ++i) {
        reference::Ray ray;
        ray.origin = {pos(rng), pos(rng), pos(rng)};
        ray.direction = glm::dvec3(target(rng), target(rng), target(rng)) - ray.origin;
        if (i % 10 == 0) // some with zero components
            ray.direction = {i % 20 == 0 ? 0.0 : 1.0, 0.0, ray.origin.z > 0 ? -1.0 : 1.0};
        double t_min = i % 7 == 0 ? 0.3 : 0.0, t_max = i % 5 == 0 ? 0.8 : 1e30;
        reference::RayHit a = bvh.intersect(ray, t_min, t_max);
        reference::RayHit b = bvh.intersect_brute_force(ray, t_min, t_max);
        ASSERT_EQ(a.id, b.id) << "ray " << i;
        if (a.hit()) {
            ++hits;
            EXPECT_EQ(a.t, b.t);
            EXPECT_EQ(a.u, b.u);
            EXPECT_EQ(a.v, b.v);
            EXPECT_GE(a.t, t_min);
            EXPECT_LE(a.t, t_max);
        }
    }
    EXPECT_GT(hits, 300);
}

TEST(BvhTest, AMirroredTriangleFacesTheOtherWay) {
    // A mirroring transform turns counter-clockwise fronts clockwise: the same
    // triangle, flagged mirrored, is hit from behind and culled from the front.
    reference::BvhTriangle t;
    t.p0 = {-1, -1, 0};
    t.p1 = {1, -1, 0};
    t.p2 = {0, 1, 0};
    t.id = 7;
    reference::Ray front, back;
    front.origin = {0.2, 0.1, 1.0};
    front.direction = {0.0, 0.0, -1.0};
    back.origin = {0.2, 0.1, -1.0};
    back.direction = {0.0, 0.0, 1.0};
    reference::RayHit a, b;
    ASSERT_TRUE(reference::intersect_triangle(t, front, 0.0, 10.0, &a));
    EXPECT_FALSE(reference::intersect_triangle(t, back, 0.0, 10.0, &b));
    t.mirrored = true;
    EXPECT_FALSE(reference::intersect_triangle(t, front, 0.0, 10.0, &b));
    ASSERT_TRUE(reference::intersect_triangle(t, back, 0.0, 10.0, &b));
    // The same point, at the same distance and barycentrics.
    EXPECT_DOUBLE_EQ(a.t, b.t);
    EXPECT_NEAR(a.u, b.u, 1e-15);
    EXPECT_NEAR(a.v, b.v, 1e-15);
}

TEST(BvhTest, CoincidentTrianglesTieToTheHighestId) {
    // Every centroid in one point: no SAH split exists; the build still terminates
    // and the nearest hit on a tie is the highest id (the last in scene order,
    // which the GPU path shows).
    std::vector<reference::BvhTriangle> tris;
    for (int i = 0; i < 100; ++i) {
        reference::BvhTriangle t;
        t.p0 = {-1, -1, 0};
        t.p1 = {1, -1, 0};
        t.p2 = {0, 1, 0};
        t.id = 99 - i;
        tris.push_back(t);
    }
    reference::Bvh bvh;
    bvh.build(tris);
    reference::Ray ray;
    ray.origin = {0.0, 0.0, 1.0};
    ray.direction = {0.0, 0.0, -1.0};
    reference::RayHit hit = bvh.intersect(ray, 0.0, 10.0);
    EXPECT_EQ(hit.id, 99);
    EXPECT_DOUBLE_EQ(hit.t, 1.0);
    // From behind: culled.
    ray.origin = {0.0, 0.0, -1.0};
    ray.direction = {0.0, 0.0, 1.0};
    EXPECT_FALSE(bvh.intersect(ray, 0.0, 10.0).hit());
}

TEST(BvhTest, EmptyBvhMisses) {
    reference::Bvh bvh;
    bvh.build({});
    reference::Ray ray;
    EXPECT_FALSE(bvh.intersect(ray, 0.0, 1e30).hit());
}

// ---- silhouette mask and error figures ----

ReferenceImage flat_reference(int w, int h, double value = 0.25) {
    ReferenceImage r;
    r.width = w;
    r.height = h;
    r.rgb.assign(std::size_t(w) * h * 3, value);
    r.object.assign(std::size_t(w) * h, 0);
    r.triangle.assign(std::size_t(w) * h, 0);
    r.depth.assign(std::size_t(w) * h, 1.0);
    return r;
}

std::vector<float> frame_of(const ReferenceImage& r, double offset = 0.0) {
    std::vector<float> f;
    for (std::size_t i = 0; i < r.object.size(); ++i) {
        for (int c = 0; c < 3; ++c)
            f.push_back(float(r.rgb[3 * i + c] + offset));
        f.push_back(1.0f);
    }
    return f;
}

TEST(CompareMask, QuadOverBackgroundMarksOnlyTheBorder) {
    Material m;
    m.diffuse = constant({1.0f, 1.0f, 1.0f});
    Scene s = quad_scene(m);
    const int n = 21;
    ReferenceImage image = render_reference(s, camera_at_origin(), 0.0, n, n, no_attenuation());
    std::vector<bool> mask = silhouette_mask(image);
    ASSERT_EQ(mask.size(), std::size_t(n) * n);
    std::size_t excluded = 0;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            bool differs = false;
            for (auto [dx, dy] :
                 {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
                int nx = x + dx, ny = y + dy;
                if (nx >= 0 && ny >= 0 && nx < n && ny < n &&
                    image.object[std::size_t(ny) * n + nx] != image.object[std::size_t(y) * n + x])
                    differs = true;
            }
            EXPECT_EQ(mask[std::size_t(y) * n + x], differs) << x << "," << y;
            excluded += mask[std::size_t(y) * n + x];
        }
    EXPECT_GT(excluded, 0u);
    EXPECT_FALSE(mask[std::size_t(n / 2) * n + n / 2]); // inside
    EXPECT_FALSE(mask[0]);                              // far background
}

TEST(CompareMask, GrazingSurfacesAndFoldsAreCompared) {
    ReferenceImage r = flat_reference(8, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) // steep but steady (a grazing floor), then a fold
            r.depth[std::size_t(y) * 8 + x] = x < 4 ? 1.0 + 0.2 * x : 1.6 + 0.05 * (x - 3);
    std::vector<bool> mask = silhouette_mask(r);
    EXPECT_EQ(std::count(mask.begin(), mask.end(), true), 0);
}

TEST(CompareMask, FoldsBetweenTrianglesAreCompared) {
    ReferenceImage r = flat_reference(8, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) {
            std::size_t i = std::size_t(y) * 8 + x;
            r.depth[i] = x < 4 ? 1.0 + 0.01 * x : 1.03 - 0.01 * (x - 3); // a ridge at x = 3|4
            r.triangle[i] = x < 4 ? 1 : 2;
        }
    std::vector<bool> mask = silhouette_mask(r);
    EXPECT_EQ(std::count(mask.begin(), mask.end(), true), 0) << "only silhouettes are left out";
}

TEST(CompareMask, DepthStepOnTheSameObject) {
    ReferenceImage r = flat_reference(8, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x)
            r.depth[std::size_t(y) * 8 + x] = x < 4 ? 1.0 + 0.01 * x : 1.5; // smooth, then a step
    std::vector<bool> mask = silhouette_mask(r);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x)
            EXPECT_EQ(mask[std::size_t(y) * 8 + x], x == 3 || x == 4) << x << "," << y;
}

TEST(CompareReport, IdenticalImages) {
    ReferenceImage r = flat_reference(10, 10);
    for (std::size_t i = 0; i < r.rgb.size(); ++i)
        r.rgb[i] = double(i % 4) * 0.25;
    ErrorReport e = compare_with_reference(frame_of(r), r);
    EXPECT_EQ(e.rmse, 0.0);
    EXPECT_EQ(e.psnr, 100.0);
    EXPECT_EQ(e.max_abs, 0.0);
    EXPECT_EQ(e.p99, 0.0);
    EXPECT_EQ(e.compared_pixels, 100u);
    EXPECT_EQ(e.excluded_pixels, 0u);
    EXPECT_EQ(e.nan_count + e.inf_count, 0u);

    // 8-bit: the reference on exact byte values.
    for (std::size_t i = 0; i < r.rgb.size(); ++i)
        r.rgb[i] = double(i % 256) / 255.0;
    std::vector<std::uint8_t> bytes = to_rgba8(r);
    e = compare_with_reference(bytes, r);
    EXPECT_EQ(e.rmse, 0.0);
    EXPECT_EQ(e.psnr, 100.0);
}

TEST(CompareReport, KnownOffset) {
    ReferenceImage r = flat_reference(10, 10, 0.25);
    ErrorReport e = compare_with_reference(frame_of(r, 0.125), r);
    EXPECT_NEAR(e.rmse, 0.125, 1e-12);
    EXPECT_NEAR(e.psnr, 20.0 * std::log10(8.0), 1e-9);
    EXPECT_NEAR(e.max_abs, 0.125, 1e-12);
    EXPECT_NEAR(e.p99, 0.125, 1e-12);

    // One channel of one pixel off by 0.5 among 300 values: p99 ignores it.
    std::vector<float> f = frame_of(r);
    f[4 * 17 + 1] = 0.75f;
    e = compare_with_reference(f, r);
    EXPECT_NEAR(e.rmse, std::sqrt(0.25 / 300.0), 1e-12);
    EXPECT_NEAR(e.max_abs, 0.5, 1e-12);
    EXPECT_EQ(e.p99, 0.0);
    // Four of them reach the 99th percentile (nearest rank 297 of 300).
    for (int i : {20, 30, 40})
        f[4 * i] = 0.75f;
    e = compare_with_reference(f, r);
    EXPECT_NEAR(e.p99, 0.5, 1e-12);
    EXPECT_NEAR(e.rmse, std::sqrt(4 * 0.25 / 300.0), 1e-12);
}

TEST(CompareReport, NanAndInfInTheFrameMakeItInvalid) {
    ReferenceImage r = flat_reference(10, 10, 0.25);
    std::vector<float> f = frame_of(r);
    f[0] = std::numeric_limits<float>::quiet_NaN();
    f[4 + 1] = std::numeric_limits<float>::infinity();
    f[8 + 2] = -std::numeric_limits<float>::infinity();
    f[12 + 3] = std::numeric_limits<float>::quiet_NaN(); // alpha: not a color channel
    ErrorReport e = compare_with_reference(f, r);
    EXPECT_EQ(e.nan_count, 1u);
    EXPECT_EQ(e.inf_count, 2u);
    EXPECT_FALSE(e.valid());
    EXPECT_NE(e.invalid_reason.find("the frame has 1 NaN and 2 Inf"), std::string::npos)
        << e.invalid_reason;
    // No figure at all, so that no bound can be met by accident.
    EXPECT_TRUE(std::isnan(e.rmse));
    EXPECT_TRUE(std::isnan(e.psnr));
    EXPECT_TRUE(std::isnan(e.max_abs));
    EXPECT_TRUE(std::isnan(e.p99));
    EXPECT_FALSE(within_bounds(e, -1e9));
    EXPECT_FALSE(e.psnr >= 0.0);
}

TEST(CompareReport, InfInTheFrameAloneIsInvalid) {
    ReferenceImage r = flat_reference(64, 64, 0.5);
    std::vector<float> f = frame_of(r);
    f[4 * 1000 + 2] = std::numeric_limits<float>::infinity();
    ErrorReport e = compare_with_reference(f, r);
    EXPECT_EQ(e.inf_count, 1u);
    EXPECT_EQ(e.nan_count, 0u);
    EXPECT_FALSE(e.valid());
    EXPECT_FALSE(within_bounds(e, 0.0));
}

TEST(CompareReport, NonFiniteOnAnExcludedPixelStillInvalid) {
    ReferenceImage r = flat_reference(10, 4, 0.5);
    r.object[0] = -1; // pixels 0, 1 and 10 are silhouette pixels
    std::vector<float> f = frame_of(r);
    f[0] = std::numeric_limits<float>::quiet_NaN();
    ErrorReport e = compare_with_reference(f, r);
    EXPECT_EQ(e.nan_count, 1u);
    EXPECT_FALSE(e.valid());
}

TEST(CompareReport, NanInTheReferenceIsInvalidNeverPerfect) {
    // The case: a light whose color times intensity overflows leaves NaN
    // in the reference, which std::max and `rmse > 0` used to turn into 100 dB.
    ReferenceImage r = flat_reference(100, 100, 0.25);
    std::vector<float> f = frame_of(r);
    for (std::size_t i = 0; i < 2000; ++i)
        r.rgb[3 * i + 1] = std::numeric_limits<double>::quiet_NaN();
    r.rgb[3 * 5000] = std::numeric_limits<double>::infinity();
    ErrorReport e = compare_with_reference(f, r);
    EXPECT_EQ(e.reference_nan_count, 2000u);
    EXPECT_EQ(e.reference_inf_count, 1u);
    EXPECT_EQ(e.nan_count + e.inf_count, 0u);
    EXPECT_FALSE(e.valid());
    EXPECT_NE(e.invalid_reason.find("the reference has 2000 NaN and 1 Inf"), std::string::npos)
        << e.invalid_reason;
    EXPECT_NE(e.psnr, 100.0);
    EXPECT_NE(e.max_abs, 0.0);
    EXPECT_FALSE(e.rmse == 0.0);
    EXPECT_FALSE(within_bounds(e, 0.0));

    // The 8-bit frame of the same reference: the same verdict.
    std::vector<std::uint8_t> bytes(f.size());
    for (std::size_t i = 0; i < f.size(); ++i)
        bytes[i] = std::uint8_t(std::lround(f[i] * 255.0f));
    e = compare_with_reference(bytes, r);
    EXPECT_FALSE(e.valid());
    EXPECT_NE(e.psnr, 100.0);

    // And the heat map shows those pixels as full error (white), not as none.
    std::vector<std::uint8_t> heat = error_heat_map(f, r, 0.1);
    EXPECT_EQ(heat[4 * 10 + 0], 255);
    EXPECT_EQ(heat[4 * 10 + 2], 255);
}

TEST(CompareReport, FloatRenderCountsFeedTheValidityOfAnEightBitFrame) {
    ReferenceImage r = flat_reference(8, 8);
    for (std::size_t i = 0; i < r.rgb.size(); ++i)
        r.rgb[i] = double(i % 256) / 255.0;
    std::vector<std::uint8_t> bytes = to_rgba8(r);
    std::vector<float> unclamped = frame_of(r);
    ErrorReport e = compare_with_reference(bytes, unclamped, r);
    EXPECT_TRUE(e.valid()) << e.invalid_reason;
    EXPECT_EQ(e.psnr, 100.0);

    // The 8-bit frame cannot show it; the float render of the same frame can.
    unclamped[4 * 7] = std::numeric_limits<float>::quiet_NaN();
    unclamped[4 * 9 + 1] = std::numeric_limits<float>::infinity();
    unclamped[4 * 9 + 3] = std::numeric_limits<float>::infinity(); // alpha: not counted
    e = compare_with_reference(bytes, unclamped, r);
    EXPECT_EQ(e.nan_count, 1u);
    EXPECT_EQ(e.inf_count, 1u);
    EXPECT_FALSE(e.valid());
    EXPECT_TRUE(std::isnan(e.psnr));
    EXPECT_FALSE(within_bounds(e, 0.0));

    std::vector<float> short_render(4);
    EXPECT_THROW(compare_with_reference(bytes, short_render, r), std::invalid_argument);
}

TEST(CompareReport, NothingComparedIsInvalid) {
    ReferenceImage empty;
    ErrorReport e = compare_with_reference(std::vector<float>{}, empty);
    EXPECT_FALSE(e.valid());
    EXPECT_NE(e.invalid_reason.find("empty"), std::string::npos) << e.invalid_reason;
    EXPECT_TRUE(std::isnan(e.psnr));
    EXPECT_FALSE(within_bounds(e, 0.0));

    // A checkerboard of two objects: every pixel is on an outline.
    ReferenceImage board = flat_reference(4, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            board.object[std::size_t(y) * 4 + x] = (x + y) % 2;
    e = compare_with_reference(frame_of(board), board);
    EXPECT_EQ(e.compared_pixels, 0u);
    EXPECT_EQ(e.excluded_pixels, 16u);
    EXPECT_FALSE(e.valid());
    EXPECT_NE(e.invalid_reason.find("all 16 are silhouette pixels"), std::string::npos)
        << e.invalid_reason;
    EXPECT_FALSE(within_bounds(e, 0.0));
}

TEST(CompareReport, BlackFrameWhereTheReferenceIsLit) {
    ReferenceImage r = flat_reference(16, 16, 0.5);
    std::vector<float> f = frame_of(r);
    for (int i : {40, 41, 42}) // three pixels black in the frame
        f[4 * i] = f[4 * i + 1] = f[4 * i + 2] = 0.0f;
    ErrorReport e = compare_with_reference(f, r);
    EXPECT_TRUE(e.valid());
    EXPECT_EQ(e.black_mismatch_pixels, 3u);
    EXPECT_GT(e.psnr, 20.0);             // the average hides them ...
    EXPECT_FALSE(within_bounds(e, 0.0)); // ... the bound does not
    EXPECT_FALSE(within_bounds(e, -1e9));

    // The same in 8 bits.
    std::vector<std::uint8_t> bytes(f.size());
    for (std::size_t i = 0; i < f.size(); ++i)
        bytes[i] = std::uint8_t(std::lround(f[i] * 255.0f));
    e = compare_with_reference(bytes, r);
    EXPECT_EQ(e.black_mismatch_pixels, 3u);
    EXPECT_FALSE(within_bounds(e, 0.0));
}

TEST(CompareReport, BlackReferenceWhereTheFrameIsLit) {
    ReferenceImage r = flat_reference(16, 16, 0.0);
    std::vector<float> f = frame_of(r);
    f[4 * 100 + 1] = 0.5f; // one pixel lit (one channel is enough)
    ErrorReport e = compare_with_reference(f, r);
    EXPECT_TRUE(e.valid());
    EXPECT_EQ(e.black_mismatch_pixels, 1u);
    EXPECT_FALSE(within_bounds(e, 0.0));
}

TEST(CompareReport, DimDifferencesAreNoBlackMismatch) {
    // Black against a value under the threshold (a tier's rounding near black),
    // or two lit pixels however different: not a black mismatch.
    ReferenceImage r = flat_reference(16, 16, 0.0);
    r.rgb[3 * 20] = 0.9;
    std::vector<float> f = frame_of(r);
    f[4 * 10] = float(kBlackMismatchLit * 0.9);
    f[4 * 11 + 2] = 1.0f / 255.0f;
    f[4 * 20] = 0.1f;
    f[4 * 30] = 0.25f / 255.0f; // below half a level: black, against black
    ErrorReport e = compare_with_reference(f, r);
    EXPECT_TRUE(e.valid());
    EXPECT_EQ(e.black_mismatch_pixels, 0u);
    EXPECT_TRUE(within_bounds(e, 10.0));
    EXPECT_FALSE(within_bounds(e, 90.0));
}

TEST(CompareReport, WithinBoundsOfIdenticalAndCloseImages) {
    ReferenceImage r = flat_reference(10, 10, 0.25);
    ErrorReport e = compare_with_reference(frame_of(r), r);
    EXPECT_TRUE(within_bounds(e, 100.0));
    e = compare_with_reference(frame_of(r, 0.125), r); // 18.06 dB
    EXPECT_TRUE(within_bounds(e, 18.0));
    EXPECT_FALSE(within_bounds(e, 18.1));
}

TEST(CompareReport, OneLevelOffInALargeImageIsNotAHundred) {
    // One channel of one pixel of 2048x2048 off by one 8-bit level: the formula
    // gives 20 log10(255 sqrt(3 * 2048^2)) = 119 dB, which must not read as identical.
    ReferenceImage r = flat_reference(2048, 2048);
    for (std::size_t i = 0; i < r.rgb.size(); ++i)
        r.rgb[i] = double(i % 256) / 255.0;
    std::vector<std::uint8_t> bytes = to_rgba8(r);
    ErrorReport e = compare_with_reference(bytes, r);
    EXPECT_EQ(e.psnr, 100.0);
    EXPECT_TRUE(e.valid());
    const std::size_t pixel = 1024 * 2048 + 1000;
    bytes[4 * pixel + 1] = bytes[4 * pixel + 1] == 255 ? 254 : bytes[4 * pixel + 1] + 1;
    e = compare_with_reference(bytes, r);
    EXPECT_TRUE(e.valid());
    EXPECT_GT(e.rmse, 0.0);
    EXPECT_LT(e.psnr, 100.0);
    EXPECT_EQ(e.psnr, 99.99);
    EXPECT_FALSE(within_bounds(e, 100.0));
    EXPECT_TRUE(within_bounds(e, 99.0));

    // A float frame off by far less than a level: below 100 too.
    ReferenceImage small = flat_reference(10, 10, 0.25);
    std::vector<float> f = frame_of(small);
    f[4 * 3] = std::nextafter(0.25f, 1.0f);
    e = compare_with_reference(f, small);
    EXPECT_LT(e.psnr, 100.0);
}

TEST(CompareReport, SilhouettesExcluded) {
    ReferenceImage r = flat_reference(10, 4, 0.5);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 5; ++x) { // left half: background
            std::size_t i = std::size_t(y) * 10 + x;
            r.object[i] = -1;
            r.rgb[3 * i] = r.rgb[3 * i + 1] = r.rgb[3 * i + 2] = 0.0;
        }
    std::vector<float> f = frame_of(r);
    f[4 * (1 * 10 + 5)] = 1.0f; // error on a silhouette pixel: ignored
    f[4 * (1 * 10 + 4)] = 1.0f; // and on the background next to it
    ErrorReport e = compare_with_reference(f, r);
    EXPECT_EQ(e.excluded_pixels, 8u); // columns 4 and 5
    EXPECT_EQ(e.compared_pixels, 32u);
    EXPECT_EQ(e.rmse, 0.0);
    std::vector<float> wrong_size(7);
    EXPECT_THROW(compare_with_reference(wrong_size, r), std::invalid_argument);
}

TEST(CompareHeatMap, Colors) {
    ReferenceImage r = flat_reference(6, 1, 0.5);
    r.object[0] = -1; // pixels 0 and 1 excluded
    std::vector<float> f = frame_of(r);
    f[4 * 3] = 0.5f + 0.1f / 3.0f;     // a third of full scale: red
    f[4 * 4 + 2] = 0.9f;               // beyond full scale: white
    f[4 * 5 + 1] = 0.5f + 0.2f / 3.0f; // two thirds: yellow
    std::vector<std::uint8_t> heat = error_heat_map(f, r, 0.1);
    ASSERT_EQ(heat.size(), 24u);
    auto px = [&](int i) {
        return Rgba{heat[4 * i], heat[4 * i + 1], heat[4 * i + 2], heat[4 * i + 3]};
    };
    EXPECT_EQ(px(0), (Rgba{0, 0, 255, 255}));
    EXPECT_EQ(px(1), (Rgba{0, 0, 255, 255}));
    EXPECT_EQ(px(2), (Rgba{0, 0, 0, 255}));
    EXPECT_EQ(px(3), (Rgba{255, 0, 0, 255}));
    EXPECT_EQ(px(4), (Rgba{255, 255, 255, 255}));
    EXPECT_EQ(px(5), (Rgba{255, 255, 0, 255}));
}

// ---- output ----

TEST(ReferenceOutput, PfmRoundTrip) {
    ReferenceImage r = flat_reference(3, 2);
    for (std::size_t i = 0; i < r.rgb.size(); ++i)
        r.rgb[i] = 0.1 * double(i);
    fs::path path =
        fs::temp_directory_path() / ("lanterne_reference_" + std::to_string(::getpid()) + ".pfm");
    std::string error;
    ASSERT_TRUE(write_pfm(path.string(), r, &error)) << error;
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    fs::remove(path);
    const std::string header = "PF\n3 2\n-1.0\n";
    ASSERT_EQ(bytes.size(), header.size() + 3 * 2 * 3 * 4);
    EXPECT_EQ(bytes.substr(0, header.size()), header);
    auto value = [&](std::size_t k) {
        const unsigned char* p =
            reinterpret_cast<const unsigned char*>(bytes.data() + header.size() + 4 * k);
        std::uint32_t bits = std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 |
                             std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24; // little-endian
        float f;
        std::memcpy(&f, &bits, sizeof f);
        return f;
    };
    // Bottom row first: the first value is pixel (0, 1)'s red, rgb index 9.
    EXPECT_EQ(value(0), float(r.rgb[9]));
    EXPECT_EQ(value(4), float(r.rgb[10 + 3])); // pixel (1, 1) green
    EXPECT_EQ(value(9), float(r.rgb[0]));      // pixel (0, 0) red
    EXPECT_FALSE(write_pfm("/nonexistent-dir/x.pfm", r, &error));
    EXPECT_FALSE(error.empty());
}

TEST(ReferenceOutput, Rgba8Rounding) {
    ReferenceImage r = flat_reference(2, 1);
    r.rgb = {0.0, 0.5, 1.0, 0.2, 0.998, 0.001};
    std::vector<std::uint8_t> b = to_rgba8(r);
    EXPECT_EQ(b, (std::vector<std::uint8_t>{0, 128, 255, 255, 51, 254, 0, 255}));
}

} // namespace
