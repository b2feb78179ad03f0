// Normals, tangent frames and bounds of a Mesh.
//
// compute_tangents splits vertices at mirrored-UV seams, as MikkTSpace does: the
// handedness of a triangle is the sign of its UV determinant, and a vertex used by
// triangles of both signs would average opposite tangents to (nearly) nothing, a
// dark band along the seam. Such a vertex gets a copy (same position, normal, UV)
// that the triangles of negative handedness are rewired to. So the vertex count
// may grow; the index count and order do not change (submesh ranges stay valid),
// nor do the bounds.
//
// Degenerate input never produces NaN:
//  - triangles with an index out of range are ignored (and their indices kept);
//  - zero-area triangles contribute nothing (their weight is their area);
//  - triangles whose UV determinant is (nearly) zero contribute no tangent, and
//    have no handedness, so they never cause a split;
//  - a vertex normal that is zero or not finite is replaced, in compute_tangents, by
//    the area-weighted normal of the triangles around the vertex, else by +Z (and
//    written back, so the frame stays orthonormal with the normal that is drawn);
//    this happens before splitting, so both sides of a seam get the same normal;
//  - a vertex whose accumulated tangent vanishes or is parallel to the normal takes
//    one derived from the accumulated bitangent, else the normal's frame below.
//
// Frames from the normal alone, where the UVs give none (every triangle at a vertex
// without UV area), and for every vertex of a mesh whose UVs are broken as a whole
// (fewer than half its triangles with UV area, as a model whose every `vt` is 0 or
// 0.1): the tangent is one axis of the mesh projected onto the tangent plane, the
// axis the fewest of the mesh's normals are nearly along, handedness +1. That
// field is smooth except near the two poles where the normal is along the axis, so
// neighbouring vertices have nearly the same frame and the tangent-space vectors the
// light pass interpolates stay consistent: a flat normal map, or none, shades like
// the vertex normal. (Before, each such vertex took the axis least aligned with its
// own normal: a frame that jumped by 90 degrees across the mesh, 36 dB against the
// reference on such a model.) Near a pole, any_perpendicular takes over.
#include "geometry/mesh.h"

#include <cmath>
#include <limits>

namespace lanterne {

namespace {

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Unit vector along `v`, or false when `v` is too short or not finite.
bool try_normalize(const glm::vec3& v, glm::vec3& out) {
    if (!finite(v))
        return false;
    float len = glm::length(v);
    if (!(len > 1e-20f) || !std::isfinite(len))
        return false;
    out = v / len;
    return finite(out);
}

bool triangle_ok(const Mesh& mesh, std::size_t t) {
    const std::size_t n = mesh.vertices.size();
    return mesh.indices[3 * t] < n && mesh.indices[3 * t + 1] < n && mesh.indices[3 * t + 2] < n;
}

// A unit vector perpendicular to unit `n`, built from the axis least aligned with it.
glm::vec3 any_perpendicular(const glm::vec3& n) {
    glm::vec3 a = glm::abs(n);
    glm::vec3 axis = (a.x <= a.y && a.x <= a.z) ? glm::vec3(1, 0, 0)
                     : (a.y <= a.z)             ? glm::vec3(0, 1, 0)
                                                : glm::vec3(0, 0, 1);
    glm::vec3 t;
    if (try_normalize(axis - n * glm::dot(n, axis), t))
        return t;
    return glm::vec3(1, 0, 0);
}

// Unnormalized face normals (length = twice the area) accumulated per vertex.
std::vector<glm::vec3> accumulated_face_normals(const Mesh& mesh) {
    std::vector<glm::vec3> acc(mesh.vertices.size(), glm::vec3(0.0f));
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        if (!triangle_ok(mesh, t))
            continue;
        std::uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1],
                      i2 = mesh.indices[3 * t + 2];
        const glm::vec3& p0 = mesh.vertices[i0].position;
        glm::vec3 c = glm::cross(mesh.vertices[i1].position - p0, mesh.vertices[i2].position - p0);
        if (!finite(c))
            continue;
        acc[i0] += c;
        acc[i1] += c;
        acc[i2] += c;
    }
    return acc;
}

// What one triangle says about the tangent frames of its corners.
struct TriangleFrame {
    glm::vec3 tu{0.0f}; // unit dP/du
    glm::vec3 tv{0.0f}; // unit dP/dv
    float area = 0.0f;
    bool negative = false; // UV determinant < 0: left-handed frame
};

