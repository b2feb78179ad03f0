// The reference renderer: rays through pixel centers, a BVH over every
// world-space triangle of the scene, and at the nearest front-facing hit the
// equation of the GPU programs (engine/lighting/programs.cpp) evaluated in
// double precision without their approximations: the tangent frame and the
// light and eye vectors are exact at the hit instead of interpolated from the
// vertices, normalizations are exact, textures are sampled bilinearly (GL_LINEAR,
// GL_REPEAT, no mipmaps) from the 8-bit texels (sRGB ones decoded per texel
// first), attenuation is analytic instead of read from the 64^3 texture, and
// the scene's color pipeline (exposure, tone, output encoding) maps the sum.
// A light with "shadows" is blocked by a shadow ray (a second BVH, over the
// casters' triangles, both faces) and flags the pixels whose ray passes near a
// caster's silhouette edge as that light sees it (engine/shadow).
#include "reference/reference.h"

#include "base/files.h"
#include "geometry/camera.h"

#include "geometry/silhouette.h"
#include "reference/bvh.h"
#include "reference/sampling.h"
#include "reference/shadow.h"
#include "scene/color.h"
#include "scene/framing.h"
#include "scene/image.h"
#include "scene/state.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <thread>

namespace lanterne {

namespace reference {

namespace {

// Wraps a texel index, given as a whole double, into [0, size) (GL_REPEAT).
int wrap(double index, int size) {
    double m = index - double(size) * std::floor(index / double(size));
    int i = static_cast<int>(m);
    return i >= size ? 0 : (i < 0 ? 0 : i);
}

} // namespace

glm::dvec4 sample_texture(const Image* image, glm::dvec2 uv, TextureSampling sampling) {
    const bool clamp = sampling.clamp, srgb = sampling.srgb;
    if (image == nullptr || image->empty() || image->width <= 0 || image->height <= 0)
        return glm::dvec4(1.0);
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y))
        return glm::dvec4(0.0);
    const int w = image->width, h = image->height;
    const double x = uv.x * w - 0.5, y = uv.y * h - 0.5;
    const double fx0 = std::floor(x), fy0 = std::floor(y);
    const double ax = x - fx0, ay = y - fy0;
    auto edge = [](double index, int size) {
        return static_cast<int>(std::clamp(index, 0.0, double(size - 1)));
    };
    const int i0 = clamp ? edge(fx0, w) : wrap(fx0, w);
    const int i1 = clamp ? edge(fx0 + 1.0, w) : (i0 + 1) % w;
    const int j0 = clamp ? edge(fy0, h) : wrap(fy0, h);
    const int j1 = clamp ? edge(fy0 + 1.0, h) : (j0 + 1) % h;
    auto texel = [&](int i, int j) {
        const std::uint8_t* p =
            &image->rgba[(static_cast<std::size_t>(h - 1 - j) * w + static_cast<std::size_t>(i)) *
                         4];
        glm::dvec4 value = glm::dvec4(p[0], p[1], p[2], p[3]) / 255.0;
        // As GL_SRGB8_ALPHA8 does: each texel decoded before the blend, alpha linear.
        if (srgb)
            for (int c = 0; c < 3; ++c)
                value[c] = srgb_to_linear(value[c]);
        return value;
    };
    return (1.0 - ax) * (1.0 - ay) * texel(i0, j0) + ax * (1.0 - ay) * texel(i1, j0) +
           (1.0 - ax) * ay * texel(i0, j1) + ax * ay * texel(i1, j1);
}

} // namespace reference

