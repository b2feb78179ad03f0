#include "reference/bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lanterne::reference {

namespace {

constexpr int kBins = 32;
constexpr std::uint32_t kMaxLeaf = 8;
constexpr int kMaxDepth = 60;          // keeps the traversal stack bounded (see intersect)
constexpr double kTraversalCost = 1.0; // relative to one triangle test

struct Box {
    glm::dvec3 lo{std::numeric_limits<double>::infinity()};
    glm::dvec3 hi{-std::numeric_limits<double>::infinity()};
    void grow(const glm::dvec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void grow(const Box& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    bool empty() const { return !(lo.x <= hi.x); }
    double area() const {
        if (empty())
            return 0.0;
        glm::dvec3 d = hi - lo;
        return 2.0 * (d.x * d.y + d.y * d.z + d.z * d.x);
    }
};

// Relative widening of a box's exit distance that covers the rounding of the
// slab test (Pharr et al., "Physically Based Rendering", 2 * gamma(3)).
constexpr double kEps = std::numeric_limits<double>::epsilon() * 0.5;
constexpr double kSlabWiden = 1.0 + 2.0 * (3.0 * kEps) / (1.0 - 3.0 * kEps);

struct RayBoxData {
    glm::dvec3 origin, inv;
};

RayBoxData box_data(const Ray& ray) {
    RayBoxData d;
    d.origin = ray.origin;
    for (int a = 0; a < 3; ++a) {
        double c = ray.direction[a];
        // A zero component would give 0 * inf = NaN on a slab through the
        // origin; a tiny stand-in keeps the test finite and conservative.
        if (c == 0.0)
            c = 1e-300;
        d.inv[a] = 1.0 / c;
    }
    return d;
}

// Entry distance of the ray into the node's box within [t_min, t_max], or
// infinity when it misses.
double box_entry(const Bvh::Node& n, const RayBoxData& r, double t_min, double t_max) {
    double t0 = t_min, t1 = t_max;
    for (int a = 0; a < 3; ++a) {
        double near = (n.lo[a] - r.origin[a]) * r.inv[a];
        double far = (n.hi[a] - r.origin[a]) * r.inv[a];
        if (near > far)
            std::swap(near, far);
        far *= kSlabWiden;
        t0 = near > t0 ? near : t0;
        t1 = far < t1 ? far : t1;
        if (t0 > t1)
            return std::numeric_limits<double>::infinity();
    }
    return t0;
}

} // namespace

namespace {

// Möller-Trumbore. `facing` +1 hits the counter-clockwise fronts only, -1 the
// clockwise ones, 0 either (its sign then taken from the determinant).
bool moller_trumbore(const BvhTriangle& tri, const Ray& ray, double t_min, double t_max,
                     double facing, RayHit* hit) {
    const glm::dvec3 e1 = tri.p1 - tri.p0;
    const glm::dvec3 e2 = tri.p2 - tri.p0;
    const glm::dvec3 pv = glm::cross(ray.direction, e2);
    // det = -dot(dir, cross(e1, e2)): positive exactly for front faces (negative
    // for a mirrored triangle's fronts; `facing` turns those positive). Flipping
    // the signs of det, u, v and t together keeps the tests below, with no
    // division before the bounds.
    const double raw = glm::dot(e1, pv);
    if (facing == 0.0)
        facing = raw < 0.0 ? -1.0 : 1.0;
    const double det = facing * raw;
    if (!(det > 0.0))
        return false; // back-facing, edge-on or degenerate
    const glm::dvec3 tv = ray.origin - tri.p0;
    const double u = facing * glm::dot(tv, pv);
    if (u < 0.0 || u > det)
        return false;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double v = facing * glm::dot(ray.direction, qv);
    if (v < 0.0 || u + v > det)
        return false;
    const double exact = facing * glm::dot(e2, qv) / det;
    const double t = tri.toward_eye ? exact * (1.0 - kTowardEyeLead) : exact;
    if (!(t >= t_min && t <= t_max))
        return false;
    if (hit) {
        hit->t = t;
        hit->u = u / det;
        hit->v = v / det;
        hit->id = tri.id;
    }
    return true;
}

} // namespace

bool intersect_triangle(const BvhTriangle& tri, const Ray& ray, double t_min, double t_max,
                        RayHit* hit) {
    return moller_trumbore(tri, ray, t_min, t_max, tri.mirrored ? -1.0 : 1.0, hit);
}

bool intersect_triangle_two_sided(const BvhTriangle& tri, const Ray& ray, double t_min,
                                  double t_max) {
    return moller_trumbore(tri, ray, t_min, t_max, 0.0, nullptr);
}

namespace {

// Each triangle's box and centroid, by the triangle's index.
struct TriangleBoxes {
    std::vector<Box> boxes;
    std::vector<glm::dvec3> centroids;
};

TriangleBoxes triangle_boxes(const std::vector<BvhTriangle>& triangles) {
    TriangleBoxes out;
    out.boxes.resize(triangles.size());
    out.centroids.resize(triangles.size());
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        const BvhTriangle& t = triangles[i];
        out.boxes[i].grow(t.p0);
        out.boxes[i].grow(t.p1);
        out.boxes[i].grow(t.p2);
        out.centroids[i] = (out.boxes[i].lo + out.boxes[i].hi) * 0.5;
    }
    return out;
}

// The SAH bin along `axis` of a centroid within `cbounds` (the centroids' box).
int centroid_bin(const glm::dvec3& centroid, const Box& cbounds, int axis) {
    const glm::dvec3 extent = cbounds.hi - cbounds.lo;
    double f = (centroid[axis] - cbounds.lo[axis]) / extent[axis];
    int b = static_cast<int>(f * kBins);
    return std::clamp(b, 0, kBins - 1);
}

// The cheapest binned SAH split: bins [0, split) of `axis` left, the rest
// right; axis -1 when no axis has extent.
struct SahSplit {
    double cost = std::numeric_limits<double>::infinity();
    int axis = -1, split = -1;
};

struct Bin {
    Box box;
    std::uint32_t count = 0;
};

// The best split of the triangles in `bins` along `axis`, if cheaper than `best`.
void best_split_on_axis(const Bin (&bins)[kBins], int axis, SahSplit* best) {
    double right_area[kBins];
    std::uint32_t right_count[kBins];
    Box acc;
    std::uint32_t acc_count = 0;
    for (int b = kBins - 1; b > 0; --b) {
        acc.grow(bins[b].box);
        acc_count += bins[b].count;
        right_area[b] = acc.area();
        right_count[b] = acc_count;
    }
    acc = Box{};
    acc_count = 0;
    for (int s = 1; s < kBins; ++s) {
        acc.grow(bins[s - 1].box);
        acc_count += bins[s - 1].count;
        if (acc_count == 0 || right_count[s] == 0)
            continue;
        double cost = acc.area() * acc_count + right_area[s] * right_count[s];
        if (cost < best->cost) {
            best->cost = cost;
            best->axis = axis;
            best->split = s;
        }
    }
}

// Binned SAH over the centroids of order[begin, end), on every axis with extent.
SahSplit best_sah_split(const TriangleBoxes& tris, const std::vector<std::uint32_t>& order,
                        std::uint32_t begin, std::uint32_t end, const Box& cbounds) {
    const glm::dvec3 extent = cbounds.hi - cbounds.lo;
    SahSplit best;
    for (int a = 0; a < 3; ++a) {
        if (!(extent[a] > 0.0))
            continue;
        Bin bins[kBins];
        for (std::uint32_t i = begin; i < end; ++i) {
            std::uint32_t tri = order[i];
            Bin& b = bins[centroid_bin(tris.centroids[tri], cbounds, a)];
            b.box.grow(tris.boxes[tri]);
            b.count += 1;
        }
        best_split_on_axis(bins, a, &best);
    }
    return best;
}

struct BuildTask {
    std::uint32_t node, begin, end;
    int depth;
};

// Where order[task.begin, task.end) splits into two children, or task.end for a
// leaf. `bounds` is the triangles' box.
std::uint32_t split_point(const TriangleBoxes& tris, std::vector<std::uint32_t>& order,
                          const BuildTask& task, const Box& bounds, const Box& cbounds) {
    const std::uint32_t count = task.end - task.begin;
    if (count <= 2 || task.depth >= kMaxDepth)
        return task.end;
    const SahSplit best = best_sah_split(tris, order, task.begin, task.end, cbounds);
    if (best.axis < 0) {
        // Every centroid in one point: no spatial split helps.
        return count <= kMaxLeaf ? task.end : task.begin + count / 2;
    }
    double area = bounds.area();
    double split_cost = kTraversalCost * area + best.cost;
    double leaf_cost = double(count) * area;
    if (count <= kMaxLeaf && leaf_cost <= split_cost)
        return task.end;
    auto it = std::partition(
        order.begin() + task.begin, order.begin() + task.end, [&](std::uint32_t tri) {
            return centroid_bin(tris.centroids[tri], cbounds, best.axis) < best.split;
        });
    return static_cast<std::uint32_t>(it - order.begin());
}

} // namespace

void Bvh::build(std::vector<BvhTriangle> triangles) {
    nodes_.clear();
    triangles_.clear();
    depth_ = 0;
    const std::size_t n = triangles.size();
    if (n == 0)
        return;

    const TriangleBoxes tris = triangle_boxes(triangles);
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i)
        order[i] = static_cast<std::uint32_t>(i);

