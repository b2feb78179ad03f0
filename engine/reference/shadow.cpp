#include "reference/shadow.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lanterne::reference {

namespace {

constexpr std::uint32_t kLeafEdges = 4;
// Median splits halve every node: 2^64 edges would not reach it.
constexpr int kStack = 128;

// Whether the segment origin + t * direction, t in [0, 1], meets the box [lo, hi].
bool segment_meets_box(const glm::dvec3& origin, const glm::dvec3& direction, const glm::dvec3& lo,
                       const glm::dvec3& hi) {
    double t0 = 0.0, t1 = 1.0;
    for (int a = 0; a < 3; ++a) {
        if (direction[a] == 0.0) {
            if (origin[a] < lo[a] || origin[a] > hi[a])
                return false;
            continue;
        }
        const double inv = 1.0 / direction[a];
        double near = (lo[a] - origin[a]) * inv, far = (hi[a] - origin[a]) * inv;
        if (near > far)
            std::swap(near, far);
        t0 = std::max(t0, near);
        t1 = std::min(t1, far);
        if (t0 > t1)
            return false;
    }
    return true;
}

} // namespace

double closest_points(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                      const glm::dvec3& q1, double* s_out, double* t_out) {
    // Ericson, "Real-Time Collision Detection", 5.1.9.
    const glm::dvec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
    double s = 0.0, t = 0.0;
    if (a <= 0.0 && e <= 0.0) {
        // both points
    } else if (a <= 0.0) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = glm::dot(d1, r);
        if (e <= 0.0) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = glm::dot(d1, d2);
            const double denom = a * e - b * b;
            s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0.0) {
                t = 0.0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1.0) {
                t = 1.0;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    *s_out = s;
    *t_out = t;
    const glm::dvec3 gap = (p0 + d1 * s) - (q0 + d2 * t);
    return glm::dot(gap, gap);
}

void SilhouetteEdges::build(std::vector<EdgeSegment> edges) {
    nodes_.clear();
    edges_ = std::move(edges);
    if (edges_.empty())
        return;
    struct Task {
        std::uint32_t node, begin, end;
    };
    std::vector<Task> tasks{{0, 0, static_cast<std::uint32_t>(edges_.size())}};
    nodes_.push_back({});
    auto centroid = [](const EdgeSegment& e, int axis) { return e.a[axis] + e.b[axis]; };
    while (!tasks.empty()) {
        const Task task = tasks.back();
        tasks.pop_back();
        glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
        glm::dvec3 clo = lo, chi = hi;
        for (std::uint32_t i = task.begin; i < task.end; ++i) {
            const EdgeSegment& e = edges_[i];
            lo = glm::min(lo, glm::min(e.a, e.b));
            hi = glm::max(hi, glm::max(e.a, e.b));
            const glm::dvec3 c = e.a + e.b;
            clo = glm::min(clo, c);
            chi = glm::max(chi, c);
        }
        nodes_[task.node].lo = lo;
        nodes_[task.node].hi = hi;
        const std::uint32_t count = task.end - task.begin;
        if (count <= kLeafEdges) {
            nodes_[task.node].first = task.begin;
            nodes_[task.node].count = count;
            continue;
        }
        const glm::dvec3 extent = chi - clo;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                         : extent.y >= extent.z                       ? 1
                                                                      : 2;
        const std::uint32_t mid = task.begin + count / 2;
        std::nth_element(edges_.begin() + task.begin, edges_.begin() + mid,
                         edges_.begin() + task.end,
                         [&](const EdgeSegment& x, const EdgeSegment& y) {
                             return centroid(x, axis) < centroid(y, axis);
                         });
        const std::uint32_t first = static_cast<std::uint32_t>(nodes_.size());
        nodes_[task.node].first = first;
        nodes_[task.node].count = 0;
        nodes_.push_back({});
        nodes_.push_back({});
        tasks.push_back({first, task.begin, mid});
        tasks.push_back({first + 1, mid, task.end});
    }
}

bool SilhouetteEdges::near_ray(const glm::dvec3& point, const glm::dvec3& light,
                               double tolerance_at_point) const {
    if (nodes_.empty())
        return false;
    const double length = glm::length(light - point);
    if (!(length > 0.0))
        return false;
    const glm::dvec3 direction = light - point;
    // The tolerance is largest at the point: a box that far from the ray holds no
    // edge near it.
    const glm::dvec3 pad(tolerance_at_point);
    std::uint32_t stack[kStack];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (!segment_meets_box(point, direction, node.lo - pad, node.hi + pad))
            continue;
        if (node.count == 0) {
            stack[top++] = node.first;
            stack[top++] = node.first + 1;
            continue;
        }
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
            const EdgeSegment& e = edges_[i];
            double s = 0.0, t = 0.0;
            const double d2 = closest_points(point, light, e.a, e.b, &s, &t);
            const glm::dvec3 on_edge = e.a + (e.b - e.a) * t;
            const double tolerance = tolerance_at_point * glm::length(on_edge - light) / length;
            if (d2 <= tolerance * tolerance)
                return true;
        }
    }
    return false;
}

} // namespace lanterne::reference
