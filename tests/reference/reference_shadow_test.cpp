// Shadows in the reference (issue 12): a square occluder over a floor, lit by a
// point light to its side and seen from straight above, against the shadow that
// similar triangles give by hand; the shadow-boundary pixels the comparison leaves
// out; the switches (light "shadows", object "cast_shadows"); a closed box's own
// shadow; the any-hit BVH query against brute force.
#include "support/light_scenes.h"

#include "content/content.h"
#include "reference/bvh.h"
#include "reference/reference.h"
#include "reference/shadow.h"
#include "scene/builder.h"

#include "geometry/camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace lanterne;

namespace {

constexpr double kTol = 1e-9;
constexpr int kSize = 97;          // the floor seen straight down, 30 degrees: ~18 px per meter
constexpr double kAmbient = 0.125; // exact in float and double
const glm::dvec3 kLight(-3.0, 4.0, 0.0);
constexpr double kRadius = 10.0;
constexpr double kFovDeg = 30.0;

enum class Occluder { None, QuadDown, QuadUp, Box };

// A 20 x 20 m floor at y = 0 facing up (object 0) and, over it, a 1 x 1 m square
// occluder centered on (0, 1, 0) (object 1): a one-sided quad tessellated 8 x 8,
// facing down (the camera above cannot see it, culled; the shadow rays meet its
// front) or up (the shadow rays meet its back); or a closed box 0.2 m thick (y in
// [0.9, 1.1]), 4 x 4 quads per face. White diffuse, ambient 0.125, one white light at kLight
// and `more_lights`.
Scene shadow_scene(Occluder occluder, bool shadows = true, bool occluder_casts = true,
                   const std::vector<Light>& more_lights = {}) {
    Scene scene;
    scene.ambient = glm::vec3(float(kAmbient));
    SceneBuilder builder(scene);
    const int material = lanterne::test::add_white_floor(builder);

    if (occluder != Occluder::None) {
        Object o;
        o.name = "occluder";
        o.material = material;
        o.cast_shadows = occluder_casts;
        if (occluder != Occluder::Box) {
            content::PolyMesh quad; // a x b = (1,0,0) x (0,0,+-1) = -+y
            const double b = occluder == Occluder::QuadDown ? 1.0 : -1.0;
            content::add_grid(quad, {-0.5, 1, -0.5 * b}, {1, 0, 0}, {0, 0, b}, 8, 8, {0, 0}, {1, 0},
                              {0, 1});
            o.mesh = builder.add_mesh("<quad>", content::to_mesh(quad));
        } else {
            o.mesh = builder.add_mesh("<box>", content::to_mesh(content::cube(4)));
            o.position = {0.0, 1.0, 0.0};
            o.scale = {1.0, 0.2, 1.0};
        }
        builder.add_object(o);
    }
    Light light;
    light.name = "light";
    light.position = kLight;
    light.radius = kRadius;
    light.shadows = shadows;
    builder.add_light(light);
    for (const Light& l : more_lights)
        builder.add_light(l);
    builder.finish();
    return scene;
}

// Straight down onto (1.02, 0, 0.01) from 10 m, +x to the right, -z up the image;
// off (1, 0, 0) by a third of a pixel so that no edge of the shadow runs through a
// row or column of pixel centers.
CameraState top_camera() {
    CameraState c;
    c.position = {1.02, 10.0, 0.01};
    c.target = {1.02, 0.0, 0.01};
    c.up = {0.0, 0.0, -1.0};
    c.fov_y_deg = kFovDeg;
    c.near = 0.05;
    c.far = 100.0;
    return c;
}

ReferenceImage render(const Scene& scene) {
    ReferenceOptions options;
    options.threads = 2;
    return render_reference(scene, top_camera(), 0.0, kSize, kSize, options);
}

// Where pixel (x, y)'s ray meets the floor.
glm::dvec3 floor_point(int x, int y) {
    const CameraRay ray = PixelRays(top_camera(), kSize, kSize).through(x, y);
    return ray.origin + ray.direction * (-ray.origin.y / ray.direction.y);
}

// A pixel's width on the floor, straight below the camera (10 m away).
double footprint(const glm::dvec3& p) {
    return glm::length(p - top_camera().position) * 2.0 * std::tan(glm::radians(kFovDeg) / 2.0) /
           kSize;
}

// By similar triangles: the ray from a floor point P to the light crosses height h
// at P + (L - P) h / L.y. The quad blocks it when that point is in the square; the
// box when the segment meets [-0.5, 0.5] x [0.9, 1.1] x [-0.5, 0.5].
bool blocked(Occluder occluder, const glm::dvec3& p) {
    auto in_square = [&](double h) {
        const glm::dvec3 q = p + (kLight - p) * (h / kLight.y);
        return std::abs(q.x) < 0.5 && std::abs(q.z) < 0.5;
    };
    switch (occluder) {
    case Occluder::None:
        return false;
    case Occluder::QuadDown:
    case Occluder::QuadUp:
        return in_square(1.0);
    case Occluder::Box: {
        // The slabs: the segment's parameter range inside each pair of planes.
        const glm::dvec3 lo(-0.5, 0.9, -0.5), hi(0.5, 1.1, 0.5), d = kLight - p;
        double t0 = 0.0, t1 = 1.0;
        for (int a = 0; a < 3; ++a) {
            if (d[a] == 0.0) {
                if (p[a] < lo[a] || p[a] > hi[a])
                    return false;
                continue;
            }
            const double u = (lo[a] - p[a]) / d[a], v = (hi[a] - p[a]) / d[a];
            t0 = std::max(t0, std::min(u, v));
            t1 = std::min(t1, std::max(u, v));
        }
        return t0 < t1;
    }
    }
    return false;
}

// Lambert with the analytic attenuation, by hand: ambient + att * cos.
double lit_floor(const glm::dvec3& p) {
    const double d = glm::length(kLight - p);
    const double att = std::clamp(1.0 - (d / kRadius) * (d / kRadius), 0.0, 1.0);
    return kAmbient + att * (kLight.y - p.y) / d;
}

// Whether the shadow's edge is within `radius` of P on the floor: some point that
// close (16 directions, 4 distances) is on the other side of it.
bool edge_within(Occluder occluder, const glm::dvec3& p, double radius) {
    const bool here = blocked(occluder, p);
    for (int r = 1; r <= 4; ++r)
        for (int k = 0; k < 16; ++k) {
            const double a = k * (2.0 * M_PI / 16.0);
            const glm::dvec3 q = p + radius * r / 4.0 * glm::dvec3(std::cos(a), 0.0, std::sin(a));
            if (blocked(occluder, q) != here)
                return true;
        }
    return false;
}

double gray(const ReferenceImage& image, std::size_t i) {
    return image.rgb[3 * i];
}

struct FloorCheck {
    std::size_t shadowed = 0, lit = 0, flagged = 0, must_flag = 0;
};

// Every floor pixel against the hand-computed shadow:
//   - farther than 3.5 pixels from the shadow's edge (the band, 1.5 px across the
//     ray, is 1.5 / sin(elevation) px on the floor: at most 2.4 px here, where the
//     light is 39 degrees or more above the floor), it is exactly ambient inside the
//     shadow and exactly the lit value outside, and not flagged;
//   - within a pixel of the edge (less than the 1.5 px of the band), it is flagged.
FloorCheck check_floor(Occluder occluder, const ReferenceImage& image) {
    FloorCheck out;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const std::size_t i = std::size_t(y) * kSize + x;
            if (image.object[i] != 0)
                continue;
            const glm::dvec3 p = floor_point(x, y);
            const double f = footprint(p);
            const bool shadowed = blocked(occluder, p);
            if (!edge_within(occluder, p, 3.5 * f)) {
                const double expected = shadowed ? kAmbient : lit_floor(p);
                EXPECT_NEAR(gray(image, i), expected, kTol) << x << "," << y;
                EXPECT_EQ(image.shadow_boundary[i], 0) << x << "," << y;
                out.shadowed += shadowed;
                out.lit += !shadowed;
            }
            if (edge_within(occluder, p, 1.0 * f)) {
                EXPECT_EQ(image.shadow_boundary[i], 1) << x << "," << y;
                out.must_flag += 1;
            }
            out.flagged += image.shadow_boundary[i];
        }
    return out;
}

