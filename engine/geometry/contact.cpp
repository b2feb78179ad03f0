#include "geometry/contact.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace lanterne {

namespace {

// A triangle the light touches: its unit normal (its counter-clockwise winding's) and
// the light's signed distance from its plane.
struct Touch {
    glm::dvec3 normal;
    double distance = 0.0;
};

// The point of triangle abc nearest p (Ericson, "Real-Time Collision Detection", 5.1.5).
glm::dvec3 closest_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                               const glm::dvec3& c) {
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0)
        return a;
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3)
        return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
        return a + ab * (d1 / (d1 - d3));
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6)
        return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
        return a + ac * (d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

// The triangles within `tolerance` of `light`. Triangles without area have no side to
// face and none of their own in the volume: they are left out, as the adjacency
// leaves them out once welded.
std::vector<Touch> touching(const Mesh& mesh, const glm::dvec3& light, double tolerance) {
    std::vector<Touch> out;
    const std::size_t n = mesh.vertices.size();
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        const std::uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1],
                            i2 = mesh.indices[3 * t + 2];
        if (i0 >= n || i1 >= n || i2 >= n)
            continue;
        const glm::dvec3 p0(mesh.vertices[i0].position), p1(mesh.vertices[i1].position),
            p2(mesh.vertices[i2].position);
        const glm::dvec3 normal = glm::cross(p1 - p0, p2 - p0);
        const double area2 = glm::dot(normal, normal);
        if (!(area2 > 0.0))
            continue;
        // The plane first, without a square root: most triangles are far from it.
        const double height = glm::dot(normal, light - p0);
        if (!(height * height <= tolerance * tolerance * area2))
            continue;
        const glm::dvec3 gap = light - closest_on_triangle(light, p0, p1, p2);
        if (!(glm::dot(gap, gap) <= tolerance * tolerance))
            continue;
        const double length = std::sqrt(area2);
        const Touch touch{normal / length, height / length};
        // Once per normal: a face split into several triangles counts as one, so that
        // the direction does not depend on how it was split; the nearest plane's
        // distance, for the step.
        auto same = std::find_if(out.begin(), out.end(), [&](const Touch& t) {
            return glm::dot(t.normal, touch.normal) > 1.0 - 1e-12;
        });
        if (same == out.end())
            out.push_back(touch);
        else
            same->distance = std::min(same->distance, touch.distance);
    }
    return out;
}

// The least cosine between `u` and a touched triangle's normal.
double margin(const std::vector<Touch>& touches, const glm::dvec3& u) {
    double least = 1.0;
    for (const Touch& t : touches)
        least = std::min(least, glm::dot(t.normal, u));
    return least;
}

// A unit direction every touched triangle faces, as far as one exists: the normals'
// sum, which serves every vertex of a box and every face and edge, then perceptron
// steps (the worst-served normal added to the sum) while some triangle is seen at a
// grazing angle or from behind (the tip of a thin blade, whose faces' normals nearly
// cancel), keeping the best direction met.
glm::dvec3 facing_direction(const std::vector<Touch>& touches) {
    // A cosine that leaves the step at most 2 / kWanted times the tolerance.
    constexpr double kWanted = 0.05;
    constexpr int kSteps = 100;
    glm::dvec3 sum(0.0);
    for (const Touch& t : touches)
        sum += t.normal;
    // Opposite normals (a face and its reversed copy) cancel: then the first one's side.
    glm::dvec3 direction = glm::length(sum) > 1e-9 ? sum : touches.front().normal;
    glm::dvec3 best = glm::normalize(direction);
    double best_margin = margin(touches, best);
    for (int step = 0; step < kSteps && best_margin < kWanted; ++step) {
        const glm::dvec3 u = glm::normalize(direction);
        const Touch* worst = &touches.front();
        for (const Touch& t : touches)
            if (glm::dot(t.normal, u) < glm::dot(worst->normal, u))
                worst = &t;
        direction += worst->normal;
        if (!(glm::length(direction) > 1e-9))
            break;
        const glm::dvec3 candidate = glm::normalize(direction);
        const double m = margin(touches, candidate);
        if (m > best_margin) {
            best = candidate;
            best_margin = m;
        }
    }
    return best;
}

} // namespace

double mesh_scale(const Mesh& mesh) {
    const glm::dvec3 lo(mesh.bounds_min), hi(mesh.bounds_max);
    const glm::dvec3 corner = glm::max(glm::abs(lo), glm::abs(hi));
    return std::max({glm::length(hi - lo), corner.x, corner.y, corner.z});
}

bool move_light_off_surface(const Mesh& mesh, glm::dvec3& light) {
    const double scale = mesh_scale(mesh);
    const double tolerance = kLightContactTolerance * scale;
    const glm::dvec3 lo = glm::dvec3(mesh.bounds_min) - tolerance;
    const glm::dvec3 hi = glm::dvec3(mesh.bounds_max) + tolerance;
    if (!(light.x >= lo.x && light.y >= lo.y && light.z >= lo.z && light.x <= hi.x &&
          light.y <= hi.y && light.z <= hi.z))
        return false;
    bool moved = false;
    // A move can bring the light near another triangle (a part thinner than the step):
    // then again from there, a few times at most.
    for (int round = 0; round < 4; ++round) {
        const std::vector<Touch> touches = touching(mesh, light, tolerance);
        if (touches.empty())
            break;
        const glm::dvec3 u = facing_direction(touches);
        // Far enough that each touched triangle faces the light by twice the tolerance,
        // and no farther than a thousandth of the scale, whatever the angle.
        double step = kLightContactStep * scale;
        for (const Touch& t : touches) {
            const double c = glm::dot(t.normal, u);
            if (c > 0.0)
                step = std::max(step, (2.0 * tolerance - t.distance) / c);
        }
        light += u * std::min(step, 1e-3 * scale);
        moved = true;
    }
    return moved;
}

} // namespace lanterne