namespace {

using reference::Bvh;
using reference::BvhTriangle;
using reference::EdgeSegment;
using reference::Ray;
using reference::RayHit;

// normalize(v), except that a zero vector stays zero (never NaN), as the GPU
// programs' MAX(len^2, 1e-30) keeps it.
glm::dvec3 normalize_or_zero(const glm::dvec3& v) {
    double len2 = glm::dot(v, v);
    if (!(len2 > 0.0))
        return glm::dvec3(0.0);
    return v / std::sqrt(len2);
}

struct ObjectFrame {
    glm::dmat4 model{1.0};
    glm::dmat3 m3{1.0}, normal{1.0}; // upper 3x3 and its inverse transpose
};

// Everything a ray needs: the BVH and, per scene-wide triangle id, its object,
// its triangle in that object's mesh and its material.
struct Prepared {
    Bvh bvh;
    // The triangles of the objects that cast shadows; built only when a light has
    // shadows.
    Bvh casters;
    std::vector<ObjectFrame> frames; // per object
    std::vector<std::int32_t> tri_object, tri_local, tri_material;
};

Prepared prepare(const Scene& scene, bool shadows) {
    Prepared out;
    std::vector<BvhTriangle> triangles, casters;
    out.frames.resize(scene.objects.size());
    std::size_t total = 0;
    for (const Object& object : scene.objects)
        if (object.mesh >= 0 && static_cast<std::size_t>(object.mesh) < scene.meshes.size())
            total += scene.meshes[static_cast<std::size_t>(object.mesh)].triangle_count();
    out.tri_object.assign(total, -1);
    out.tri_local.assign(total, -1);
    out.tri_material.assign(total, -1);
    triangles.reserve(total);

    std::size_t offset = 0;
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
        const Object& object = scene.objects[o];
        if (object.mesh < 0 || static_cast<std::size_t>(object.mesh) >= scene.meshes.size())
            continue;
        const Mesh& mesh = scene.meshes[static_cast<std::size_t>(object.mesh)];
        ObjectFrame& f = out.frames[o];
        f.model = object_transform(object);
        f.m3 = glm::dmat3(f.model);
        f.normal = glm::inverseTranspose(f.m3);
        const bool mirrored = glm::determinant(f.m3) < 0.0;
        const std::size_t count = mesh.triangle_count();
        // Only the triangles a submesh draws exist for the GPU; each gets the
        // material of the first submesh that covers it.
        for (std::size_t s = 0; s < mesh.submeshes.size(); ++s) {
            int material =
                s < object.submesh_materials.size() ? object.submesh_materials[s] : object.material;
            if (material < 0 || static_cast<std::size_t>(material) >= scene.materials.size())
                continue;
            const Submesh& sub = mesh.submeshes[s];
            std::size_t first = sub.first_index / 3;
            std::size_t last =
                std::min<std::size_t>(count, (std::size_t(sub.first_index) + sub.index_count) / 3);
            for (std::size_t k = first; k < last; ++k)
                if (out.tri_material[offset + k] < 0)
                    out.tri_material[offset + k] = material;
        }
        for (std::size_t k = 0; k < count; ++k) {
            std::size_t id = offset + k;
            out.tri_object[id] = static_cast<std::int32_t>(o);
            out.tri_local[id] = static_cast<std::int32_t>(k);
            if (out.tri_material[id] < 0)
                continue;
            BvhTriangle t;
            glm::dvec3 p[3];
            bool valid = true;
            for (int c = 0; c < 3; ++c) {
                std::uint32_t index = mesh.indices[3 * k + static_cast<std::size_t>(c)];
                if (index >= mesh.vertices.size()) {
                    valid = false;
                    break;
                }
                p[c] = glm::dvec3(f.model *
                                  glm::dvec4(glm::dvec3(mesh.vertices[index].position), 1.0));
            }
            if (!valid)
                continue;
            t.p0 = p[0];
            t.p1 = p[1];
            t.p2 = p[2];
            t.id = static_cast<std::int32_t>(id);
            t.mirrored = mirrored;
            t.toward_eye =
                scene.materials[static_cast<std::size_t>(out.tri_material[id])].polygon_offset;
            if (shadows && object.cast_shadows)
                casters.push_back(t);
            triangles.push_back(t);
        }
        offset += count;
    }
    out.bvh.build(std::move(triangles));
    out.casters.build(std::move(casters));
    return out;
}

// The silhouette edges of every caster as a light sees them, in world space: `light`
// is homogeneous, (position, 1) or, for a directional light, (toward the light, 0). Each mesh's
// adjacency is built once for all lights (`adjacency`).
std::vector<EdgeSegment> caster_silhouettes(const Scene& scene,
                                            const std::vector<ObjectFrame>& frames,
                                            std::vector<std::optional<EdgeAdjacency>>& adjacency,
                                            const glm::dvec4& light) {
    std::vector<EdgeSegment> out;
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
        const Object& object = scene.objects[o];
        if (!object.cast_shadows || object.mesh < 0 ||
            static_cast<std::size_t>(object.mesh) >= scene.meshes.size())
            continue;
        const std::size_t m = static_cast<std::size_t>(object.mesh);
        const Mesh& mesh = scene.meshes[m];
        if (!adjacency[m])
            adjacency[m] = build_edge_adjacency(mesh);
        const glm::dmat4& model = frames[o].model;
        // Which side of a plane a point is on survives any affine map, mirrors
        // included: the object-space silhouette is the world-space one.
        const glm::dvec4 local = glm::inverse(model) * light;
        for (const SilhouetteEdge& e : silhouette(*adjacency[m], mesh, glm::vec4(local)))
            out.push_back({glm::dvec3(model * glm::dvec4(glm::dvec3(e.a), 1.0)),
                           glm::dvec3(model * glm::dvec4(glm::dvec3(e.b), 1.0))});
    }
    return out;
}

