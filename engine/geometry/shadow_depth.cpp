#include "geometry/shadow_depth.h"

#include "geometry/volume.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>
#include <utility>

namespace lanterne {

namespace {

constexpr double kTwoPi = 6.283185307179586;
// Relative to the products of lengths a sign is computed from: below this the sign is
// rounding's (double's epsilon is 2.2e-16, and each product sums a few terms), and
// the case is taken the way that can only raise the bound.
constexpr double kRounding = 1e-14;
// Each longitude interval is widened by this much (radians, or relative to the
// caster's extent for a directional light), and by the error of atan2 near the pole:
// ends that rounding could order either way then overlap, which only raises a count.
constexpr double kWiden = 1e-12;

// The volume's caps (as volume.cpp chooses them: a closed mesh's triangles turned
// away from the light, every triangle of a sheet) and sides (silhouette edges, a
// sheet's folds twice), in double.
struct VolumeOutline {
    std::vector<std::array<glm::dvec3, 3>> caps;
    struct Side {
        glm::dvec3 a, b;
        int layers = 1;
    };
    std::vector<Side> sides;
};

VolumeOutline outline_of(const EdgeAdjacency& adjacency, const Mesh& mesh, const glm::vec4& light) {
    VolumeOutline out;
    const bool closed = volume_shape(adjacency) == VolumeShape::Closed;
    const std::vector<char> facing = triangles_facing(adjacency, mesh, light);
    for (std::size_t t = 0; t < facing.size(); ++t) {
        if (closed && facing[t])
            continue;
        std::array<glm::dvec3, 3> p;
        for (int k = 0; k < 3; ++k)
            p[std::size_t(k)] = adjacency.positions[adjacency.welded[mesh.indices[3 * t + k]]];
        if (p[0] == p[1] || p[1] == p[2] || p[2] == p[0])
            continue; // degenerate once welded: no cap
        out.caps.push_back(p);
    }
    for (const SilhouetteEdge& e : silhouette(adjacency, facing))
        out.sides.push_back({glm::dvec3(e.a), glm::dvec3(e.b), !closed && !e.open ? 2 : 1});
    return out;
}

// The most weight over any point of the intervals (closed at both ends).
int most_overlapping(std::vector<std::pair<double, int>>& events) {
    // At the same position, starts before ends: touching intervals overlap.
    std::sort(events.begin(), events.end(), [](const auto& a, const auto& b) {
        return a.first < b.first || (a.first == b.first && a.second > b.second);
    });
    int count = 0, most = 0;
    for (const auto& [position, weight] : events) {
        count += weight;
        most = std::max(most, count);
    }
    return most;
}

void add_interval(std::vector<std::pair<double, int>>& events, double lo, double hi, int weight) {
    events.push_back({lo, weight});
    events.push_back({hi, -weight});
}

struct PolarFrame {
    glm::dvec3 pole, e1, e2;
};

// Poles no mesh aligns with by construction (no axis, no simple ratio), far apart:
// each gives a bound, and the least of them is kept.
constexpr int kPoles = 3;
PolarFrame polar_frame(int k) {
    const glm::dvec3 poles[kPoles] = {{0.2606021, 0.8507346, 0.4565917},
                                      {0.8507346, -0.4565917, 0.2606021},
                                      {-0.4565917, -0.2606021, 0.8507346}};
    PolarFrame f;
    f.pole = glm::normalize(poles[k]);
    f.e1 = glm::normalize(glm::cross(f.pole, glm::dvec3(0.0, 0.0, 1.0)));
    f.e2 = glm::cross(f.pole, f.e1);
    return f;
}

// Whether the ray from `light` along the unit `u` crosses the cap, a graze within
// rounding counting as a crossing. A cap in a plane through the light has a flat prism
// that holds nothing: the ray meets its plane at the light, inside it only when the
// light is on the cap.
bool ray_crosses(const std::array<glm::dvec3, 3>& cap, const glm::dvec3& light,
                 const glm::dvec3& u) {
    const glm::dvec3 n = glm::normalize(glm::cross(cap[1] - cap[0], cap[2] - cap[0]));
    const double scale = std::max(
        {glm::length(cap[0] - light), glm::length(cap[1] - light), glm::length(cap[2] - light)});
    const double h = glm::dot(n, cap[0] - light), s = glm::dot(n, u);
    if (!(std::abs(s) > kRounding))
        return true;        // along the plane
    const double t = h / s; // where the ray meets the plane
    if (t < -kRounding * scale / std::abs(s))
        return false; // behind the light
    const glm::dvec3 q = light + u * std::max(t, 0.0);
    const double tolerance =
        kRounding * (glm::length(light) + std::abs(t) + scale + glm::length(cap[0]));
    for (int k = 0; k < 3; ++k) {
        const glm::dvec3 edge = cap[std::size_t((k + 1) % 3)] - cap[std::size_t(k)];
        // q's distance inside the edge's line, in the cap's plane.
        const double inside =
            glm::dot(n, glm::cross(edge, q - cap[std::size_t(k)])) / glm::length(edge);
        if (inside < -tolerance)
            return false;
    }
    return true;
}

// The bound for a light at a point: see the header.
std::uint32_t point_light_bound(const VolumeOutline& outline, const glm::dvec3& light,
                                const PolarFrame& f) {
    int at_pole = 0, at_antipode = 0;
    for (const auto& cap : outline.caps) {
        at_pole += ray_crosses(cap, light, f.pole);
        at_antipode += ray_crosses(cap, light, -f.pole);
    }
    int everywhere = 0; // arcs that may cross every meridian
    std::vector<std::pair<double, int>> events;
    auto longitude = [&](const glm::dvec3& d) {
        const double phi = std::atan2(glm::dot(d, f.e2), glm::dot(d, f.e1));
        return phi < 0.0 ? phi + kTwoPi : phi;
    };
    // How far off an atan2 of `d` may be: its rounding over its distance from the pole.
    auto longitude_error = [&](const glm::dvec3& d) {
        const double off_pole = glm::length(glm::cross(d, f.pole)) / glm::length(d);
        return kWiden + (off_pole > 0.0 ? kRounding / off_pole : HUGE_VAL);
    };
    for (const VolumeOutline::Side& side : outline.sides) {
        const glm::dvec3 da = side.a - light, db = side.b - light;
        const glm::dvec3 normal = glm::cross(da, db);
        if (normal == glm::dvec3(0.0)) {
            // The light on the edge's line: no arc beyond the edge's ends, else any.
            if (!(glm::dot(da, db) > 0.0))
                everywhere += side.layers;
            continue;
        }
        const double tilt = glm::dot(normal, f.pole);
        if (!(std::abs(tilt) > kRounding * glm::length(da) * glm::length(db))) {
            everywhere += side.layers; // its great circle may pass through a pole
            continue;
        }
        // Longitude runs one way along a great circle that misses the poles: up from
        // a's to b's when the arc turns counter-clockwise about the pole.
        const glm::dvec3& from = tilt > 0.0 ? da : db;
        const glm::dvec3& to = tilt > 0.0 ? db : da;
        double start = longitude(from), end = longitude(to);
        if (end < start)
            end += kTwoPi;
        const double lo = start - longitude_error(from), hi = end + longitude_error(to);
        if (!(hi - lo < kTwoPi)) {
            everywhere += side.layers;
        } else if (lo < 0.0) {
            add_interval(events, lo + kTwoPi, kTwoPi, side.layers);
            add_interval(events, 0.0, hi, side.layers);
        } else if (hi > kTwoPi) {
            add_interval(events, lo, kTwoPi, side.layers);
            add_interval(events, 0.0, hi - kTwoPi, side.layers);
        } else {
            add_interval(events, lo, hi, side.layers);
        }
    }
    const int crossed = most_overlapping(events) + everywhere;
    return std::uint32_t((crossed + at_pole + at_antipode) / 2);
}

// The bound for a directional light shining along -toward: see the header.
std::uint32_t directional_bound(const VolumeOutline& outline, const glm::dvec3& toward, int k) {
    const glm::dvec3 axis = glm::normalize(toward);
    // Lines across the plane normal to the light, along `across`; x measures along
    // the normal to them, in that plane.
    glm::dvec3 across = glm::cross(axis, polar_frame(k).pole);
    if (!(glm::length(across) > 0.1))
        across = glm::cross(axis, polar_frame((k + 1) % kPoles).pole);
    const glm::dvec3 x_axis = glm::normalize(glm::cross(across, axis));
    double extent = 0.0;
    for (const VolumeOutline::Side& side : outline.sides)
        extent = std::max({extent, glm::length(side.a), glm::length(side.b)});
    const double widen = kWiden * extent;
    std::vector<std::pair<double, int>> events;
    for (const VolumeOutline::Side& side : outline.sides) {
        const double xa = glm::dot(side.a, x_axis), xb = glm::dot(side.b, x_axis);
        add_interval(events, std::min(xa, xb) - widen, std::max(xa, xb) + widen, side.layers);
    }
    // Far along every line the count is zero: no cap lies there.
    return std::uint32_t(most_overlapping(events) / 2);
}

} // namespace

std::uint32_t shadow_depth_bound(const EdgeAdjacency& adjacency, const Mesh& mesh,
                                 const glm::vec4& light) {
    const VolumeOutline outline = outline_of(adjacency, mesh, light);
    const std::uint32_t caps = std::uint32_t(outline.caps.size());
    if (caps <= 1)
        return caps; // a ray crosses each cap once at most
    std::uint32_t bound = caps;
    if (light.w != 0.0f) {
        for (int k = 0; k < kPoles && bound > 1; ++k)
            bound = std::min(bound, point_light_bound(outline, glm::dvec3(light) / double(light.w),
                                                      polar_frame(k)));
    } else {
        for (int k = 0; k < kPoles && bound > 1; ++k)
            bound = std::min(bound, directional_bound(outline, glm::dvec3(light), k));
    }
    return bound;
}

namespace {

// The welded corners of triangle `t`.
std::array<glm::dvec3, 3> corners_of(const EdgeAdjacency& adjacency, const Mesh& mesh,
                                     std::size_t t) {
    std::array<glm::dvec3, 3> p;
    for (int k = 0; k < 3; ++k)
        p[std::size_t(k)] = adjacency.positions[adjacency.welded[mesh.indices[3 * t + k]]];
    return p;
}

// Van Oosterom and Strackee: the solid angle of the triangle seen from `c`.
double solid_angle(const std::array<glm::dvec3, 3>& p, const glm::dvec3& c) {
    const glm::dvec3 a = p[0] - c, b = p[1] - c, d = p[2] - c;
    const double la = glm::length(a), lb = glm::length(b), ld = glm::length(d);
    return 2.0 *
           std::atan2(glm::dot(a, glm::cross(b, d)), la * lb * ld + glm::dot(a, b) * ld +
                                                         glm::dot(a, d) * lb + glm::dot(b, d) * la);
}

// Every edge convex: each triangle's opposite corner across the edge on or behind the
// other's plane, within `tolerance`.
bool edges_convex(const EdgeAdjacency& adjacency, const Mesh& mesh, double tolerance) {
    auto opposite = [&](std::uint32_t t, std::uint32_t a, std::uint32_t b) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = adjacency.welded[mesh.indices[3 * t + k]];
            if (v != a && v != b)
                return glm::dvec3(adjacency.positions[v]);
        }
        return glm::dvec3(adjacency.positions[a]);
    };
    for (const EdgeAdjacency::Edge& e : adjacency.edges) {
        for (const auto& [plane, other] :
             {std::pair(e.left, e.right), std::pair(e.right, e.left)}) {
            const std::array<glm::dvec3, 3> p = corners_of(adjacency, mesh, plane);
            const glm::dvec3 n = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
            if (!(glm::dot(n, opposite(other, e.a, e.b) - p[0]) <= tolerance))
                return false;
        }
    }
    return true;
}

} // namespace

