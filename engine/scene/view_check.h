// Warnings for a scene that passes every check and still renders black or nearly so:
// an object wholly outside the view at t = 0, a far plane that cuts the scene, a light
// whose radius reaches no object, no light reaching anything in view. Pure math on
// the loaded scene (world bounds, camera_at, light_at), for `check` and every command
// that loads a scene.
#pragma once

#include "base/diagnostics.h"
#include "geometry/camera.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <string>

namespace lanterne {

// The aspect the view is checked at: the default window and capture size, 640x480.
// A wider window shows more at the sides; the warnings say which aspect they assume.
constexpr double view_check_aspect = 4.0 / 3.0;

// Where a box lies relative to a camera's view at t = 0: inside (or partly), or the
// first of these that holds for all of it.
enum class ViewSide { Inside, Behind, Nearer, Beyond, Left, Right, Below, Above };
ViewSide view_side(const CameraState& camera, double aspect, const glm::dvec3& min,
                   const glm::dvec3& max);
// "behind the camera", "left of the view", ... (nullptr for Inside).
const char* view_side_text(ViewSide side);

// The distance from `p` to the box [min, max] (0 inside; infinite for an empty box).
double distance_to_box(const glm::dvec3& p, const glm::dvec3& min, const glm::dvec3& max);
// `value` rounded up to 3 significant digits: the figure a warning suggests.
double round_up_3(double value);

// Each warning above, once, at the scene file's JSON path it is about:
//   /objects/N       object "x" lies wholly behind the camera at t = 0 ...
//   /camera/far      far 100 cuts the scene; far 1450 would hold it
//   /lights/N/radius light "lamp" reaches no object: the nearest, "spider", is 180
//                    away; radius 185 would reach it
//   /lights          no light reaches any visible object: ...
// Returns the object boxes the lights were measured against (a nearest-box search
// each, about log(objects) boxes a light), the work its test of growth counts.
std::size_t warn_of_view(const Scene& scene, Diagnostics& diag);

} // namespace lanterne