// The shadow ray starts off the surface along the hit triangle's geometric
// normal, on the light's side of its plane, by this much relative to the
// triangle's largest coordinate. Both ends of the segment then lie on the light's
// side of that plane, so the triangle itself can never block it, whatever the
// angle (a relative t epsilon fails at grazing light, where the own triangle's
// hit lies at t far from 0 within rounding). Neighbours of a convex fold lie
// behind the plane and cannot block either; a point facing away from the light
// starts inside a closed mesh and meets the mesh's far side, its own shadow.
// 1e-9 is 10^7 times the rounding of the interpolated point (a few ulps of the
// coordinates) and far below any gap between surfaces a pixel can show.
constexpr double kShadowRayOffset = 1e-9;
// A shadow-boundary pixel is one whose shadow ray passes within this many pixel
// footprints (the receiver's distance from the camera times a pixel's angular
// size), carried back along the ray to the edge (times |edge - light| / |point -
// light|, the same angle seen from the light), of a caster's silhouette edge. A
// rasterized stencil edge lands within a pixel of the exact one (float
// coverage at pixel centers, depth-buffer precision against the volume's faces);
// half a pixel more covers the rounding of both. On the receiver the band is
// that width across the ray: about 1.5 / sin(elevation of the light) pixels on
// each side of the shadow's edge, for a receiver facing the camera. Edges between
// two triangles on the same side of the light are no silhouette: a tessellated
// caster's shadow has no excluded pixels inside it.
constexpr double kShadowBoundaryPixels = 1.5;

struct ShadowedLight {
    bool shadows = false;
    // Where its shadows are cast from: the light's position, or off the surface of a
    // caster it lies on (shadow_position, issue 19), as the pipeline casts them.
    glm::dvec3 origin{0.0};
    reference::SilhouetteEdges silhouettes; // empty unless `shadows`
};

struct Shader {
    const Scene& scene;
    const Prepared& prepared;
    const CameraState& camera;
    const ReferenceOptions& options;
    std::vector<LightState> lights;
    std::vector<ShadowedLight> shadowed; // parallel to lights
    double pixel_angle = 0.0;            // a pixel's angular size at the view's center
    // A directional light's shadow ray ends this far from the point, toward the light:
    // beyond every caster (twice the scene's diagonal plus the point's distance from
    // its center), so the segment blocks as the ray to infinity would.
    glm::dvec3 scene_center{0.0};
    double scene_diagonal = 1.0;

    // Where the shadow ray from `p` ends: where the light's shadows are cast from, or
    // for a directional light a point beyond every caster against its direction.
    glm::dvec3 shadow_ray_end(std::size_t j, const glm::dvec3& p) const {
        const LightState& s = lights[j];
        if (s.type != LightType::Directional)
            return shadowed[j].origin;
        return p - s.direction * (2.0 * scene_diagonal + glm::length(p - scene_center));
    }

    // A spot's light at `p`: its image at the pyramid's (u, v), bilinear and clamped to
    // the edge as the GPU samples it, zero outside the pyramid, times the falloff along
    // the axis clamp(1 - (depth / radius)^2, 0, 1) when attenuation is on.
    glm::dvec3 spot_light(const LightState& s, const glm::dvec3& p) const {
        glm::dvec2 uv;
        double depth = 0.0;
        if (!spot_project(s, p, &uv, &depth) || !(uv.x >= 0.0 && uv.x <= 1.0) ||
            !(uv.y >= 0.0 && uv.y <= 1.0))
            return glm::dvec3(0.0);
        glm::dvec3 light(1.0);
        if (s.texture >= 0 && static_cast<std::size_t>(s.texture) < scene.textures.size()) {
            const Texture& t = scene.textures[static_cast<std::size_t>(s.texture)];
            light = glm::dvec3(reference::sample_texture(&t.image, uv, {t.srgb, true}));
        }
        if (options.attenuation) {
            const double q = s.radius > 0.0 ? depth / s.radius : HUGE_VAL;
            light *= std::clamp(1.0 - q * q, 0.0, 1.0);
        }
        return light;
    }