TEST(ReferenceShadow, OneSidedTessellatedQuadCastsTheSquareOfSimilarTrianglesFromEitherSide) {
    for (Occluder occluder : {Occluder::QuadDown, Occluder::QuadUp}) {
        SCOPED_TRACE(occluder == Occluder::QuadDown ? "facing down" : "facing up");
        const ReferenceImage image = render(shadow_scene(occluder));
        // The shadow is the square x in [1/3, 5/3], z in [-2/3, 2/3]; the camera sees
        // the floor everywhere but under a quad facing up (x up to 0.44).
        const FloorCheck c = check_floor(occluder, image);
        EXPECT_GT(c.shadowed, 200u); // 24 x 24 px, less 3.5 px on each side: 17 x 17
        EXPECT_GT(c.lit, 5000u);
        EXPECT_GT(c.must_flag, 100u);
        // Known pixels: the image's center pixel sees the shadow's center.
        const std::size_t center = (kSize / 2) * kSize + kSize / 2;
        EXPECT_EQ(image.object[center], 0);
        EXPECT_EQ(gray(image, center), kAmbient);
        EXPECT_EQ(image.shadow_boundary[center], 0);
        // Along the center row, the shadow ends where similar triangles put the far
        // edge: x = -3 + (0.5 + 3) * 4 / 3 = 5/3.
        for (int x = kSize / 2; x < kSize; ++x) {
            const glm::dvec3 p = floor_point(x, kSize / 2);
            if (std::abs(p.x - 5.0 / 3.0) > 3.5 * footprint(p)) {
                EXPECT_EQ(gray(image, std::size_t(kSize / 2) * kSize + x) == kAmbient,
                          p.x < 5.0 / 3.0)
                    << x;
            }
        }
        // The band: about 4 px across each of the 4 edges of 24 px, and nowhere along
        // the 7 x 2 interior lines of the tessellation inside the shadow (which
        // check_floor asserts pixel by pixel).
        EXPECT_LT(c.flagged, 4u * 24u * 6u);
    }
}

