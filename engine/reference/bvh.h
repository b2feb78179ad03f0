// A bounding volume hierarchy over world-space triangles for the reference
// ray caster: binned SAH build, double precision throughout, Möller-Trumbore
// intersection with back faces culled (counter-clockwise fronts, as the GPU
// path's glCullFace(GL_BACK) / glFrontFace(GL_CCW)). Private to the reference.
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lanterne::reference {

struct BvhTriangle {
    glm::dvec3 p0, p1, p2;
    std::int32_t id = -1; // the caller's id, reported by a hit
    // From an object with a mirroring transform: its front is clockwise, as the
    // GPU path's glFrontFace(GL_CW) for such objects.
    bool mirrored = false;
    // A decal's (Material::polygon_offset): its hits count as nearer by
    // kTowardEyeLead of their distance, as the GPU path's polygon offset draws it
    // toward the eye, so it wins over the surface in its plane.
    bool toward_eye = false;
};

constexpr double kTowardEyeLead = 1e-6;

struct Ray {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0, 0.0, -1.0}; // need not be unit length: t scales with it
};

struct RayHit {
    double t = 0.0;
    double u = 0.0, v = 0.0; // barycentrics of p1 and p2; p0's is 1 - u - v
    std::int32_t id = -1;    // -1: no hit
    bool hit() const { return id >= 0; }
};

// Möller-Trumbore in double. Only front faces (dot(cross(p1 - p0, p2 - p0), dir) < 0,
// or > 0 for a mirrored triangle) hit; the edges are inclusive; `t` must lie in
// [t_min, t_max].
bool intersect_triangle(const BvhTriangle& tri, const Ray& ray, double t_min, double t_max,
                        RayHit* hit);
// The same test with both faces hitting (`mirrored` ignored): what blocks a shadow
// ray, since an open mesh casts a shadow whichever side the light is on.
bool intersect_triangle_two_sided(const BvhTriangle& tri, const Ray& ray, double t_min,
                                  double t_max);

// Of two hits, the one a ray keeps: the nearer, and on a tie the higher id (the
// later in scene order, which the GPU path shows and lights: GL_LEQUAL in its
// ambient pass), so the answer never depends on traversal order.
inline bool closer(const RayHit& a, const RayHit& b) {
    return a.t < b.t || (a.t == b.t && a.id > b.id);
}

class Bvh {
  public:
    // Builds over `triangles` (taken over and reordered). O(n log n).
    void build(std::vector<BvhTriangle> triangles);
    // The nearest front-facing hit with t in [t_min, t_max]; id -1 when none.
    RayHit intersect(const Ray& ray, double t_min, double t_max) const;
    // Whether any triangle, front or back face, meets the ray with t in [t_min, t_max]:
    // a shadow ray's question, answered at the first hit found.
    bool occluded(const Ray& ray, double t_min, double t_max) const;
    // The same by testing every triangle: for tests.
    RayHit intersect_brute_force(const Ray& ray, double t_min, double t_max) const;

    std::size_t triangle_count() const { return triangles_.size(); }
    std::size_t node_count() const { return nodes_.size(); }
    int depth() const { return depth_; }

    struct Node {
        double lo[3], hi[3];
        // Leaf: count > 0, triangles [first, first + count). Inner: count == 0,
        // children at `first` and `first + 1`.
        std::uint32_t first = 0, count = 0;
    };

  private:
    std::vector<Node> nodes_;
    std::vector<BvhTriangle> triangles_;
    int depth_ = 0;
};

} // namespace lanterne::reference