bool convex_closed_shell(const EdgeAdjacency& adjacency, const Mesh& mesh) {
    if (adjacency.open_edges != 0 || adjacency.edges.empty() ||
        mesh_shells(adjacency, mesh).count() != 1)
        return false;
    glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL), center(0.0);
    std::size_t corners = 0;
    for (const EdgeAdjacency::Edge& e : adjacency.edges)
        for (std::uint32_t v : {e.a, e.b}) {
            const glm::dvec3 p(adjacency.positions[v]);
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
            center += p; // each corner as often as its edges: a point inside all the same
            ++corners;
        }
    center /= double(corners);
    const double tolerance = 1e-6 * glm::length(hi - lo);
    if (!(tolerance > 0.0) || !edges_convex(adjacency, mesh, tolerance))
        return false;
    double total = 0.0;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        const std::array<glm::dvec3, 3> p = corners_of(adjacency, mesh, t);
        const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        if (p[0] == p[1] || p[1] == p[2] || p[2] == p[0] || glm::length(n) == 0.0)
            continue; // degenerate: no face
        if (!(glm::dot(glm::normalize(n), center - p[0]) < -tolerance))
            return false; // the center is not behind this face
        total += solid_angle(p, center);
    }
    return std::abs(total - 2.0 * kTwoPi) < 1e-6; // 4 pi: once around
}

