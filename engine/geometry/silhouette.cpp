#include "geometry/silhouette.h"

#include <map>
#include <tuple>
#include <unordered_map>
#include <utility>

namespace lanterne {

namespace {

struct PositionKey {
    float x, y, z;
    bool operator<(const PositionKey& o) const {
        return std::tie(x, y, z) < std::tie(o.x, o.y, o.z);
    }
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
    if (a > b)
        std::swap(a, b);
    return (std::uint64_t(a) << 32) | b;
}

} // namespace

EdgeAdjacency build_edge_adjacency(const Mesh& mesh) {
    EdgeAdjacency out;
    // Exact positions: a seam's two vertices are written from the same OBJ `v`.
    std::map<PositionKey, std::uint32_t> index_of;
    out.welded.reserve(mesh.vertices.size());
    for (const Vertex& v : mesh.vertices) {
        const PositionKey key{v.position.x, v.position.y, v.position.z};
        auto [it, added] = index_of.emplace(key, std::uint32_t(out.positions.size()));
        if (added)
            out.positions.push_back(v.position);
        out.welded.push_back(it->second);
    }
    // Per undirected edge, the index in `edges` of the one still waiting for its
    // opposite triangle.
    std::unordered_map<std::uint64_t, std::uint32_t> waiting;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        const std::uint32_t v[3] = {out.welded[mesh.indices[3 * t]],
                                    out.welded[mesh.indices[3 * t + 1]],
                                    out.welded[mesh.indices[3 * t + 2]]};
        if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0])
            continue; // degenerate once welded: it bounds no volume
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = v[k], b = v[(k + 1) % 3];
            const std::uint64_t key = edge_key(a, b);
            auto found = waiting.find(key);
            // The opposite triangle runs the edge the other way (b -> a); one that
            // runs it the same way is wound inconsistently and pairs with nothing.
            if (found != waiting.end() && out.edges[found->second].a == b) {
                out.edges[found->second].right = std::uint32_t(t);
                waiting.erase(found);
                continue;
            }
            EdgeAdjacency::Edge edge;
            edge.a = a;
            edge.b = b;
            edge.left = std::uint32_t(t);
            out.edges.push_back(edge);
            if (found == waiting.end())
                waiting.emplace(key, std::uint32_t(out.edges.size() - 1));
        }
    }
    for (const EdgeAdjacency::Edge& e : out.edges)
        out.open_edges += e.right == EdgeAdjacency::kOpen;
    return out;
}

bool faces_light(const EdgeAdjacency& adjacency, const Mesh& mesh, std::size_t t,
                 const glm::vec4& light) {
    const glm::vec3 p0 = adjacency.positions[adjacency.welded[mesh.indices[3 * t]]];
    const glm::vec3 p1 = adjacency.positions[adjacency.welded[mesh.indices[3 * t + 1]]];
    const glm::vec3 p2 = adjacency.positions[adjacency.welded[mesh.indices[3 * t + 2]]];
    // In double: a light far away makes light - p0 large against the edge vectors.
    const glm::dvec3 n =
        glm::cross(glm::dvec3(p1) - glm::dvec3(p0), glm::dvec3(p2) - glm::dvec3(p0));
    return glm::dot(n, glm::dvec3(light) - glm::dvec3(p0) * double(light.w)) > 0.0;
}

std::vector<char> triangles_facing(const EdgeAdjacency& adjacency, const Mesh& mesh,
                                   const glm::vec4& light) {
    std::vector<char> facing(mesh.triangle_count());
    for (std::size_t t = 0; t < facing.size(); ++t)
        facing[t] = faces_light(adjacency, mesh, t, light);
    return facing;
}

std::vector<SilhouetteEdge> silhouette(const EdgeAdjacency& adjacency, const Mesh& mesh,
                                       const glm::vec4& light) {
    return silhouette(adjacency, triangles_facing(adjacency, mesh, light));
}

std::vector<SilhouetteEdge> silhouette(const EdgeAdjacency& adjacency,
                                       const std::vector<char>& facing) {
    std::vector<SilhouetteEdge> out;
    for (const EdgeAdjacency::Edge& e : adjacency.edges) {
        const bool left = facing[e.left];
        const bool right = e.right != EdgeAdjacency::kOpen && facing[e.right];
        const bool open = e.right == EdgeAdjacency::kOpen;
        if (!open && left == right)
            continue;
        const glm::vec3 a = adjacency.positions[e.a], b = adjacency.positions[e.b];
        // In the winding of the facing side: a -> b is `left`'s, b -> a is `right`'s.
        if (left)
            out.push_back({a, b, open});
        else
            out.push_back({b, a, open});
    }
    return out;
}

} // namespace lanterne