TEST(ReferenceShadow, ClosedBoxCastsItsShadowAndItsTopIsLit) {
    const ReferenceImage image = render(shadow_scene(Occluder::Box));
    const FloorCheck c = check_floor(Occluder::Box, image);
    EXPECT_GT(c.shadowed, 200u); // the camera sees part of the shadow past the box
    EXPECT_GT(c.must_flag, 20u);
    // The box's top (y = 1.1) below the camera's feet: lit, nothing in the way, far
    // from every silhouette edge of the box as the light sees it.
    const std::size_t top = (kSize / 2) * kSize + 30; // x about 0.05
    ASSERT_EQ(image.object[top], 1);
    const CameraRay ray = PixelRays(top_camera(), kSize, kSize).through(30, kSize / 2);
    const glm::dvec3 p = ray.origin + ray.direction * ((1.1 - ray.origin.y) / ray.direction.y);
    const double d = glm::length(kLight - p);
    EXPECT_NEAR(gray(image, top), kAmbient + (1.0 - d * d / (kRadius * kRadius)) * (4.0 - 1.1) / d,
                kTol);
    EXPECT_EQ(image.shadow_boundary[top], 0);
}

TEST(ReferenceShadow, WithoutShadowsTheOccluderChangesNothing) {
    // The quad is invisible from above: with the light's shadows off, the image is
    // bit for bit that of the floor alone, and nothing is flagged.
    const ReferenceImage off = render(shadow_scene(Occluder::QuadDown, false));
    const ReferenceImage bare = render(shadow_scene(Occluder::None, false));
    EXPECT_EQ(off.rgb, bare.rgb);
    EXPECT_EQ(off.object, bare.object);
    EXPECT_EQ(off.depth, bare.depth);
    EXPECT_EQ(std::count(off.shadow_boundary.begin(), off.shadow_boundary.end(), 1), 0);
    // And the floor is lit as by hand where the shadow would be.
    const std::size_t center = (kSize / 2) * kSize + kSize / 2;
    EXPECT_NEAR(gray(off, center), lit_floor(floor_point(kSize / 2, kSize / 2)), kTol);
}

TEST(ReferenceShadow, TheShadowsToggleTurnsEveryLightsShadowsOff) {
    // --disable shadows, as the renderer's RenderToggles::shadows.
    ReferenceOptions options;
    options.threads = 2;
    options.shadows = false;
    const ReferenceImage off = render_reference(shadow_scene(Occluder::QuadDown), top_camera(), 0.0,
                                                kSize, kSize, options);
    EXPECT_EQ(off.rgb, render(shadow_scene(Occluder::QuadDown, false)).rgb);
    EXPECT_EQ(std::count(off.shadow_boundary.begin(), off.shadow_boundary.end(), 1), 0);
}

