// The view a scene without "camera" gets, so that a model in any unit (a chair 7.5
// tall, a box 560 wide) shows whole on the first try: the scene's world bounds, a
// camera chosen from a box (pure math), and what phase 2 makes of them for a scene
// that names no camera or no light.
#pragma once

#include "scene/scene.h"
#include "scene/state.h"

#include <cmath>
#include <string>
#include <vector>

namespace lanterne {

// The view comes from the front-right and above: the direction from the target to
// the eye is turned `framing_azimuth_deg` from +Z toward +X, then raised
// `framing_elevation_deg` above the horizontal plane.
constexpr double framing_azimuth_deg = 35.0;
constexpr double framing_elevation_deg = 25.0;
// The camera has a vertical field of view only; the aspect is the window's, known
// at render time. The box is fitted in a square view, so every window at least as
// wide as it is tall (640x480, 1280x720) shows all of it; a portrait one may cut
// the sides.
constexpr double framing_aspect = 1.0;
// The fitted box fills at most 1/framing_margin of the view's half-extent.
constexpr double framing_margin = 1.1;

// Unit vector from the target to the eye.
glm::dvec3 framing_direction();
// The direction a scene is framed from: framing_direction(), unless the scene is
// one-sided (a floor, a sign, a lone polygon whose culled back that view would see):
// its faces' area-weighted normals do not cancel out, their sum being longer than
// framing_one_sided of their total length. Then, of the sixteen views that turn the
// preferred one by quarter turns about +Y and raise it 25 or 65 degrees above or
// below the horizon, the one that faces the sum most squarely, unless the preferred
// view faces it at least framing_keep as well. A closed model keeps the preferred view.
constexpr double framing_one_sided = 0.25;
constexpr double framing_keep = 0.8;
glm::dvec3 framing_direction(const Scene& scene);

// A camera (up +Y, the given vertical field of view) looking at the center of the
// box [min, max] from framing_direction(), as close as it can be with each of the
// box's eight corners inside the view at framing_aspect; near is half the depth of
// the nearest corner (precision where it matters, room to fly in) and far twice
// that of the farthest (room to fly back). A flat box or a point is framed too: a
// point as a box of a thousandth of its distance from the origin (1 when at it).
// False, and `camera` unchanged, when the box is empty (min above max) or not finite.
// `to_eye` (unit) replaces framing_direction() when given.
bool frame_box(const glm::dvec3& min, const glm::dvec3& max, double fov_y_deg, CameraState* camera,
               const glm::dvec3& to_eye = framing_direction());

// An axis-aligned box in world space; empty until something grows it.
struct WorldBox {
    glm::dvec3 min{HUGE_VAL}, max{-HUGE_VAL};

    bool empty() const { return !(min.x <= max.x && min.y <= max.y && min.z <= max.z); }
    void grow(const WorldBox& other) {
        min = glm::min(min, other.min);
        max = glm::max(max, other.max);
    }
};

// The box of the triangles `mesh` draws (its submeshes' index ranges) placed by
// `model`: empty when it draws none. The one computation of world bounds: the
// front end's culling boxes and the framing below both take theirs from it.
WorldBox world_box(const Mesh& mesh, const glm::dmat4& model);

// Each object's box (its triangles' corners through object_transform: objects do not
// move) and their union. An object with no triangles, or whose mesh failed to load,
// has an empty box.
struct SceneBounds {
    WorldBox scene;
    std::vector<WorldBox> objects; // parallel to Scene::objects
};
SceneBounds world_bounds(const Scene& scene);

// The last step of phase 2. A scene without "camera" (camera_given false) gets the
// camera frame_box chooses for its bounds, keeping the default one when there is
// nothing to draw; a scene without lights but with something to draw gets a light
// named "default" at the camera, moving with it (default_light true), white,
// intensity 1, reaching twice as far as the farthest corner of the bounds is from
// anywhere the camera goes. Each is a warning under /camera or /lights; the camera's
// warning holds camera_json of what it chose, to paste into the scene.
void apply_default_view(Scene& scene, bool camera_given, Diagnostics& diag);

// The camera as one line of JSON that the scene's "camera" and a capture script
// frame's "camera" both read back exactly: position, target, up, fov_y_deg, near
// and far, every number in the shortest form that round-trips.
std::string camera_json(const CameraState& camera);

} // namespace lanterne
