#include "scene/framing.h"

#include "base/limits.h"
#include "base/text.h"
#include "scene/state.h"

#include <nlohmann/json.hpp>

#include <glm/gtc/constants.hpp>

#include <algorithm>

namespace lanterne {

namespace {

// The farthest the box's corners are from anywhere the camera's motion reaches,
// bounded by the distance to the box's center plus the box's radius.
double farthest_reach(const Camera& camera, const WorldBox& box) {
    const glm::dvec3 center = (box.min + box.max) * 0.5;
    const double radius = glm::length(box.max - box.min) * 0.5;
    double reach = glm::length(camera.position - center);
    if (camera.motion.orbit)
        reach = glm::length(camera.motion.orbit->center - center) + camera.motion.orbit->radius;
    if (camera.motion.path) {
        reach = 0.0;
        for (const PathKey& key : camera.motion.path->keys)
            reach = std::max(reach, glm::length(key.value - center));
    }
    return reach + radius;
}

glm::dvec3 direction(double azimuth_deg, double elevation_deg) {
    const double azimuth = glm::radians(azimuth_deg);
    const double elevation = glm::radians(elevation_deg);
    return {std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
            std::cos(azimuth) * std::cos(elevation)};
}

// The sum of the scene's face normals, each as long as twice its triangle's area and
// pointing to the side the renderer draws, and the sum of their lengths.
struct Facing {
    glm::dvec3 net{0.0};
    double total = 0.0;
};

Facing scene_facing(const Scene& scene) {
    Facing facing;
    for (const Object& object : scene.objects) {
        if (object.mesh < 0 || std::size_t(object.mesh) >= scene.meshes.size())
            continue;
        const Mesh& mesh = scene.meshes[std::size_t(object.mesh)];
        const glm::dmat4 model = object_transform(object);
        // A mirroring transform reverses the winding; the renderer flips the front
        // face to match, and so does this.
        const double side = glm::determinant(glm::dmat3(model)) < 0.0 ? -1.0 : 1.0;
        auto world = [&](std::uint32_t index) {
            return glm::dvec3(model * glm::dvec4(glm::dvec3(mesh.vertices[index].position), 1.0));
        };
        for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
            const glm::dvec3 p0 = world(mesh.indices[i]);
            const glm::dvec3 n =
                side * glm::cross(world(mesh.indices[i + 1]) - p0, world(mesh.indices[i + 2]) - p0);
            const double length = glm::length(n);
            if (!std::isfinite(length))
                continue;
            facing.net += n;
            facing.total += length;
        }
    }
    return facing;
}

} // namespace

glm::dvec3 framing_direction() {
    return direction(framing_azimuth_deg, framing_elevation_deg);
}

glm::dvec3 framing_direction(const Scene& scene) {
    const glm::dvec3 preferred = framing_direction();
    const Facing facing = scene_facing(scene);
    // A closed model faces every way alike: its faces' normals cancel out.
    if (!(glm::length(facing.net) > framing_one_sided * facing.total))
        return preferred;
    glm::dvec3 best = preferred;
    for (double elevation : {framing_elevation_deg, 65.0, -framing_elevation_deg, -65.0})
        for (int quarter = 0; quarter < 4; ++quarter) {
            const glm::dvec3 to_eye = direction(framing_azimuth_deg + 90.0 * quarter, elevation);
            if (glm::dot(facing.net, to_eye) > glm::dot(facing.net, best))
                best = to_eye;
        }
    return glm::dot(facing.net, preferred) >= framing_keep * glm::dot(facing.net, best) ? preferred
                                                                                        : best;
}

bool frame_box(const glm::dvec3& min, const glm::dvec3& max, double fov_y_deg, CameraState* camera,
               const glm::dvec3& to_eye) {
    for (int axis = 0; axis < 3; ++axis)
        if (!std::isfinite(min[axis]) || !std::isfinite(max[axis]) || min[axis] > max[axis])
            return false;
    const glm::dvec3 center = (min + max) * 0.5;
    glm::dvec3 half = (max - min) * 0.5;
    double radius = glm::length(half);
    if (radius == 0.0) {
        // Relative to its place, so a point far out stays distinct from its view.
        const double distance = glm::length(center);
        radius = distance > 0.0 ? distance * 1e-3 : 1.0;
        half = glm::dvec3(radius / std::sqrt(3.0));
    }
    if (!std::isfinite(radius))
        return false;

    const glm::dvec3 forward = -to_eye;
    const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(0.0, 1.0, 0.0)));
    const glm::dvec3 up = glm::cross(right, forward);
    const double tan_y = std::tan(glm::radians(fov_y_deg) * 0.5) / framing_margin;
    const double tan_x = tan_y * framing_aspect;

    // A corner at (a, b, c) from the center along right, up and forward has view
    // depth distance + c, and lies inside the view when |a| <= tan_x * depth and
    // |b| <= tan_y * depth: each corner bounds the distance from below. Depth is
    // linear, so the box's nearest and farthest points are corners too.
    double distance = 0.0, nearest_c = HUGE_VAL, farthest_c = -HUGE_VAL;
    for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec3 offset((corner & 1) ? half.x : -half.x, (corner & 2) ? half.y : -half.y,
                                (corner & 4) ? half.z : -half.z);
        const double a = glm::dot(offset, right), b = glm::dot(offset, up);
        const double c = glm::dot(offset, forward);
        distance = std::max({distance, std::abs(a) / tan_x - c, std::abs(b) / tan_y - c});
        nearest_c = std::min(nearest_c, c);
        farthest_c = std::max(farthest_c, c);
    }
    // A box seen end-on (a segment along the view) fits at any distance: keep its
    // nearest corner a quarter of its size in front of the eye.
    distance = std::max(distance, 0.25 * radius - nearest_c);

    camera->target = center;
    camera->position = center + to_eye * distance;
    camera->up = {0.0, 1.0, 0.0};
    camera->fov_y_deg = fov_y_deg;
    camera->near = 0.5 * (distance + nearest_c);
    camera->far = 2.0 * (distance + farthest_c);
    return true;
}