TEST(ReferenceShadow, ALightWithoutShadowsPassesWhereAnotherIsBlocked) {
    // A second light, without shadows, at (-2, 4, 0.5), which the quad would hide
    // from the image's center too: there the floor gets the ambient term and the
    // second light's, by hand.
    Light second;
    second.name = "second";
    second.position = {-2.0, 4.0, 0.5};
    second.radius = kRadius;
    const Scene scene = shadow_scene(Occluder::QuadDown, true, true, {second});
    const ReferenceImage image = render(scene);
    const std::size_t center = (kSize / 2) * kSize + kSize / 2;
    const glm::dvec3 p = floor_point(kSize / 2, kSize / 2);
    const double d = glm::length(second.position - p);
    EXPECT_NEAR(gray(image, center), kAmbient + (1.0 - d * d / (kRadius * kRadius)) * 4.0 / d,
                kTol);
}

TEST(ReferenceShadow, AnOccluderThatCastsNoShadowBlocksNothing) {
    for (Occluder occluder : {Occluder::QuadDown, Occluder::QuadUp, Occluder::Box}) {
        const ReferenceImage on = render(shadow_scene(occluder, true, false));
        const ReferenceImage off = render(shadow_scene(occluder, false));
        EXPECT_EQ(on.rgb, off.rgb);
        EXPECT_EQ(std::count(on.shadow_boundary.begin(), on.shadow_boundary.end(), 1), 0);
    }
}

TEST(ReferenceShadow, TheDarkSideOfAClosedBoxIsInItsOwnShadow) {
    // A unit box at the origin with normals bent toward its corners, as a smoothed
    // mesh has them: on the +x face 0.3 below the top edge, the interpolated normal
    // leans up enough that a light above the box passes the normal test, while the
    // face itself (geometric normal +x) faces away from it. The shadow ray starts
    // inside the box and leaves through its top.
    Scene scene;
    scene.ambient = glm::vec3(float(kAmbient));
    SceneBuilder builder(scene);
    Material white;
    white.diffuse.kind = Slot::Kind::Constant;
    white.diffuse.constant = glm::vec3(1.0f);
    Mesh box = content::to_mesh(content::cube(1));
    for (Vertex& v : box.vertices)
        v.normal = glm::normalize(v.position);
    Object o;
    o.mesh = builder.add_mesh("<box>", box);
    o.material = builder.add_material(white);
    builder.add_object(o);
    Light light;
    light.position = {0.0, 3.0, 0.0};
    light.radius = 10.0;
    light.shadows = true;
    builder.add_light(light);
    builder.finish();

    CameraState camera;
    camera.position = {3.0, 0.2, 0.0};
    camera.target = {0.0, 0.2, 0.0};
    camera.fov_y_deg = kFovDeg;
    const int n = 51;
    const std::size_t center = (n / 2) * n + n / 2; // sees (0.5, 0.2, 0)
    const ReferenceImage shadowed = render_reference(scene, camera, 0.0, n, n);
    scene.lights[0].shadows = false;
    const ReferenceImage open = render_reference(scene, camera, 0.0, n, n);
    ASSERT_EQ(open.object[center], 0);
    EXPECT_GT(gray(open, center), kAmbient + 0.05); // the normal test lets the light in
    EXPECT_EQ(gray(shadowed, center), kAmbient);
    // The ray passes the top edge 0.053 away, 2 pixel footprints (0.026): no boundary.
    EXPECT_EQ(shadowed.shadow_boundary[center], 0);
}

TEST(ReferenceShadow, ShadowBoundaryPixelsAreExcludedAndCountedApart) {
    const ReferenceImage image = render(shadow_scene(Occluder::QuadDown));
    const std::size_t flagged =
        std::size_t(std::count(image.shadow_boundary.begin(), image.shadow_boundary.end(), 1));
    ASSERT_GT(flagged, 0u);
    // A frame off by 0.5 on every flagged pixel only: none of it is compared.
    std::vector<float> frame;
    for (std::size_t i = 0; i < image.object.size(); ++i) {
        for (int c = 0; c < 3; ++c)
            frame.push_back(float(image.rgb[3 * i + c]) + (image.shadow_boundary[i] ? 0.5f : 0.0f));
        frame.push_back(1.0f);
    }
    const ErrorReport e = compare_with_reference(frame, image);
    ASSERT_TRUE(e.valid());
    EXPECT_LT(e.max_abs, 1e-6);
    // The floor fills the view: no silhouette, every exclusion is a shadow boundary.
    EXPECT_EQ(e.shadow_boundary_pixels, flagged);
    EXPECT_EQ(e.excluded_pixels, flagged);
    EXPECT_EQ(e.compared_pixels + e.excluded_pixels, image.object.size());
    const std::vector<bool> mask = silhouette_mask(image);
    for (std::size_t i = 0; i < mask.size(); ++i)
        EXPECT_EQ(mask[i], image.shadow_boundary[i] == 1) << i;
}