    // Whether a caster blocks the open segment from `p`, on the triangle with world
    // corners `corner`, to `light`.
    bool in_shadow(const glm::dvec3 corner[3], const glm::dvec3& p, const glm::dvec3& light) const {
        const glm::dvec3 n = glm::cross(corner[1] - corner[0], corner[2] - corner[0]);
        const double len = glm::length(n);
        double scale = 0.0;
        for (int c = 0; c < 3; ++c)
            for (int a = 0; a < 3; ++a)
                scale = std::max(scale, std::abs(corner[c][a]));
        Ray ray;
        ray.origin = p;
        if (len > 0.0) {
            const double side = glm::dot(n, light - p) < 0.0 ? -1.0 : 1.0;
            ray.origin = p + n * (side * kShadowRayOffset * scale / len);
        }
        ray.direction = light - ray.origin;
        // Open at the light: t < 1.
        return prepared.casters.occluded(ray, 0.0, std::nextafter(1.0, 0.0));
    }

    const Image* image(const Slot& slot) const {
        if (slot.texture < 0 || static_cast<std::size_t>(slot.texture) >= scene.textures.size())
            return nullptr; // the renderer's white stand-in
        return &scene.textures[static_cast<std::size_t>(slot.texture)].image;
    }
    glm::dvec4 sample(const Slot& slot, glm::dvec2 uv) const {
        reference::TextureSampling sampling;
        if (slot.texture >= 0 && static_cast<std::size_t>(slot.texture) < scene.textures.size()) {
            const Texture& t = scene.textures[static_cast<std::size_t>(slot.texture)];
            sampling = {t.srgb, t.clamp};
        }
        return reference::sample_texture(image(slot), uv, sampling);
    }
    // The slot's value at uv, `fallback` when absent.
    glm::dvec3 value(const Slot& slot, glm::dvec2 uv, glm::dvec3 fallback) const {
        switch (slot.kind) {
        case Slot::Kind::Texture:
            return glm::dvec3(sample(slot, uv));
        case Slot::Kind::Constant:
            return glm::dvec3(slot.constant);
        case Slot::Kind::None:
            break;
        }
        return fallback;
    }

    // The hit point of a ray: its material, position, unit tangent frame and UV,
    // and its triangle's corners.
    struct Surface {
        const Material* material = nullptr;
        glm::dvec3 p{0.0}, t{0.0}, b{0.0}, n{0.0};
        glm::dvec3 corner[3];
        glm::dvec2 uv{0.0};
        // The mesh's vertex colour, interpolated as the GPU interpolates it (white
        // without one); a material's own light programs do not read it.
        glm::dvec3 color{1.0};
    };

