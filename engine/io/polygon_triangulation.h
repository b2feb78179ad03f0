// One polygon face of an OBJ into triangles, in its own winding (io's own: obj.cpp and
// its tests use it; no other module does).
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace lanterne {

using Triangle3 = std::array<std::size_t, 3>;

// A simple polygon's triangles, as indices into `points`, each wound as the polygon
// is: ear clipping in the plane of its Newell normal. A convex quad is split along
// its shorter diagonal (as tinyobj did, so existing models triangulate as before).
// Degenerate or self-intersecting input still yields triangles (a fan of what is
// left), never a hang. The ear test looks only at the reflex corners near the ear (a
// grid over the polygon, none at all when there is no reflex corner), so a convex
// polygon costs time linear in its corners, and so do the usual concave ones. A
// concave polygon of more than 64 corners is clipped in earcut's order (onward from
// each cut), not the order of old: its triangles may differ from before, never its cover.
// `work`, when given, is increased by the corners and grid cells the ear tests
// visited (the tests check how it grows).
std::vector<Triangle3> triangulate_polygon(const std::vector<glm::dvec3>& points,
                                           std::size_t* work = nullptr);

} // namespace lanterne
