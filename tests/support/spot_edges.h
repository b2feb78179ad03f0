// The pixels a small move of a spot shifts across its pyramid's edge: where the floor
// (the plane y = 0) seen through a pixel's center lies inside one scene's first light's
// pyramid and outside the other's. Its edge is hard (no light outside it), so those
// pixels change from lit to dark with the move; a point light gives none.
#pragma once

#include "geometry/camera.h"
#include "scene/state.h"

#include <cstddef>
#include <vector>

namespace lanterne::test {

inline std::vector<bool> spot_edge_moved(const Scene& a, const Scene& b, int width, int height) {
    std::vector<bool> moved(std::size_t(width) * height, false);
    const LightState la = light_at(a.lights.at(0), 0.0), lb = light_at(b.lights.at(0), 0.0);
    if (la.type != LightType::Spot)
        return moved;
    auto inside = [](const LightState& spot, const glm::dvec3& p) {
        glm::dvec2 uv;
        double depth = 0.0;
        return spot_project(spot, p, &uv, &depth) && uv.x >= 0.0 && uv.x <= 1.0 && uv.y >= 0.0 &&
               uv.y <= 1.0;
    };
    const PixelRays rays(camera_at(a.camera, 0.0), width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const CameraRay ray = rays.through(x, y);
            if (!(ray.direction.y < 0.0))
                continue;
            const glm::dvec3 p = ray.origin + ray.direction * (-ray.origin.y / ray.direction.y);
            moved[std::size_t(y) * width + x] = inside(la, p) != inside(lb, p);
        }
    return moved;
}

} // namespace lanterne::test
