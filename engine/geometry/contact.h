// A point light exactly on a caster's surface (issue 19): on a vertex, on an edge or
// inside a face. Its shadow volume cannot be built from there: a triangle whose plane
// holds the light is edge-on to it, neither facing it nor turned away, and seen from a
// point of its own it projects to no triangle at all, so the volume does not close; a
// vertex at the light extrudes to (0, 0, 0, 0). What such a light should cast is the
// limit of the shadows of lights that approach it from outside the solid, and that
// limit is, to well under a pixel, the shadow of a light moved off the surface by a tiny
// amount: the pipeline and the reference both cast their shadows from there (see
// shadow_position in scene/state.h). Lighting itself is still computed from the light's
// own position. Context-free.
#pragma once

#include "geometry/mesh.h"

#include <glm/glm.hpp>

namespace lanterne {

// A light counts as on the surface when it is this close to one of the mesh's
// triangles, relative to mesh_scale: 16 times float's rounding of a coordinate (6e-8),
// so that a light placed on a vertex in world space is still on it after the rounding
// to the mesh's float object space, whichever side that puts it on. A light farther
// inside a closed caster is inside it, and in its shadow everywhere.
constexpr double kLightContactTolerance = 1e-6;
// It is then moved at least this far off the surface, relative to mesh_scale: ten times
// the tolerance, so every triangle it touched faces it by more than the tolerance (and
// float's rounding of the moved light cannot undo that), and small enough that the
// shadow edges the move shifts move by far less than a pixel (1e-5 m on a 1 m box).
constexpr double kLightContactStep = 1e-5;

// The length both are relative to: the largest of the mesh's bounding box diagonal and
// its corners' coordinates (float rounds a coordinate relative to its own size). From
// the mesh's bounds, as compute_bounds leaves them.
double mesh_scale(const Mesh& mesh);

// Moves `light` (a point light's position in the mesh's space) off the mesh's surface
// when it lies within kLightContactTolerance * mesh_scale of a triangle: along a
// direction that every triangle it touches faces (for a closed mesh, out of the solid;
// for a sheet, to the side its winding's normal points to, the side it is seen from),
// far enough that each of them faces it by twice the tolerance and that no triangle is
// within the tolerance of it. Returns whether it moved it. A light outside the mesh's
// bounds, the usual case, costs a box test.
bool move_light_off_surface(const Mesh& mesh, glm::dvec3& light);

} // namespace lanterne
