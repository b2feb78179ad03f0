// Normals, tangent frames and bounds of a Mesh.
//
// Degenerate input never produces NaN:
//  - triangles with an index out of range are ignored;
//  - zero-area triangles contribute nothing (their weight is their area);
//  - triangles whose UV determinant is (nearly) zero contribute no tangent;
//  - a vertex normal that is zero or not finite is replaced, in compute_tangents, by
//    the area-weighted normal of the triangles around the vertex, else by +Z (and
//    written back, so the frame stays orthonormal with the normal that is drawn);
//  - a vertex whose accumulated tangent vanishes or is parallel to the normal takes
//    one derived from the accumulated bitangent, else any unit vector perpendicular
//    to the normal (from the axis least aligned with it), handedness +1.
#include "assets/assets.h"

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

} // namespace

void generate_normals(Mesh& mesh) {
    std::vector<glm::vec3> acc = accumulated_face_normals(mesh);
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        glm::vec3 n;
        mesh.vertices[i].normal = try_normalize(acc[i], n) ? n : glm::vec3(0.0f, 0.0f, 1.0f);
    }
}

void compute_tangents(Mesh& mesh) {
    const std::size_t nv = mesh.vertices.size();
    std::vector<glm::vec3> tan(nv, glm::vec3(0.0f));
    std::vector<glm::vec3> bit(nv, glm::vec3(0.0f));

    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        if (!triangle_ok(mesh, t))
            continue;
        const std::uint32_t idx[3] = {mesh.indices[3 * t], mesh.indices[3 * t + 1],
                                      mesh.indices[3 * t + 2]};
        const Vertex& v0 = mesh.vertices[idx[0]];
        const Vertex& v1 = mesh.vertices[idx[1]];
        const Vertex& v2 = mesh.vertices[idx[2]];
        const glm::vec3 e1 = v1.position - v0.position;
        const glm::vec3 e2 = v2.position - v0.position;
        const float area = 0.5f * glm::length(glm::cross(e1, e2));
        if (!(area > 0.0f) || !std::isfinite(area))
            continue; // zero-area triangle: no direction to contribute

        // Lengyel: solve [e1 e2] = [dP/du dP/dv] * [[du1 du2] [dv1 dv2]].
        const float du1 = v1.uv.x - v0.uv.x, dv1 = v1.uv.y - v0.uv.y;
        const float du2 = v2.uv.x - v0.uv.x, dv2 = v2.uv.y - v0.uv.y;
        const float det = du1 * dv2 - du2 * dv1;
        const float uv_scale = (std::abs(du1) + std::abs(dv1)) * (std::abs(du2) + std::abs(dv2));
        if (!std::isfinite(det) || !(std::abs(det) > 1e-7f * uv_scale) || !(std::abs(det) > 1e-30f))
            continue; // degenerate UVs: this triangle says nothing about the tangent
        const float r = 1.0f / det;
        const glm::vec3 dpdu = (e1 * dv2 - e2 * dv1) * r;
        const glm::vec3 dpdv = (e2 * du1 - e1 * du2) * r;

        // Directions weighted by area, so large triangles dominate and a stretched
        // sliver's large dP/du does not.
        glm::vec3 tu, tv;
        if (!try_normalize(dpdu, tu) || !try_normalize(dpdv, tv))
            continue;
        for (std::uint32_t i : idx) {
            tan[i] += tu * area;
            bit[i] += tv * area;
        }
    }

    std::vector<glm::vec3> face_normals; // computed only when some normal is unusable
    for (std::size_t i = 0; i < nv; ++i) {
        Vertex& v = mesh.vertices[i];
        glm::vec3 n;
        if (!try_normalize(v.normal, n)) {
            if (face_normals.empty())
                face_normals = accumulated_face_normals(mesh);
            if (!try_normalize(face_normals[i], n))
                n = glm::vec3(0.0f, 0.0f, 1.0f);
        }
        v.normal = n;

        glm::vec3 t;
        float w = 1.0f;
        const float tlen = glm::length(tan[i]);
        const glm::vec3 t_perp = tan[i] - n * glm::dot(n, tan[i]);
        const glm::vec3 b_perp = bit[i] - n * glm::dot(n, bit[i]);
        if (std::isfinite(tlen) && glm::length(t_perp) > 1e-4f * tlen && try_normalize(t_perp, t)) {
            w = glm::dot(glm::cross(n, t), bit[i]) < 0.0f ? -1.0f : 1.0f;
        } else if (glm::length(b_perp) > 1e-4f * glm::length(bit[i]) &&
                   try_normalize(glm::cross(b_perp, n), t)) {
            w = 1.0f; // bitangent = cross(n, t) = b_perp direction
        } else {
            t = any_perpendicular(n);
            w = 1.0f;
        }
        v.tangent = glm::vec4(t, w);
    }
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
