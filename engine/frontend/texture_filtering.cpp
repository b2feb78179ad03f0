#include "frontend/texture_filtering.h"

#include <algorithm>
#include <cmath>

namespace lanterne {

namespace {

// The largest side of any texture the material samples (its own slots).
int largest_texture_side(const Scene& scene, const Material& m) {
    int side = 0;
    for (const Slot* slot : {&m.diffuse, &m.normal, &m.height, &m.gloss, &m.emissive})
        if (slot->is_texture()) {
            const Image& image = scene.textures[std::size_t(slot->texture)].image;
            side = std::max({side, image.width, image.height});
        }
    return side;
}

// The largest singular value of the map from the triangle's plane to UV: with
// edges E (3x2) and their UV differences U (2x2), U (E^T E)^-1 U^T's largest
// eigenvalue is its square. 0 for a degenerate triangle (it covers no pixel).
double uv_per_meter(const glm::dvec3 p[3], const glm::dvec2 uv[3]) {
    const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
    const double det = g11 * g22 - g12 * g12;
    if (!(det > 1e-30 * g11 * g22))
        return 0.0;
    const glm::dmat2 g_inverse = glm::dmat2(g22, -g12, -g12, g11) / det;
    const glm::dmat2 u(uv[1] - uv[0], uv[2] - uv[0]); // columns: the edges' UV differences
    const glm::dmat2 s = u * g_inverse * glm::transpose(u);
    const double mean = 0.5 * (s[0][0] + s[1][1]);
    const double half_gap =
        std::sqrt(0.25 * (s[0][0] - s[1][1]) * (s[0][0] - s[1][1]) + s[0][1] * s[1][0]);
    return std::sqrt(std::max(0.0, mean + half_gap));
}

} // namespace

TexelDensity texel_density(const Scene& scene, const CullData& cull) {
    TexelDensity out;
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
        const Object& object = scene.objects[o];
        const Mesh& mesh = scene.meshes[std::size_t(object.mesh)];
        const glm::dmat4& model = cull.objects[o].model;
        std::vector<double> per_submesh;
        for (std::size_t s = 0; s < mesh.submeshes.size(); ++s) {
            const Submesh& sub = mesh.submeshes[s];
            const Material& m = scene.materials[std::size_t(object.submesh_materials[s])];
            const int side = largest_texture_side(scene, m);
            double most = 0.0;
            for (std::uint32_t i = 0; side > 0 && i + 2 < sub.index_count; i += 3) {
                glm::dvec3 p[3];
                glm::dvec2 uv[3];
                for (int k = 0; k < 3; ++k) {
                    const Vertex& v = mesh.vertices[mesh.indices[sub.first_index + i + k]];
                    p[k] = glm::dvec3(model * glm::dvec4(glm::dvec3(v.position), 1.0));
                    uv[k] = glm::dvec2(v.uv) * glm::dvec2(object.uv_scale);
                }
                most = std::max(most, uv_per_meter(p, uv));
            }
            per_submesh.push_back(most * side);
        }
        out.per_submesh.push_back(std::move(per_submesh));
    }
    return out;
}

double texels_per_pixel_bound(const Cluster& cluster, double texels_per_meter,
                              const FramePlan& plan) {
    if (texels_per_meter == 0.0)
        return 0.0;
    if (!cluster.flat)
        return HUGE_VAL;
    const double height = std::abs(glm::dot(cluster.normal, plan.eye) - cluster.offset);
    // projection[1][1] = 1 / tan(fov_y / 2): half the viewport's height over it.
    const double focal_pixels = plan.projection[1][1] * 0.5 * plan.viewport.height;
    double depth = 0.0, distance = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec3 p(corner & 1 ? cluster.max.x : cluster.min.x,
                           corner & 2 ? cluster.max.y : cluster.min.y,
                           corner & 4 ? cluster.max.z : cluster.min.z);
        depth = std::max(depth, -(plan.view * glm::dvec4(p, 1.0)).z);
        distance = std::max(distance, glm::length(p - plan.eye));
    }
    const double bound = texels_per_meter * depth * distance / (focal_pixels * height);
    return std::isfinite(bound) ? bound : HUGE_VAL;
}

void mark_magnified_draws(FramePlan& plan, const CullData& cull, const TexelDensity& density) {
    auto magnified = [&](int object, int submesh, const std::vector<IndexRange>* ranges) {
        const double texels = density.per_submesh[std::size_t(object)][std::size_t(submesh)];
        for (const Cluster& c : cull.objects[std::size_t(object)].submeshes[std::size_t(submesh)]) {
            // An interaction's clusters only: a culled one draws nothing.
            const bool drawn =
                !ranges || std::any_of(ranges->begin(), ranges->end(), [&](const IndexRange& r) {
                    return c.range.first >= r.first && c.range.first < r.first + r.count;
                });
            if (drawn && !(texels_per_pixel_bound(c, texels, plan) <= 1.0))
                return false;
        }
        return true;
    };
    for (AmbientDraw& d : plan.ambient)
        d.minified = !magnified(d.object, d.submesh, nullptr);
    for (LightPass& pass : plan.lights)
        for (Interaction& interaction : pass.interactions)
            interaction.minified =
                !magnified(interaction.object, interaction.submesh, &interaction.ranges);
}

} // namespace lanterne
