#include "scene/precision.h"

#include "base/text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lanterne {

namespace {

// Three significant digits: these figures are sizes, not values to copy.
std::string approx(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", value);
    return text;
}

// The largest texture a material samples with the object's UVs, and its name.
const Texture* largest_texture(const Scene& scene, const Material& m, int* texels) {
    const Texture* largest = nullptr;
    *texels = 0;
    for (const Slot* slot : {&m.diffuse, &m.normal, &m.height, &m.gloss, &m.emissive}) {
        if (!slot->is_texture())
            continue;
        const Texture& t = scene.textures[std::size_t(slot->texture)];
        const int side = std::max(t.image.width, t.image.height);
        if (side > *texels) {
            *texels = side;
            largest = &t;
        }
    }
    return largest;
}

void check_uvs(const Scene& scene, const Object& object, const Mesh& mesh, Diagnostics& diag) {
    double reach = 0.0; // the largest |u| or |v| after uv_scale
    for (const Vertex& v : mesh.vertices)
        reach = std::max({reach, std::abs(double(v.uv.x) * object.uv_scale.x),
                          std::abs(double(v.uv.y) * object.uv_scale.y)});
    int texels = 0;
    const Texture* largest = nullptr;
    auto consider = [&](int material) {
        int side = 0;
        if (material < 0)
            return;
        const Texture* t = largest_texture(scene, scene.materials[std::size_t(material)], &side);
        if (side > texels) {
            texels = side;
            largest = t;
        }
    };
    consider(object.material);
    for (int material : object.submesh_materials)
        consider(material);
    const double step = reach * std::ldexp(1.0, -24) * texels;
    if (largest == nullptr || !(step > uv_step_limit_texels))
        return;
    const double keep = uv_step_limit_texels / texels * std::ldexp(1.0, 24);
    diag.warning(
        scene.file, object.where.pointer,
        "texture coordinates reach " + approx(reach) + " (after uv_scale), where float steps by " +
            approx(step) + " texels of \"" + largest->path + "\" (" + std::to_string(texels) +
            " wide): its texels shift and blur; keep |uv| under " +
            format_number(std::floor(keep)) + " (move the UVs by whole tiles in the model)");
}

void check_triangles(const Scene& scene, const Object& object, const Mesh& mesh,
                     Diagnostics& diag) {
    const Light* nearest = nullptr; // the point or spot light of the smallest radius
    for (const Light& l : scene.lights)
        if (l.type != LightType::Directional && (!nearest || l.radius < nearest->radius))
            nearest = &l;
    if (nearest == nullptr)
        return;
    const double stretch =
        std::max({std::abs(object.scale.x), std::abs(object.scale.y), std::abs(object.scale.z)});
    double longest = 0.0;
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3)
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 a(mesh.vertices[mesh.indices[i + k]].position);
            const glm::dvec3 b(mesh.vertices[mesh.indices[i + (k + 1) % 3]].position);
            longest = std::max(longest, glm::length(a - b) * stretch);
        }
    const double limit = triangle_length_limit_radii * nearest->radius;
    if (!(longest > limit))
        return;
    diag.warning(
        scene.file, object.where.pointer,
        "triangles up to " + approx(longest) + " long, " + approx(longest / nearest->radius) +
            " times the radius of light \"" + nearest->name + "\" (" + approx(nearest->radius) +
            "): positions interpolated across them in float are off by up to " +
            approx(longest * std::ldexp(1.0, -24)) + ", which its light shows; split them under " +
            format_number(std::floor(limit)));
}

} // namespace

void warn_float_precision(const Scene& scene, Diagnostics& diag) {
    for (const Object& object : scene.objects) {
        if (object.mesh < 0)
            continue;
        const Mesh& mesh = scene.meshes[std::size_t(object.mesh)];
        check_uvs(scene, object, mesh, diag);
        check_triangles(scene, object, mesh, diag);
    }
}

} // namespace lanterne