// False when triangle `t` contributes nothing: an index out of range, zero area
// or degenerate UVs.
bool triangle_frame(const Mesh& mesh, std::size_t t, TriangleFrame& out) {
    if (!triangle_ok(mesh, t))
        return false;
    const Vertex& v0 = mesh.vertices[mesh.indices[3 * t]];
    const Vertex& v1 = mesh.vertices[mesh.indices[3 * t + 1]];
    const Vertex& v2 = mesh.vertices[mesh.indices[3 * t + 2]];
    const glm::vec3 e1 = v1.position - v0.position;
    const glm::vec3 e2 = v2.position - v0.position;
    const float area = 0.5f * glm::length(glm::cross(e1, e2));
    if (!(area > 0.0f) || !std::isfinite(area))
        return false; // zero-area triangle: no direction to contribute

    // Lengyel: solve [e1 e2] = [dP/du dP/dv] * [[du1 du2] [dv1 dv2]].
    const float du1 = v1.uv.x - v0.uv.x, dv1 = v1.uv.y - v0.uv.y;
    const float du2 = v2.uv.x - v0.uv.x, dv2 = v2.uv.y - v0.uv.y;
    const float det = du1 * dv2 - du2 * dv1;
    const float uv_scale = (std::abs(du1) + std::abs(dv1)) * (std::abs(du2) + std::abs(dv2));
    if (!std::isfinite(det) || !(std::abs(det) > 1e-7f * uv_scale) || !(std::abs(det) > 1e-30f))
        return false; // degenerate UVs: this triangle says nothing about the tangent
    const float r = 1.0f / det;
    if (!try_normalize((e1 * dv2 - e2 * dv1) * r, out.tu) ||
        !try_normalize((e2 * du1 - e1 * du2) * r, out.tv))
        return false;
    out.area = area;
    out.negative = det < 0.0f;
    return true;
}

} // namespace

void generate_normals(Mesh& mesh) {
    std::vector<glm::vec3> acc = accumulated_face_normals(mesh);
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        glm::vec3 n;
        mesh.vertices[i].normal = try_normalize(acc[i], n) ? n : glm::vec3(0.0f, 0.0f, 1.0f);
    }
}

namespace {

// Normals first, from the mesh as it comes, so that a seam vertex and its copy
// share the repaired normal rather than each getting only its own side's.
void repair_normals(Mesh& mesh) {
    std::vector<glm::vec3> face_normals; // computed only when some normal is unusable
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        Vertex& v = mesh.vertices[i];
        glm::vec3 n;
        if (!try_normalize(v.normal, n)) {
            if (face_normals.empty())
                face_normals = accumulated_face_normals(mesh);
            if (!try_normalize(face_normals[i], n))
                n = glm::vec3(0.0f, 0.0f, 1.0f);
        }
        v.normal = n;
    }
}

// Each triangle's UV frame; has_frame false where it has none.
struct TriangleFrames {
    std::vector<TriangleFrame> frames;
    std::vector<bool> has_frame;
};

TriangleFrames triangle_frames(const Mesh& mesh) {
    const std::size_t nt = mesh.triangle_count();
    TriangleFrames out;
    out.frames.resize(nt);
    out.has_frame.assign(nt, false);
    for (std::size_t t = 0; t < nt; ++t)
        out.has_frame[t] = triangle_frame(mesh, t, out.frames[t]);
    return out;
}

// Split the seams: a vertex used by triangles of both UV handedness gets a copy
// for the mirrored ones. The copies go after the existing vertices, so no index in
// use moves; past what a 32-bit index can address, vertices stay shared (averaged).
void split_seams(Mesh& mesh, const TriangleFrames& tf) {
    const std::size_t nv = mesh.vertices.size(), nt = tf.frames.size();
    std::vector<bool> used_positive(nv, false), used_negative(nv, false);
    for (std::size_t t = 0; t < nt; ++t) {
        if (!tf.has_frame[t])
            continue;
        for (int k = 0; k < 3; ++k)
            (tf.frames[t].negative ? used_negative : used_positive)[mesh.indices[3 * t + k]] = true;
    }
    constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> copy_of(nv, kNone);
    for (std::size_t i = 0; i < nv; ++i) {
        if (!used_positive[i] || !used_negative[i] || mesh.vertices.size() >= kNone)
            continue;
        copy_of[i] = static_cast<std::uint32_t>(mesh.vertices.size());
        const Vertex copy = mesh.vertices[i];
        mesh.vertices.push_back(copy);
        if (mesh.has_colors())
            mesh.colors.push_back(mesh.colors[i]);
    }
    for (std::size_t t = 0; t < nt; ++t) {
        if (!tf.has_frame[t] || !tf.frames[t].negative)
            continue;
        for (int k = 0; k < 3; ++k) {
            std::uint32_t& i = mesh.indices[3 * t + k];
            if (copy_of[i] != kNone)
                i = copy_of[i];
        }
    }
}