MeshShells mesh_shells(const EdgeAdjacency& adjacency, const Mesh& mesh) {
    const std::size_t triangles = mesh.triangle_count();
    std::vector<std::uint32_t> parent(triangles);
    std::iota(parent.begin(), parent.end(), 0u);
    auto root = [&](std::uint32_t t) {
        while (parent[t] != t)
            t = parent[t] = parent[parent[t]];
        return t;
    };
    // Used: the triangles the adjacency kept (each is on a side of some edge).
    std::vector<char> used(triangles, 0);
    for (const EdgeAdjacency::Edge& e : adjacency.edges) {
        used[e.left] = 1;
        if (e.right == EdgeAdjacency::kOpen)
            continue;
        used[e.right] = 1;
        const std::uint32_t a = root(e.left), b = root(e.right);
        if (a != b)
            parent[std::max(a, b)] = std::min(a, b);
    }
    // Shells numbered by their first triangle, triangles in mesh order within each.
    std::vector<std::uint32_t> shell_of(triangles, 0), size;
    std::unordered_map<std::uint32_t, std::uint32_t> number;
    for (std::uint32_t t = 0; t < triangles; ++t) {
        if (!used[t])
            continue;
        auto [it, added] = number.emplace(root(t), std::uint32_t(size.size()));
        if (added)
            size.push_back(0);
        shell_of[t] = it->second;
        ++size[it->second];
    }
    MeshShells out;
    out.first.assign(size.size() + 1, 0);
    for (std::size_t s = 0; s < size.size(); ++s)
        out.first[s + 1] = out.first[s] + size[s];
    out.triangles.resize(out.first.back());
    std::vector<std::uint32_t> next(out.first.begin(), out.first.end() - 1);
    for (std::uint32_t t = 0; t < triangles; ++t)
        if (used[t])
            out.triangles[next[shell_of[t]]++] = t;
    return out;
}

Mesh shell_mesh(const Mesh& mesh, const MeshShells& shells, std::size_t shell) {
    Mesh out;
    std::unordered_map<std::uint32_t, std::uint32_t> index_of;
    for (std::uint32_t i = shells.first[shell]; i < shells.first[shell + 1]; ++i) {
        const std::uint32_t t = shells.triangles[i];
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.indices[3 * t + k];
            auto [it, added] = index_of.emplace(v, std::uint32_t(out.vertices.size()));
            if (added) {
                Vertex vertex;
                vertex.position = mesh.vertices[v].position;
                out.vertices.push_back(vertex);
            }
            out.indices.push_back(it->second);
        }
    }
    out.submeshes.push_back({0, std::uint32_t(out.indices.size()), -1});
    if (!out.vertices.empty()) {
        out.bounds_min = out.bounds_max = out.vertices[0].position;
        for (const Vertex& v : out.vertices) {
            out.bounds_min = glm::min(out.bounds_min, v.position);
            out.bounds_max = glm::max(out.bounds_max, v.position);
        }
    }
    return out;
}

} // namespace lanterne