    nodes_.reserve(2 * n);
    std::vector<BuildTask> tasks;
    nodes_.push_back({});
    tasks.push_back({0, 0, static_cast<std::uint32_t>(n), 0});
    while (!tasks.empty()) {
        BuildTask task = tasks.back();
        tasks.pop_back();
        depth_ = std::max(depth_, task.depth);
        Box bounds, cbounds;
        for (std::uint32_t i = task.begin; i < task.end; ++i) {
            bounds.grow(tris.boxes[order[i]]);
            cbounds.grow(tris.centroids[order[i]]);
        }
        Node& node = nodes_[task.node];
        for (int a = 0; a < 3; ++a) {
            node.lo[a] = bounds.lo[a];
            node.hi[a] = bounds.hi[a];
        }
        const std::uint32_t mid = split_point(tris, order, task, bounds, cbounds);
        if (mid == task.end) {
            node.first = task.begin;
            node.count = task.end - task.begin;
            continue;
        }
        std::uint32_t first = static_cast<std::uint32_t>(nodes_.size());
        node.first = first;
        node.count = 0;
        nodes_.push_back({});
        nodes_.push_back({});
        tasks.push_back({first + 1, mid, task.end, task.depth + 1});
        tasks.push_back({first, task.begin, mid, task.depth + 1});
    }

