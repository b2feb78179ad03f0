// Deep shadow stacks (issue 19, class 3): n thin square plates stacked one above the
// other, so that a light's ray through the stack crosses every one of them, over a
// grey floor that casts nothing. Shared by the front end's planning tests and the GL
// tests that hold every tier to the reference.
#pragma once

#include "content/content.h"
#include "scene/builder.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <string>

namespace lanterne::test {

// Each plate is 1 x 1 m and 0.5 mm thick, 1 mm above the one under it, the lowest
// centered on (0, 2, 0). The light, at (-2, 5, 0), is off to the side, so that the
// stack's shadow falls on the floor beside it, where the camera (10 m above, looking
// down) sees it: every plate's shadow is the square scaled from the light, each a
// little further along +x, and the core of the shadow, from x = 0.78 to 2.17 m, lies
// in all of them.
constexpr double kPlateHalf = 0.5, kPlateThickness = 0.0005, kPlateSpacing = 0.001;
constexpr double kPlateBase = 2.0;

// The plates as one mesh: `n` boxes of 12 triangles, each its own closed shell.
inline content::PolyMesh plate_mesh(int n) {
    content::PolyMesh mesh;
    const content::PolyMesh box = content::cube(1);
    for (int k = 0; k < n; ++k) {
        const int first = int(mesh.positions.size());
        const glm::dvec3 scale(2.0 * kPlateHalf, kPlateThickness, 2.0 * kPlateHalf);
        const glm::dvec3 center(0.0, kPlateBase + k * kPlateSpacing, 0.0);
        for (std::size_t v = 0; v < box.positions.size(); ++v)
            mesh.vertex(center + box.positions[v] * scale, box.uvs[v], box.normals[v]);
        for (const content::Polygon& p : box.polygons) {
            content::Polygon q = p;
            for (content::Corner& c : q.corners)
                c.v = c.t = c.n = c.v + first;
            mesh.polygons.push_back(q);
        }
    }
    return mesh;
}

enum class Plates { Objects, OneMesh };
enum class PlateLight { Point, Directional };

// The floor, camera and light of the plate scenes; `add_casters(builder, material)`
// adds what stands between the light and the floor.
template <typename AddCasters> Scene plate_scene(PlateLight light_type, AddCasters&& add_casters) {
    Scene scene;
    scene.ambient = glm::vec3(0.1f);
    scene.camera.position = {0.013, 10.0, 0.007}; // a third of a pixel off the axes
    scene.camera.target = {0.013, 0.0, 0.007};
    scene.camera.up = {0.0, 0.0, -1.0};
    scene.camera.fov_y_deg = 60.0;
    SceneBuilder builder(scene);
    Material grey;
    grey.name = "grey";
    grey.diffuse.kind = Slot::Kind::Constant;
    grey.diffuse.constant = glm::vec3(0.5f);
    const int material = builder.add_material(grey);
    content::PolyMesh floor;
    // 40 x 40 quads: the fast tier lights per vertex, and a 10 m triangle would score
    // its interpolation, not the shadow.
    content::add_grid(floor, {-10, 0, 10}, {20, 0, 0}, {0, 0, -20}, 40, 40, {0, 0}, {1, 0}, {0, 1});
    Object f;
    f.name = "floor";
    f.mesh = builder.add_mesh("<floor>", content::to_mesh(floor));
    f.material = material;
    f.cast_shadows = false;
    builder.add_object(f);
    add_casters(builder, material);
    Light lamp;
    lamp.name = "lamp";
    lamp.shadows = true;
    if (light_type == PlateLight::Directional) {
        // 45 degrees down toward +x: the shadow falls 2 m along +x, beside the stack.
        lamp.type = LightType::Directional;
        lamp.direction = {1.0, -1.0, 0.0};
    } else {
        lamp.position = {-2.0, 5.0, 0.0};
        lamp.radius = 30.0;
    }
    builder.add_light(lamp);
    builder.finish();
    return scene;
}

inline Scene plate_stack(int n, Plates plates, PlateLight light_type = PlateLight::Point) {
    return plate_scene(light_type, [&](SceneBuilder& builder, int material) {
        if (plates == Plates::OneMesh) {
            Object o;
            o.name = "plates";
            o.mesh = builder.add_mesh("<plates>", content::to_mesh(plate_mesh(n)));
            o.material = material;
            builder.add_object(o);
            return;
        }
        const int box = builder.add_mesh("<plate>", content::to_mesh(content::cube(1)));
        for (int k = 0; k < n; ++k) {
            Object o;
            o.name = "plate " + std::to_string(k);
            o.mesh = box;
            o.material = material;
            o.position = {0.0, kPlateBase + k * kPlateSpacing, 0.0};
            o.scale = {2.0 * kPlateHalf, kPlateThickness, 2.0 * kPlateHalf};
            builder.add_object(o);
        }
    });
}

// One connected sheet folded `pleats` times where the plates are, 1 mm apart: a ray
// from the light through the core crosses every pleat, and no shell can be split off.
inline Scene pleated_sheet(int pleats) {
    return plate_scene(PlateLight::Point, [&](SceneBuilder& builder, int material) {
        content::PolyMesh sheet;
        for (int k = 0; k <= pleats; ++k) {
            const double x = (k % 2) ? kPlateHalf : -kPlateHalf;
            const double y = kPlateBase + k * kPlateSpacing;
            sheet.vertex({x, y, -kPlateHalf}, {0, 0}, {0, 1, 0});
            sheet.vertex({x, y, kPlateHalf}, {0, 1}, {0, 1, 0});
        }
        for (int k = 0; k < pleats; ++k)
            sheet.polygon({2 * k, 2 * k + 1, 2 * k + 3, 2 * k + 2});
        Object o;
        o.name = "pleats";
        o.mesh = builder.add_mesh("<pleats>", content::to_mesh(sheet));
        o.material = material;
        builder.add_object(o);
    });
}

} // namespace lanterne::test
