// The scenes of the spot and directional light tests (issue 12), shared by the
// reference's unit tests and the GL tests that hold the GPU to the reference.
#pragma once

#include "content/content.h"
#include "geometry/camera.h"
#include "reference/reference.h"
#include "scene/builder.h"
#include "scene/scene.h"
#include "scene/state.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace lanterne::test {

constexpr int kSize = 101;
constexpr double kAmbient = 0.125;
constexpr double kFovDeg = 40.0; // the camera's

// A white material and a 20 x 20 m floor of it at y = 0, facing up (the shadow
// tests' too); returns the material for what stands on it.
inline int add_white_floor(SceneBuilder& builder) {
    Material white;
    white.name = "white";
    white.diffuse.kind = Slot::Kind::Constant;
    white.diffuse.constant = glm::vec3(1.0f);
    const int material = builder.add_material(white);
    content::PolyMesh floor;
    content::add_grid(floor, {-10, 0, 10}, {20, 0, 0}, {0, 0, -20}, 1, 1, {0, 0}, {1, 0}, {0, 1});
    Object f;
    f.name = "floor";
    f.mesh = builder.add_mesh("<floor>", content::to_mesh(floor));
    f.material = material;
    builder.add_object(f);
    return material;
}

// A 2x2 checker, top row first: red, green over blue, white, clamped to its edge.
// Projected by a spot straight down, u runs along +x and v along -z (the image's up
// is -Z).
inline int add_checker(SceneBuilder& builder, Scene& scene) {
    Texture wanted;
    wanted.path = "<checker>";
    wanted.clamp = true;
    const int index = builder.add_texture(wanted);
    Image& image = scene.textures[std::size_t(index)].image;
    image.width = image.height = 2;
    image.rgba = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
    return index;
}

// add_white_floor and, optionally, a white unit cube standing on it centered on
// (0, 0.5, 0), with `light` (projecting add_checker's image when `checker`).
inline Scene floor_scene(Light light, bool box, bool checker = false) {
    Scene scene;
    scene.ambient = glm::vec3(float(kAmbient));
    SceneBuilder builder(scene);
    const int material = add_white_floor(builder);
    if (box) {
        Object o;
        o.name = "box";
        o.material = material;
        o.mesh = builder.add_mesh("<box>", content::to_mesh(content::cube(2)));
        o.position = {0.0, 0.5, 0.0};
        builder.add_object(o);
    }
    if (checker)
        light.texture = add_checker(builder, scene);
    builder.add_light(light);
    builder.finish();
    return scene;
}

// Straight down from 12 m, +x right, -z up the image, a third of a pixel off the
// axes so that no edge runs through pixel centers.
inline CameraState top_camera() {
    CameraState c;
    c.position = {0.013, 12.0, 0.007};
    c.target = {0.013, 0.0, 0.007};
    c.up = {0.0, 0.0, -1.0};
    c.fov_y_deg = kFovDeg;
    return c;
}

inline double footprint() { // a pixel's width on the floor, 12 m below
    return 12.0 * 2.0 * std::tan(glm::radians(kFovDeg) / 2.0) / kSize;
}

inline Light down_spot() {
    Light spot;
    spot.type = LightType::Spot;
    spot.position = {0.0, 4.0, 0.0};
    spot.target = {0.0, 0.0, 0.0};
    spot.fov_deg = 60.0;
    spot.radius = 8.0;
    return spot;
}

// The cone's half width on the floor, 4 m below: tan(30 degrees) * 4.
const double kHalfWidth = std::tan(glm::radians(30.0)) * 4.0;

inline double to_cone_edge(const glm::dvec3& p) {
    return std::min(std::abs(std::abs(p.x) - kHalfWidth), std::abs(std::abs(p.z) - kHalfWidth));
}

// The texel a floor point gets from add_checker's image, away from its middle.
inline glm::dvec3 checker_texel(const glm::dvec3& p) {
    const bool right = p.x > 0.0, up = p.z < 0.0;
    return up ? (right ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0))
              : (right ? glm::dvec3(1, 1, 1) : glm::dvec3(0, 0, 1));
}

inline Light sun_at_45() {
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = {1.0, -1.0, 0.0}; // 45 degrees down, toward +x
    sun.shadows = true;
    return sun;
}

// The unit box's shadow under sun_at_45: its top edge at height 1 lands 1 m further
// along +x, so the floor is dark for x in [0.5, 1.5] (the box hides [-0.5, 0.5]),
// |z| < 0.5.
inline bool in_box_shadow(const glm::dvec3& p) {
    return p.x > 0.5 && p.x < 1.5 && std::abs(p.z) < 0.5;
}
inline double to_box_shadow_edge(const glm::dvec3& p) {
    return std::min({std::abs(p.x - 1.5), std::abs(p.x - 0.5), std::abs(std::abs(p.z) - 0.5),
                     std::abs(p.x + 0.5)});
}

// Texels of add_checker are exact within a quarter of the image from its edges: the
// distance of a floor point inside the cone from where that stops holding.
inline double checker_exact_distance(const glm::dvec3& p) {
    const double quarter = kHalfWidth / 2.0;
    return std::min({std::abs(p.x) - quarter, kHalfWidth - std::abs(p.x), std::abs(p.z) - quarter,
                     kHalfWidth - std::abs(p.z)});
}

// Calls `check(point, pixel)` for every pixel of `image` (rendered from top_camera)
// showing `object` whose floor point is farther than `margin` from every edge
// `distance_to_edge` measures; returns how many it checked.
inline int for_floor_pixels(const ReferenceImage& image, int object,
                            const std::function<double(const glm::dvec3&)>& distance_to_edge,
                            double margin,
                            const std::function<void(const glm::dvec3&, std::size_t)>& check) {
    const PixelRays rays(top_camera(), image.width, image.height);
    int checked = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const std::size_t i = std::size_t(y) * image.width + x;
            if (image.object[i] != object)
                continue;
            const CameraRay ray = rays.through(x, y);
            const glm::dvec3 p = ray.origin + ray.direction * (-ray.origin.y / ray.direction.y);
            if (distance_to_edge(p) <= margin)
                continue;
            check(p, i);
            ++checked;
        }
    return checked;
}

} // namespace lanterne::test