    Surface surface_at(const RayHit& hit) const {
        const std::size_t id = static_cast<std::size_t>(hit.id);
        const std::size_t o = static_cast<std::size_t>(prepared.tri_object[id]);
        const Object& object = scene.objects[o];
        const Mesh& mesh = scene.meshes[static_cast<std::size_t>(object.mesh)];
        const ObjectFrame& f = prepared.frames[o];
        const std::size_t k = static_cast<std::size_t>(prepared.tri_local[id]);
        Surface s;
        s.material = &scene.materials[static_cast<std::size_t>(prepared.tri_material[id])];
        const double w[3] = {1.0 - hit.u - hit.v, hit.u, hit.v};
        const bool colored = mesh.has_colors();
        if (colored)
            s.color = glm::dvec3(0.0);
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t index = mesh.indices[3 * k + static_cast<std::size_t>(c)];
            const Vertex& v = mesh.vertices[index];
            if (colored)
                s.color += w[c] * glm::dvec3(mesh.colors[index]);
            const glm::dvec3 normal(v.normal), tangent(glm::vec3(v.tangent));
            const glm::dvec3 bitangent = double(v.tangent.w) * glm::cross(normal, tangent);
            s.corner[c] = glm::dvec3(f.model * glm::dvec4(glm::dvec3(v.position), 1.0));
            s.p += w[c] * s.corner[c];
            s.uv += w[c] * glm::dvec2(v.uv);
            s.t += w[c] * normalize_or_zero(f.m3 * tangent);
            s.b += w[c] * normalize_or_zero(f.m3 * bitangent);
            s.n += w[c] * normalize_or_zero(f.normal * normal);
        }
        // A negative uv_scale mirrors that texture axis, and the frame with it.
        s.t = normalize_or_zero(s.t) * (object.uv_scale.x < 0.0f ? -1.0 : 1.0);
        s.b = normalize_or_zero(s.b) * (object.uv_scale.y < 0.0f ? -1.0 : 1.0);
        s.n = normalize_or_zero(s.n);
        s.uv *= glm::dvec2(object.uv_scale);
        return s;
    }

    // What the lights' terms share, none of it depending on the light: the eye
    // vector and bumped normal in tangent space, and the material at the uv that
    // parallax shifts.
    struct LitInputs {
        glm::dvec3 v_ts{0.0}, normal_ts{0.0, 0.0, 1.0};
        // Without a normal map or parallax the GPU lights in world space
        // (LightFeatures::tangent_space): the same equation, with the unit eye vector
        // and the interpolated normal, where a frame that is not orthonormal at the
        // hit (the tangents of a mesh without UVs twist) would bend it.
        bool world = false;
        glm::dvec3 v_world{0.0};
        glm::dvec3 diffuse{1.0}, gloss{0.0};
        bool specular = false;
    };

    LitInputs lit_inputs(const Surface& s) const {
        const Material& m = *s.material;
        LitInputs in;
        const glm::dvec3 to_eye = camera.position - s.p;
        in.v_ts = normalize_or_zero(
            {glm::dot(to_eye, s.t), glm::dot(to_eye, s.b), glm::dot(to_eye, s.n)});
        in.world = !(options.normal_maps && m.normal.present()) &&
                   !(options.parallax && m.height.present());
        in.v_world = normalize_or_zero(to_eye);
        glm::dvec2 uv_shifted = s.uv;
        if (options.parallax && m.height.present()) {
            double h =
                m.height.is_texture() ? sample(m.height, s.uv).r : double(m.height.constant.x);
            double shift = h * double(m.parallax_scale) + double(m.parallax_bias);
            uv_shifted = s.uv + shift * glm::dvec2(in.v_ts);
        }
        if (options.normal_maps) {
            if (m.normal.is_texture())
                in.normal_ts =
                    normalize_or_zero(glm::dvec3(sample(m.normal, uv_shifted)) * 2.0 - 1.0);
            else if (m.normal.kind == Slot::Kind::Constant &&
                     glm::length(glm::dvec3(m.normal.constant)) > 0.0)
                in.normal_ts = normalize_or_zero(glm::dvec3(m.normal.constant));
        }
        in.diffuse = value(m.diffuse, uv_shifted, glm::dvec3(1.0)) *
                     (m.has_program ? glm::dvec3(1.0) : s.color);
        in.specular = options.specular && m.gloss.present();
        in.gloss = in.specular ? value(m.gloss, uv_shifted, glm::dvec3(0.0)) : glm::dvec3(0.0);
        return in;
    }

    // Light j's term at the surface, before shadows.
    glm::dvec3 light_term(std::size_t j, const Surface& surface, const LitInputs& in) const {
        const LightState& s = lights[j];
        const glm::dvec3 &p = surface.p, &t = surface.t, &b = surface.b, &n = surface.n;
        const bool directional = s.type == LightType::Directional;
        const glm::dvec3 to_light = directional ? -s.direction : s.position - p;
        // In world space the normal is n and the vectors are the unit ones, else their
        // coordinates in the frame.
        const glm::dvec3 normal = in.world ? n : in.normal_ts;
        const glm::dvec3 l = in.world
                                 ? normalize_or_zero(to_light)
                                 : normalize_or_zero({glm::dot(to_light, t), glm::dot(to_light, b),
                                                      glm::dot(to_light, n)});
        // A light behind the surface, by the interpolated normal (l.z in the frame)
        // or the bumped one, lights none of it: the GPU programs' gate.
        const double ndl = glm::dot(normal, l);
        if (!(ndl > 0.0 && (in.world || l.z > 0.0)))
            return glm::dvec3(0.0);
        glm::dvec3 term = ndl * in.diffuse;
        if (in.specular) {
            glm::dvec3 halfway = normalize_or_zero(l + (in.world ? in.v_world : in.v_ts));
            double ndh = std::max(glm::dot(normal, halfway), 0.0);
            term += std::pow(ndh, double(surface.material->specular_power)) * in.gloss;
        }
        glm::dvec3 att(1.0);
        if (s.type == LightType::Spot) {
            att = spot_light(s, p);
        } else if (directional) {
            // No falloff: the sun is as bright everywhere.
        } else if (options.attenuation) {
            if (s.radius > 0.0) {
                double q = glm::length(to_light) / s.radius;
                att = glm::dvec3(std::clamp(1.0 - q * q, 0.0, 1.0));
            } else {
                att = glm::dvec3(0.0);
            }
        }
        return s.color * s.intensity * att * term;
    }

    // Where `ray` meets the plane of `hit`'s triangle, as a hit of that triangle
    // (barycentrics outside [0, 1] where it passes beside it): the point a multisampled
    // rasterizer shades a triangle that covers a sample of the pixel, the pixel's
    // center, interpolants extrapolated. `hit` itself when the ray runs along it.
    RayHit on_plane(const RayHit& hit, const CameraRay& ray) const {
        const Surface s = surface_at(hit);
        const glm::dvec3 e1 = s.corner[1] - s.corner[0], e2 = s.corner[2] - s.corner[0];
        const glm::dvec3 pvec = glm::cross(ray.direction, e2);
        const double det = glm::dot(e1, pvec);
        if (!(std::abs(det) > 1e-300))
            return hit;
        const glm::dvec3 tvec = ray.origin - s.corner[0], qvec = glm::cross(tvec, e1);
        RayHit out = hit;
        out.u = glm::dot(tvec, pvec) / det;
        out.v = glm::dot(ray.direction, qvec) / det;
        out.t = glm::dot(e2, qvec) / det;
        return out.t > 0.0 ? out : hit;
    }

    // The pixel's linear sum, before the color pipeline; `shadow_boundary` set when a
    // shadowed light's ray passes near a caster's silhouette edge. The shadow rays
    // leave from `shadow_point` when given (a sample's own point: the stencil shadow
    // is per sample) and from the shaded point otherwise.
    glm::dvec3 shade(const RayHit& hit, bool* shadow_boundary,
                     const glm::dvec3* shadow_point = nullptr) const {
        const Surface surface = surface_at(hit);
        const Material& m = *surface.material;
        // Ambient pass: ambient * diffuse + emissive, at the unshifted uv.
        glm::dvec3 color = glm::dvec3(scene.ambient) *
                           value(m.diffuse, surface.uv, glm::dvec3(1.0)) * surface.color;
        if (options.emissive)
            color += value(m.emissive, surface.uv, glm::dvec3(0.0));
        const LitInputs in = lit_inputs(surface);
        const glm::dvec3& p = shadow_point ? *shadow_point : surface.p;
        for (std::size_t j = 0; j < lights.size(); ++j) {
            const glm::dvec3 term = light_term(j, surface, in);
            // Only light that would reach the pixel can be blocked: no ray otherwise.
            if (term == glm::dvec3(0.0))
                continue;
            if (shadowed[j].shadows) {
                const double footprint = glm::length(p - camera.position) * pixel_angle;
                const glm::dvec3 end = shadow_ray_end(j, p);
                if (shadowed[j].silhouettes.near_ray(p, end, kShadowBoundaryPixels * footprint))
                    *shadow_boundary = true;
                if (in_shadow(surface.corner, p, end))
                    continue;
            }
            color += term;
        }
        return color;
    }
};

