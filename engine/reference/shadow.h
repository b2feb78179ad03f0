// Shadow-boundary detection for the reference (issue 12): the silhouette edges of
// the shadow casters as one light sees them, in world space, and the question of
// whether a shadow ray passes close to one, where a rasterized stencil shadow may
// put the edge a pixel away from the ray's. Private to the reference.
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lanterne::reference {

struct EdgeSegment {
    glm::dvec3 a, b;
};

// The closest points of segments p0-p1 and q0-q1: the squared distance between
// them, and where they lie (0 at p0 / q0, 1 at p1 / q1). Degenerate segments are
// points.
double closest_points(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                      const glm::dvec3& q1, double* s, double* t);

class SilhouetteEdges {
  public:
    // Builds a bounding volume hierarchy over `edges` (taken over). O(n log n).
    void build(std::vector<EdgeSegment> edges);
    // Whether an edge passes near the shadow ray from `point` to `light`: within
    // `tolerance_at_point * |E - light| / |point - light|` of it, E the edge's point
    // nearest the ray. The tolerance shrinks toward the light as the ray's pencil
    // does, so that it is the same angle seen from the light all along the ray.
    bool near_ray(const glm::dvec3& point, const glm::dvec3& light,
                  double tolerance_at_point) const;
    std::size_t size() const { return edges_.size(); }

  private:
    struct Node {
        glm::dvec3 lo, hi;
        // Leaf: count > 0, edges [first, first + count); inner: children first, first + 1.
        std::uint32_t first = 0, count = 0;
    };
    std::vector<Node> nodes_;
    std::vector<EdgeSegment> edges_;
};

} // namespace lanterne::reference