    triangles_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        triangles_[i] = triangles[order[i]];
}

RayHit Bvh::intersect(const Ray& ray, double t_min, double t_max) const {
    RayHit best;
    best.t = t_max;
    if (nodes_.empty())
        return best;
    const RayBoxData r = box_data(ray);
    // Each level leaves at most one sibling pending: depth + 2 entries suffice.
    std::uint32_t stack[kMaxDepth + 4];
    int top = 0;
    if (box_entry(nodes_[0], r, t_min, t_max) == std::numeric_limits<double>::infinity())
        return best;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
                RayHit h;
                if (intersect_triangle(triangles_[i], ray, t_min, best.t, &h) &&
                    (!best.hit() || closer(h, best)))
                    best = h;
            }
            continue;
        }
        // A box holds its triangles' exact distances, which a decal's lead puts
        // nearer than they are: a box behind the best hit by less than the lead
        // may still hold a decal that wins.
        const double reach = best.t / (1.0 - kTowardEyeLead);
        double a = box_entry(nodes_[node.first], r, t_min, reach);
        double b = box_entry(nodes_[node.first + 1], r, t_min, reach);
        const double inf = std::numeric_limits<double>::infinity();
        // Nearer child on top of the stack.
        if (a <= b) {
            if (b != inf)
                stack[top++] = node.first + 1;
            if (a != inf)
                stack[top++] = node.first;
        } else {
            if (a != inf)
                stack[top++] = node.first;
            if (b != inf)
                stack[top++] = node.first + 1;
        }
    }
    return best;
}

bool Bvh::occluded(const Ray& ray, double t_min, double t_max) const {
    if (nodes_.empty())
        return false;
    const RayBoxData r = box_data(ray);
    const double inf = std::numeric_limits<double>::infinity();
    std::uint32_t stack[kMaxDepth + 4];
    int top = 0;
    if (box_entry(nodes_[0], r, t_min, t_max) == inf)
        return false;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
                if (intersect_triangle_two_sided(triangles_[i], ray, t_min, t_max))
                    return true;
            continue;
        }
        // Any hit ends the search: no ordering of the children is worth its cost.
        for (std::uint32_t c = node.first; c < node.first + 2; ++c)
            if (box_entry(nodes_[c], r, t_min, t_max) != inf)
                stack[top++] = c;
    }
    return false;
}

RayHit Bvh::intersect_brute_force(const Ray& ray, double t_min, double t_max) const {
    RayHit best;
    best.t = t_max;
    for (const BvhTriangle& tri : triangles_) {
        RayHit h;
        if (intersect_triangle(tri, ray, t_min, best.t, &h) && (!best.hit() || closer(h, best)))
            best = h;
    }
    return best;
}

} // namespace lanterne::reference