// An image of `width` x `height` with every pixel a miss.
ReferenceImage empty_image(const Scene& scene, int width, int height) {
    ReferenceImage image;
    image.width = std::max(width, 0);
    image.height = std::max(height, 0);
    image.encoding = scene.color.output;
    const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
    image.rgb.resize(pixels * 3);
    // A miss shows the background, through the color pipeline as a lit pixel's sum.
    for (std::size_t i = 0; i < pixels; ++i)
        for (int c = 0; c < 3; ++c)
            image.rgb[3 * i + std::size_t(c)] = display_value(scene.color, scene.background[c]);
    image.object.assign(pixels, -1);
    image.triangle.assign(pixels, -1);
    image.depth.assign(pixels, 0.0);
    image.shadow_boundary.assign(pixels, 0);
    return image;
}

// The lights at `time`, each shadowing light with its casters' silhouettes, and
// the scene's extent for directional lights' shadow rays.
void prepare_lights(Shader& shader, double time, bool any_shadows) {
    const Scene& scene = shader.scene;
    shader.shadowed.resize(scene.lights.size());
    std::vector<std::optional<EdgeAdjacency>> adjacency(scene.meshes.size());
    std::vector<glm::dmat4> models;
    for (const ObjectFrame& frame : shader.prepared.frames)
        models.push_back(frame.model);
    for (std::size_t j = 0; j < scene.lights.size(); ++j) {
        shader.lights.push_back(light_at(scene.lights[j], time));
        const LightState& s = shader.lights[j];
        ShadowedLight& shadowed = shader.shadowed[j];
        shadowed.shadows = scene.lights[j].shadows && shader.options.shadows;
        if (!shadowed.shadows)
            continue;
        const glm::dvec4 origin = shadow_position(scene, models, s);
        shadowed.origin = glm::dvec3(origin);
        shadowed.silhouettes.build(
            caster_silhouettes(scene, shader.prepared.frames, adjacency, origin));
    }
    if (any_shadows) {
        const WorldBox bounds = world_bounds(scene).scene;
        if (!bounds.empty()) {
            shader.scene_center = 0.5 * (bounds.min + bounds.max);
            shader.scene_diagonal = std::max(glm::length(bounds.max - bounds.min), 1e-300);
        }
    }
}