// The axis the normal frames project: of x, y and z the one the fewest normals are
// nearly along (area-weighted (n.axis)^8: near its poles the frame turns fast, and
// on a torus the axis of revolution would have whole circles of them).
glm::vec3 frame_axis(const Mesh& mesh) {
    glm::dvec3 along(0.0);
    for (const glm::vec3& c : accumulated_face_normals(mesh)) {
        const double len = glm::length(glm::dvec3(c));
        if (!(len > 0.0) || !std::isfinite(len))
            continue;
        const glm::dvec3 n = glm::dvec3(c) / len, n2 = n * n, n4 = n2 * n2;
        along += len * n4 * n4;
    }
    if (along.x <= along.y && along.x <= along.z)
        return glm::vec3(1, 0, 0);
    return along.y <= along.z ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
}

// The frame from the normal alone: `axis` projected onto the tangent plane, or near
// its poles (within 0.06 degrees) any perpendicular; handedness +1.
glm::vec4 normal_frame(const glm::vec3& n, const glm::vec3& axis) {
    glm::vec3 t;
    const glm::vec3 projected = axis - n * glm::dot(n, axis);
    if (glm::length(projected) > 1e-3f && try_normalize(projected, t))
        return glm::vec4(t, 1.0f);
    return glm::vec4(any_perpendicular(n), 1.0f);
}

// The tangent frame of a vertex with normal `n` from its summed tangent and
// bitangent directions: the tangent made perpendicular to n, else one from the
// bitangent, else any perpendicular; w the bitangent's handedness.
glm::vec4 vertex_tangent(const glm::vec3& n, const glm::vec3& tan, const glm::vec3& bit,
                         const glm::vec3& axis) {
    glm::vec3 t;
    const float tlen = glm::length(tan);
    const glm::vec3 t_perp = tan - n * glm::dot(n, tan);
    const glm::vec3 b_perp = bit - n * glm::dot(n, bit);
    if (std::isfinite(tlen) && glm::length(t_perp) > 1e-4f * tlen && try_normalize(t_perp, t))
        return glm::vec4(t, glm::dot(glm::cross(n, t), bit) < 0.0f ? -1.0f : 1.0f);
    if (glm::length(b_perp) > 1e-4f * glm::length(bit) && try_normalize(glm::cross(b_perp, n), t))
        return glm::vec4(t, 1.0f); // bitangent = cross(n, t) = b_perp direction
    return normal_frame(n, axis);
}

} // namespace

TangentStats compute_tangents(Mesh& mesh) {
    repair_normals(mesh);
    TriangleFrames tf = triangle_frames(mesh);
    TangentStats stats;
    for (std::size_t t = 0; t < tf.frames.size(); ++t) {
        if (!triangle_ok(mesh, t))
            continue;
        ++stats.triangles;
        stats.without_uv_area += tf.has_frame[t] ? 0 : 1;
    }
    // Broken UVs as a whole: the few triangles with UV area have arbitrary frames.
    stats.from_normals = stats.triangles > 0 && 2 * stats.without_uv_area > stats.triangles;
    if (stats.from_normals)
        tf.has_frame.assign(tf.has_frame.size(), false);
    const glm::vec3 axis = stats.without_uv_area > 0 ? frame_axis(mesh) : glm::vec3(1, 0, 0);
    split_seams(mesh, tf);

    // Directions weighted by area, so large triangles dominate and a stretched
    // sliver's large dP/du does not.
    std::vector<glm::vec3> tan(mesh.vertices.size(), glm::vec3(0.0f));
    std::vector<glm::vec3> bit(mesh.vertices.size(), glm::vec3(0.0f));
    for (std::size_t t = 0; t < tf.frames.size(); ++t) {
        if (!tf.has_frame[t])
            continue;
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t i = mesh.indices[3 * t + k];
            tan[i] += tf.frames[t].tu * tf.frames[t].area;
            bit[i] += tf.frames[t].tv * tf.frames[t].area;
        }
    }
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        // No UV triangle at the vertex: tan and bit are zero, the normal's frame.
        mesh.vertices[i].tangent = vertex_tangent(mesh.vertices[i].normal, tan[i], bit[i], axis);
    }
    return stats;
}

void compute_bounds(Mesh& mesh) {
    if (mesh.vertices.empty()) {
        mesh.bounds_min = mesh.bounds_max = glm::vec3(0.0f);
        return;
    }
    glm::vec3 lo(std::numeric_limits<float>::max());
    glm::vec3 hi(-std::numeric_limits<float>::max());
    bool any = false;
    for (const Vertex& v : mesh.vertices) {
        if (!finite(v.position))
            continue;
        lo = glm::min(lo, v.position);
        hi = glm::max(hi, v.position);
        any = true;
    }
    if (!any)
        lo = hi = glm::vec3(0.0f);
    mesh.bounds_min = lo;
    mesh.bounds_max = hi;
}

} // namespace lanterne