TEST(ReferenceShadow, APixelOnASilhouetteAndAShadowBoundaryCountsAsASilhouette) {
    ReferenceImage r;
    r.width = 4;
    r.height = 1;
    r.rgb.assign(12, 0.25);
    r.object = {0, 0, 1, 1}; // a silhouette between pixels 1 and 2
    r.triangle = {0, 0, 1, 1};
    r.depth.assign(4, 1.0);
    r.shadow_boundary = {1, 1, 0, 0};
    std::vector<float> frame(16, 0.25f);
    const ErrorReport e = compare_with_reference(frame, r);
    EXPECT_EQ(e.excluded_pixels, 3u);        // pixels 0, 1, 2
    EXPECT_EQ(e.shadow_boundary_pixels, 1u); // pixel 0 alone
    EXPECT_EQ(e.compared_pixels, 1u);
}

TEST(ReferenceShadow, OccludedMatchesBruteForceBothFaces) {
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto point = [&] { return glm::dvec3(u(rng), u(rng), u(rng)); };
    std::vector<reference::BvhTriangle> triangles;
    for (int k = 0; k < 300; ++k) {
        reference::BvhTriangle t;
        t.p0 = point();
        t.p1 = t.p0 + 0.1 * point();
        t.p2 = t.p0 + 0.1 * point();
        t.mirrored = k % 3 == 0; // ignored: both faces block
        triangles.push_back(t);
    }
    reference::Bvh bvh;
    bvh.build(triangles);
    int blocked_count = 0;
    for (int k = 0; k < 2000; ++k) {
        reference::Ray ray;
        ray.origin = point();
        ray.direction = point() - ray.origin;
        bool brute = false;
        for (const reference::BvhTriangle& t : triangles)
            brute = brute || reference::intersect_triangle_two_sided(t, ray, 0.0, 1.0);
        // Each face by the one-sided test, with the triangle flipped for the back.
        bool either = false;
        for (reference::BvhTriangle t : triangles) {
            reference::RayHit h;
            either = either || reference::intersect_triangle(t, ray, 0.0, 1.0, &h);
            t.mirrored = !t.mirrored;
            either = either || reference::intersect_triangle(t, ray, 0.0, 1.0, &h);
        }
        EXPECT_EQ(brute, either) << k;
        EXPECT_EQ(bvh.occluded(ray, 0.0, 1.0), brute) << k;
        blocked_count += brute;
    }
    EXPECT_GT(blocked_count, 200);
    EXPECT_LT(blocked_count, 1800);
}

TEST(ReferenceShadow, EdgesNearARayByTheTolerancePulledTowardTheLight) {
    // One edge along z through (0, 1, 0); the ray from (d, 0, 0) to the light at
    // (0, 2, 0) passes it d / sqrt(4 + d^2) away, at 1 from the light, while the
    // point is sqrt(4 + d^2) from it: near when the tolerance at the point reaches d.
    reference::SilhouetteEdges edges;
    edges.build({{{0.0, 1.0, -1.0}, {0.0, 1.0, 1.0}}});
    const glm::dvec3 light(0.0, 2.0, 0.0);
    const double d = 0.01;
    EXPECT_TRUE(edges.near_ray({d, 0.0, 0.0}, light, d * 1.01));
    EXPECT_FALSE(edges.near_ray({d, 0.0, 0.0}, light, d * 0.99));
    // Beyond the point (below the floor), an edge on the ray's line is not near it.
    reference::SilhouetteEdges below;
    below.build({{{0.0, -1.0, -1.0}, {0.0, -1.0, 1.0}}});
    EXPECT_FALSE(below.near_ray({d, 0.0, 0.0}, light, 0.5));
}

} // namespace