WorldBox world_box(const Mesh& mesh, const glm::dmat4& model) {
    WorldBox box;
    for (const Submesh& submesh : mesh.submeshes)
        for (std::uint32_t i = 0; i < submesh.index_count; ++i) {
            const glm::vec3& p = mesh.vertices[mesh.indices[submesh.first_index + i]].position;
            const glm::dvec3 world(model * glm::dvec4(glm::dvec3(p), 1.0));
            box.min = glm::min(box.min, world);
            box.max = glm::max(box.max, world);
        }
    return box;
}

SceneBounds world_bounds(const Scene& scene) {
    SceneBounds bounds;
    for (const Object& object : scene.objects) {
        WorldBox box;
        if (object.mesh >= 0 && std::size_t(object.mesh) < scene.meshes.size())
            box = world_box(scene.meshes[std::size_t(object.mesh)], object_transform(object));
        if (!box.empty())
            bounds.scene.grow(box);
        bounds.objects.push_back(box);
    }
    return bounds;
}

void apply_default_view(Scene& scene, bool camera_given, Diagnostics& diag) {
    const WorldBox box = world_bounds(scene).scene;
    // The planes the camera does not give are fitted to them at every frame.
    scene.camera.bounds_min = box.min;
    scene.camera.bounds_max = box.max;
    if (camera_given && !scene.lights.empty())
        return;
    if (box.empty())
        return; // nothing to see: the default camera, and nothing to light
    if (!camera_given) {
        CameraState framed;
        const bool fits =
            frame_box(box.min, box.max, scene.camera.fov_y_deg, &framed, framing_direction(scene));
        // A camera the scene file could not hold (json_reader's coordinate limit) is
        // none to print for pasting, nor one the rest of the pipeline expects.
        const double limit = kMaxCoordinate;
        const bool representable =
            fits && glm::all(glm::lessThanEqual(glm::abs(framed.position), glm::dvec3(limit))) &&
            framed.far <= limit;
        if (fits && !representable)
            diag.warning(scene.file, "/camera",
                         "no camera, and the scene's bounds are too large to frame within the "
                         "coordinate limit of " +
                             format_number(limit) +
                             ": the default camera is used; add a \"camera\"");
        if (representable) {
            scene.camera.position = framed.position;
            scene.camera.target = framed.target;
            scene.camera.up = framed.up;
            scene.camera.near = framed.near;
            scene.camera.far = framed.far;
            diag.warning(scene.file, "/camera",
                         "no camera: the view frames the scene's bounds; to keep it, add "
                         "\"camera\": " +
                             camera_json(camera_at(scene.camera, 0.0)));
        }
    }
    if (scene.lights.empty()) {
        Light light;
        light.name = "default";
        light.position = scene.camera.position;
        light.motion = scene.camera.motion;
        // Attenuation reaches zero at the radius: twice the reach leaves the farthest
        // corner three quarters of the light.
        light.radius =
            std::clamp(2.0 * farthest_reach(scene.camera, box), kMinLength, kMaxCoordinate);
        scene.lights.push_back(light);
        scene.default_light = true;
        diag.warning(scene.file, "/lights",
                     "no lights: a default light at the camera is used (white, intensity 1, "
                     "radius " +
                         format_number(light.radius) + ")");
    }
}

std::string camera_json(const CameraState& camera) {
    auto vector = [](const glm::dvec3& v) {
        return nlohmann::ordered_json::array({v.x, v.y, v.z});
    };
    nlohmann::ordered_json out;
    out["position"] = vector(camera.position);
    out["target"] = vector(camera.target);
    out["up"] = vector(camera.up);
    out["fov_y_deg"] = camera.fov_y_deg;
    out["near"] = camera.near;
    out["far"] = camera.far;
    return out.dump();
}

} // namespace lanterne