// One sample of pixel i along `through`: its displayable linear value (exposure,
// tone curve or clamp; 0 for a miss) added to `sum`. As a multisampled rasterizer
// does, the sample's ray finds the surface that covers it (and its shadow, a stencil
// test per sample), and that surface is shaded at the pixel's center, `center`
// (a fragment program runs once per pixel and triangle); without `center`, at the
// sample. The first sample that hits gives the pixel its surface (object, triangle,
// depth); any sample near a shadow edge flags the pixel.
void add_sample(ReferenceImage& image, const Shader& shader, std::size_t i,
                const CameraRay& through, const CameraRay* center, glm::dvec3& sum,
                bool& surface_set) {
    const CameraState& camera = shader.camera;
    Ray ray;
    ray.origin = through.origin;
    ray.direction = through.direction;
    RayHit hit = shader.prepared.bvh.intersect(ray, camera.near, camera.far);
    if (!hit.hit())
        return;
    bool shadow_boundary = false;
    const glm::dvec3 point = through.origin + hit.t * through.direction;
    const glm::dvec3 linear =
        center ? shader.shade(shader.on_plane(hit, *center), &shadow_boundary, &point)
               : shader.shade(hit, &shadow_boundary);
    const ColorPipeline& color = shader.scene.color;
    for (int c = 0; c < 3; ++c)
        sum[c] += tone_map(color.tone, linear[c] * exposure_scale(color.exposure_ev));
    if (shadow_boundary)
        image.shadow_boundary[i] = 1;
    if (surface_set)
        return;
    surface_set = true;
    image.object[i] = shader.prepared.tri_object[static_cast<std::size_t>(hit.id)];
    image.triangle[i] = hit.id;
    image.depth[i] = hit.t;
}

// Rows first_row, first_row + step, ... of the image. Each pixel is the mean of its
// samples' displayable linear values, then encoded as the output is: a GL resolve
// averages linear values (execute.cpp: resolve_samples) before any encoding.
void render_rows(ReferenceImage& image, const Shader& shader, const PixelRays& rays, int first_row,
                 int step) {
    const std::vector<glm::dvec2>& samples = shader.options.sample_positions;
    const ColorPipeline& color = shader.scene.color;
    for (int y = first_row; y < image.height; y += step) {
        for (int x = 0; x < image.width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * image.width + x;
            glm::dvec3 sum(0.0);
            bool surface_set = false;
            const CameraRay center = rays.through(x, y);
            if (samples.empty())
                add_sample(image, shader, i, center, nullptr, sum, surface_set);
            for (const glm::dvec2& offset : samples)
                add_sample(image, shader, i, rays.through(x, y, offset), &center, sum, surface_set);
            if (!surface_set)
                continue;
            const double n = samples.empty() ? 1.0 : double(samples.size());
            for (int c = 0; c < 3; ++c)
                image.rgb[3 * i + c] =
                    color.output == ColorEncoding::Srgb ? linear_to_srgb(sum[c] / n) : sum[c] / n;
        }
    }
}

} // namespace

namespace {

// The scene with its textures as a GPU of `limit` stores them, when any is larger.
std::optional<Scene> fitted_textures(const Scene& scene, int limit) {
    if (limit <= 0)
        return std::nullopt;
    auto larger = [limit](const Texture& t) {
        return t.image.width > limit || t.image.height > limit;
    };
    if (std::none_of(scene.textures.begin(), scene.textures.end(), larger))
        return std::nullopt;
    Scene fitted = scene;
    for (Texture& t : fitted.textures)
        if (larger(t))
            t.image = downscaled_to_fit(t.image, limit);
    return fitted;
}

} // namespace

