// The winding number of a shadow volume around a point, as the stencil counts it: the
// sum of its triangles' solid angles over 4 pi (Van Oosterom and Strackee), with the
// w = 0 vertices where the vertex program sends them, at infinity away from `light`.
// A triangle with one or two such vertices is extruded to a billion along their
// directions, which changes its solid angle by about a billionth of the point's distance; one with
// three is a triangle at infinity, seen from any point as the cone of its three directions: no area
// when they lie in one plane (a triangle whose plane holds the light), where a finite extrusion
// would make it a huge flat triangle around the point. A vertex at the light, whose direction is
// zero, has no place at all: callers count those apart.
#pragma once

#include <glm/glm.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

namespace lanterne::test {

// Signed solid angle of the triangle a, b, c seen from the origin.
inline double solid_angle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double numerator = glm::dot(a, glm::cross(b, c));
    const double denominator =
        la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
    return 2.0 * std::atan2(numerator, denominator);
}

// `vertices` three per triangle, as append_shadow_volume writes them (for a point light
// at `light`, in the same space as `p`).
inline double volume_winding(const std::vector<glm::vec4>& vertices, const glm::dvec3& light,
                             const glm::dvec3& p) {
    constexpr double kExtrusion = 1e9; // from the light, along each direction
    double total = 0.0;
    for (std::size_t t = 0; t + 2 < vertices.size(); t += 3) {
        glm::dvec3 q[3], d[3];
        int far = 0;
        for (int k = 0; k < 3; ++k) {
            const glm::vec4& v = vertices[t + std::size_t(k)];
            d[k] = glm::dvec3(glm::vec3(v)) - light;
            far += v.w == 0.0f;
            q[k] = (v.w == 0.0f ? light + glm::normalize(d[k]) * kExtrusion
                                : glm::dvec3(glm::vec3(v))) -
                   p;
        }
        if (far == 3) {
            const double volume = glm::dot(d[0], glm::cross(d[1], d[2]));
            if (std::abs(volume) <=
                1e-12 * glm::length(d[0]) * glm::length(d[1]) * glm::length(d[2]))
                continue; // three directions in a plane: no area at infinity
            total += solid_angle(d[0], d[1], d[2]);
        } else {
            total += solid_angle(q[0], q[1], q[2]);
        }
    }
    return total / (4.0 * 3.14159265358979323846);
}

} // namespace lanterne::test
