// The world-space state of the scene's moving parts at a scene time: pure
// functions of the loaded description and the time, so any frame can be
// evaluated on its own (the renderer, the reference and the checks share them).
#pragma once

#include "geometry/camera.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <vector>

namespace lanterne {

struct LightState {
    LightType type = LightType::Point;
    glm::dvec3 position{0.0};
    glm::dvec3 color{1.0};
    double intensity = 1.0;
    double radius = 1.0;
    // Spots and directional lights: the unit direction the light travels (a spot's
    // axis, toward its target). Zero for point lights.
    glm::dvec3 direction{0.0};
    // Spot: the pyramid's half-angle tangents, vertical and horizontal (aspect times
    // the vertical), and the projected image (Scene::textures index, -1 white).
    double tan_half_y = 0.0, tan_half_x = 0.0;
    int texture = -1;
};
// A spot's projection: light-space coordinates where x and y are the image's
// [-1, 1] across the pyramid (divided by depth) and z is the depth along the axis.
// `up` for the image is world +Y, or -Z when the axis is within ~5.7 degrees of Y.
glm::dmat4 spot_view(const LightState& spot);
// Where a spot's pyramid sends a world point: (u, v) in [0, 1]^2 inside the
// pyramid (u grows along the image's right, v along its up), and the depth along
// the axis; false behind the light.
bool spot_project(const LightState& spot, const glm::dvec3& p, glm::dvec2* uv, double* depth);
// The light as a homogeneous point, what its shadows are cast from: (position, 1), or
// for a directional light (direction toward it, 0), the point at infinity.
glm::dvec4 homogeneous_position(const LightState& light);
// Where the light's shadows are cast from (issue 19): homogeneous_position, except that a
// point light or spot on the surface of a caster (an object that casts shadows) is moved
// off it, as move_light_off_surface (geometry/contact.h) moves it in the caster's object
// space, so that its shadow is the limit of the shadows of lights approaching it from
// outside. Each caster in turn, from the position the earlier ones left. `models` holds
// each object's model matrix (object_transform). Both the front end's volumes and the
// reference's shadow rays start here; lighting stays at the light's position. A light
// outside every caster's box costs a box test per caster.
glm::dvec4 shadow_position(const Scene& scene, const std::vector<glm::dmat4>& models,
                           const LightState& light);
LightState light_at(const Light& light, double time);
// The camera at `time`: its motion, and its clip planes (fit_depth_range).
CameraState camera_at(const Camera& camera, double time);
// The clip planes of `state` (a camera_at result, or the player's fly camera moved
// from one): those `camera` gives, and for each it does not give, one from
// camera.bounds seen from state's position and view direction. Where the defaults
// (camera_default_near, _far: 0.05 and 100) hold the whole box they are kept, as
// before; elsewhere (a model 560 across seen from 800, a 1 mm part seen from 1 cm)
// the planes are fitted to it: far 1.1 times the depth of its farthest corner, near
// half that of its nearest, far / near at most fitted_depth_ratio (a camera inside a
// box larger than the defaults hold gets near = far / fitted_depth_ratio, never 0).
// No bounds (a scene built in code) or a box wholly behind the eye: the defaults. One
// plane given: the other as above, but near at most half a given far and far at
// least twice a given near.
constexpr double fitted_far_margin = 1.1; // room for rounding, not for flying back
// Below reversed_depth_min_ratio (frontend/plan.h, 16384): a fitted range never needs
// reversed depth, and 24 bits keep 1/1600 of the distance at the far plane.
constexpr double fitted_depth_ratio = 10000.0;
void fit_depth_range(const Camera& camera, CameraState& state);
// The object's model matrix: translate * rotate(Z) * rotate(Y) * rotate(X) * scale.
glm::dmat4 object_transform(const Object& object);

} // namespace lanterne