ReferenceImage render_reference(const Scene& given, const CameraState& camera, double time,
                                int width, int height, const ReferenceOptions& options) {
    const std::optional<Scene> fitted = fitted_textures(given, options.texture_side_limit);
    const Scene& scene = fitted ? *fitted : given;
    const auto start = std::chrono::steady_clock::now();
    ReferenceImage image = empty_image(scene, width, height);
    image.samples = std::max<int>(1, int(options.sample_positions.size()));
    image.exclude_silhouettes = image.samples == 1;
    int threads = options.threads;
    if (threads <= 0)
        threads = static_cast<int>(std::thread::hardware_concurrency());
    threads = std::max(1, std::min(threads, std::max(image.height, 1)));
    image.threads_used = threads;
    if (!image.object.empty()) {
        bool any_shadows = false;
        for (const Light& light : scene.lights)
            any_shadows = any_shadows || (light.shadows && options.shadows);
        const Prepared prepared = prepare(scene, any_shadows);
        Shader shader{scene, prepared, camera, options, {}, {}, 0.0};
        prepare_lights(shader, time, any_shadows);
        shader.pixel_angle = 2.0 * std::tan(glm::radians(camera.fov_y_deg) * 0.5) / image.height;
        // The camera as the GPU sees it: the same code gives its matrices.
        const PixelRays rays(camera, image.width, image.height);
        if (threads == 1) {
            render_rows(image, shader, rays, 0, 1);
        } else {
            std::vector<std::thread> workers;
            workers.reserve(static_cast<std::size_t>(threads));
            for (int k = 0; k < threads; ++k)
                workers.emplace_back(render_rows, std::ref(image), std::cref(shader),
                                     std::cref(rays), k, threads);
            for (std::thread& t : workers)
                t.join();
        }
    }
    image.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return image;
}

std::vector<glm::dvec2> standard_sample_positions(int samples) {
    // Direct3D's standard patterns in 1/16 pixel from the center, x then y, in the
    // order GL_SAMPLE_POSITION reports them (Mesa's llvmpipe and softpipe, most GPUs).
    static const int two[2][2] = {{4, 4}, {-4, -4}};
    static const int four[4][2] = {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}};
    static const int eight[8][2] = {{1, -3}, {-1, 3},  {5, 1}, {-3, -5},
                                    {-5, 5}, {-7, -1}, {3, 7}, {7, -7}};
    const int(*table)[2] = samples == 2   ? two
                           : samples == 4 ? four
                           : samples == 8 ? eight
                                          : nullptr;
    std::vector<glm::dvec2> positions;
    for (int s = 0; table && s < samples; ++s)
        positions.emplace_back(0.5 + table[s][0] / 16.0, 0.5 + table[s][1] / 16.0);
    return positions;
}

std::vector<glm::dvec2> sample_positions_for(int samples, const std::vector<float>& reported) {
    if (samples <= 1)
        return {};
    if (reported.size() != 2 * static_cast<std::size_t>(samples))
        return standard_sample_positions(samples);
    std::vector<glm::dvec2> positions;
    for (std::size_t s = 0; s < reported.size(); s += 2)
        positions.emplace_back(reported[s], reported[s + 1]);
    return positions;
}

bool write_pfm(const std::string& path, const ReferenceImage& image, std::string* error) {
    auto fail = [&](const std::string& message) {
        if (error)
            *error = message;
        return false;
    };
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
        return fail("cannot write " + path + ": the image is empty or inconsistent");
    std::string header =
        "PF\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n-1.0\n";
    std::vector<char> data;
    data.reserve(header.size() + image.rgb.size() * 4);
    data.insert(data.end(), header.begin(), header.end());
    for (int y = image.height - 1; y >= 0; --y) {
        for (int x = 0; x < image.width; ++x) {
            for (int c = 0; c < 3; ++c) {
                float f = static_cast<float>(
                    image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3 + c]);
                std::uint32_t bits = 0;
                std::memcpy(&bits, &f, sizeof bits);
                for (int byte = 0; byte < 4; ++byte) // little-endian whatever the host
                    data.push_back(static_cast<char>((bits >> (8 * byte)) & 0xffu));
            }
        }
    }
    return write_file_atomic(path, data.data(), data.size(), error, OutputName::Named);
}

std::vector<std::uint8_t> to_rgba8(const ReferenceImage& image) {
    const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
    std::vector<std::uint8_t> out(pixels * 4, 255);
    for (std::size_t i = 0; i < pixels && 3 * i + 2 < image.rgb.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            double v = image.rgb[3 * i + c];
            v = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
            out[4 * i + c] = static_cast<std::uint8_t>(std::lround(v * 255.0));
        }
    return out;
}

} // namespace lanterne
