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
    const double t = facing * glm::dot(e2, qv) / det;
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

void Bvh::build(std::vector<BvhTriangle> triangles) {
    nodes_.clear();
    triangles_.clear();
    depth_ = 0;
    const std::size_t n = triangles.size();
    if (n == 0)
        return;

    std::vector<Box> boxes(n);
    std::vector<glm::dvec3> centroids(n);
    for (std::size_t i = 0; i < n; ++i) {
        const BvhTriangle& t = triangles[i];
        boxes[i].grow(t.p0);
        boxes[i].grow(t.p1);
        boxes[i].grow(t.p2);
        centroids[i] = (boxes[i].lo + boxes[i].hi) * 0.5;
    }
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i)
        order[i] = static_cast<std::uint32_t>(i);

    nodes_.reserve(2 * n);
    struct Task {
        std::uint32_t node, begin, end;
        int depth;
    };
    std::vector<Task> tasks;
    nodes_.push_back({});
    tasks.push_back({0, 0, static_cast<std::uint32_t>(n), 0});

    struct Bin {
        Box box;
        std::uint32_t count = 0;
    };
    Bin bins[3][kBins];
    double right_area[kBins];
    std::uint32_t right_count[kBins];

    while (!tasks.empty()) {
        Task task = tasks.back();
        tasks.pop_back();
        depth_ = std::max(depth_, task.depth);
        Box bounds, cbounds;
        for (std::uint32_t i = task.begin; i < task.end; ++i) {
            bounds.grow(boxes[order[i]]);
            cbounds.grow(centroids[order[i]]);
        }
        Node& node = nodes_[task.node];
        for (int a = 0; a < 3; ++a) {
            node.lo[a] = bounds.lo[a];
            node.hi[a] = bounds.hi[a];
        }
        const std::uint32_t count = task.end - task.begin;
        auto make_leaf = [&] {
            nodes_[task.node].first = task.begin;
            nodes_[task.node].count = count;
        };
        if (count <= 2 || task.depth >= kMaxDepth) {
            make_leaf();
            continue;
        }

        // Binned SAH over the centroids, on every axis with extent.
        const glm::dvec3 extent = cbounds.hi - cbounds.lo;
        auto bin_of = [&](std::uint32_t tri, int axis) {
            double f = (centroids[tri][axis] - cbounds.lo[axis]) / extent[axis];
            int b = static_cast<int>(f * kBins);
            return std::clamp(b, 0, kBins - 1);
        };
        double best_cost = std::numeric_limits<double>::infinity();
        int best_axis = -1, best_split = -1;
        for (int a = 0; a < 3; ++a) {
            if (!(extent[a] > 0.0))
                continue;
            for (Bin& b : bins[a])
                b = Bin{};
            for (std::uint32_t i = task.begin; i < task.end; ++i) {
                std::uint32_t tri = order[i];
                Bin& b = bins[a][bin_of(tri, a)];
                b.box.grow(boxes[tri]);
                b.count += 1;
            }
            Box acc;
            std::uint32_t acc_count = 0;
            for (int b = kBins - 1; b > 0; --b) {
                acc.grow(bins[a][b].box);
                acc_count += bins[a][b].count;
                right_area[b] = acc.area();
                right_count[b] = acc_count;
            }
            acc = Box{};
            acc_count = 0;
            // Split s: bins [0, s) left, [s, kBins) right.
            for (int s = 1; s < kBins; ++s) {
                acc.grow(bins[a][s - 1].box);
                acc_count += bins[a][s - 1].count;
                if (acc_count == 0 || right_count[s] == 0)
                    continue;
                double cost = acc.area() * acc_count + right_area[s] * right_count[s];
                if (cost < best_cost) {
                    best_cost = cost;
                    best_axis = a;
                    best_split = s;
                }
            }
        }

        std::uint32_t mid;
        if (best_axis < 0) {
            // Every centroid in one point: no spatial split helps.
            if (count <= kMaxLeaf) {
                make_leaf();
                continue;
            }
            mid = task.begin + count / 2;
        } else {
            double area = bounds.area();
            double split_cost = kTraversalCost * area + best_cost;
            double leaf_cost = double(count) * area;
            if (count <= kMaxLeaf && leaf_cost <= split_cost) {
                make_leaf();
                continue;
            }
            auto it = std::partition(
                order.begin() + task.begin, order.begin() + task.end,
                [&](std::uint32_t tri) { return bin_of(tri, best_axis) < best_split; });
            mid = static_cast<std::uint32_t>(it - order.begin());
        }
        std::uint32_t first = static_cast<std::uint32_t>(nodes_.size());
        nodes_[task.node].first = first;
        nodes_[task.node].count = 0;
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
        double a = box_entry(nodes_[node.first], r, t_min, best.t);
        double b = box_entry(nodes_[node.first + 1], r, t_min, best.t);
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
