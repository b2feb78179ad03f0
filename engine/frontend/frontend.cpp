// The front end's culling: from the scene at a time to what the frame draws. With
// the economy on (the default) a light the camera cannot see, or that is dark, is
// skipped; a light pass draws only the objects and triangle clusters its reach
// touches and faces, inside the scissor rectangle of its sphere (a point light) or
// of its pyramid (a spot); a directional light reaches everything and has no
// scissor but the viewport. With it off, every light draws every object over the
// whole screen with the full program, the tutorial's naive cost, so the saving can
// be measured on the same binary. FrontEnd::plan (front_end.cpp) then resolves the
// rest of the plan: variants, matrices, colors, stencil modes.
#include "frontend/plan.h"

#include "frontend/shadow_batches.h"

#include "geometry/camera.h"
#include "geometry/shadow_depth.h"
#include "geometry/volume.h"
#include "scene/framing.h"
#include "scene/state.h"

#include <algorithm>
#include <cmath>

namespace lanterne {

namespace {

Source source_of(const Slot& slot) {
    switch (slot.kind) {
    case Slot::Kind::None:
        return Source::None;
    case Slot::Kind::Texture:
        return Source::Texture;
    case Slot::Kind::Constant:
        return Source::Constant;
    }
    return Source::None;
}

// Gribb-Hartmann: the six planes (a, b, c, d), inside where a x + b y + c z + d >= 0.
std::vector<glm::dvec4> frustum_planes(const glm::dmat4& clip) {
    auto row = [&](int r) { return glm::dvec4(clip[0][r], clip[1][r], clip[2][r], clip[3][r]); };
    return {row(3) + row(0), row(3) - row(0), row(3) + row(1),
            row(3) - row(1), row(3) + row(2), row(3) - row(2)};
}

bool sphere_in_frustum(const std::vector<glm::dvec4>& planes, const glm::dvec3& c, double r) {
    for (const glm::dvec4& p : planes) {
        double length = glm::length(glm::dvec3(p));
        if (glm::dot(glm::dvec3(p), c) + p.w < -r * length)
            return false;
    }
    return true;
}

glm::dvec3 world_point(const glm::dmat4& model, const glm::vec3& p) {
    return glm::dvec3(model * glm::dvec4(glm::dvec3(p), 1.0));
}

// Corner `k` (0 to 7) of the box: bit 0 picks max.x, bit 1 max.y, bit 2 max.z.
glm::dvec3 box_corner(const glm::dvec3& min, const glm::dvec3& max, int k) {
    return {k & 1 ? max.x : min.x, k & 2 ? max.y : min.y, k & 4 ? max.z : min.z};
}

bool box_in_frustum(const std::vector<glm::dvec4>& planes, const glm::dvec3& min,
                    const glm::dvec3& max) {
    for (const glm::dvec4& p : planes) {
        // The corner farthest along the plane's normal.
        const glm::dvec3 corner(p.x >= 0.0 ? max.x : min.x, p.y >= 0.0 ? max.y : min.y,
                                p.z >= 0.0 ? max.z : min.z);
        if (glm::dot(glm::dvec3(p), corner) + p.w < 0.0)
            return false;
    }
    return true;
}

bool any_light_has_shadows(const Scene& scene) {
    return std::any_of(scene.lights.begin(), scene.lights.end(),
                       [](const Light& l) { return l.shadows; });
}

// The pixels covering the NDC rectangle [x0, x1] x [y0, y1], clipped to the viewport.
Scissor ndc_scissor(double x0, double x1, double y0, double y1, const Scissor& viewport) {
    auto to_pixels = [](double ndc, int origin, int size) {
        return origin + (std::clamp(ndc, -1.0, 1.0) * 0.5 + 0.5) * size;
    };
    int left = int(std::floor(to_pixels(x0, viewport.x, viewport.width)));
    int right = int(std::ceil(to_pixels(x1, viewport.x, viewport.width)));
    int bottom = int(std::floor(to_pixels(y0, viewport.y, viewport.height)));
    int top = int(std::ceil(to_pixels(y1, viewport.y, viewport.height)));
    return {left, bottom, std::max(0, right - left), std::max(0, top - bottom)};
}

} // namespace

const char* skip_reason_text(SkipReason reason) {
    switch (reason) {
    case SkipReason::None:
        return nullptr;
    case SkipReason::Dark:
        return "dark";
    case SkipReason::OutsideView:
        return "outside the view";
    case SkipReason::OffScreen:
        return "off screen";
    case SkipReason::ReachesNothing:
        return "reaches nothing visible";
    case SkipReason::ReachesNoObject:
        return "reaches no object";
    }
    return nullptr;
}

RenderSettings settings_of(const Scene& scene) {
    RenderSettings settings;
    settings.quality = scene.quality;
    settings.attenuation_size = scene.attenuation_size;
    settings.antialias = scene.antialias;
    return settings;
}

bool samples_mipmaps(const RenderSettings& settings) {
    return settings.mipmaps && (settings.quality != Quality::Fast || settings.mipmaps_chosen);
}

int attenuation_texture_size(const RenderSettings& settings) {
    if (settings.attenuation_size > 0)
        return std::clamp(settings.attenuation_size, attenuation_size_min, attenuation_size_max);
    return 64; // every tier's default: 32 is within 1 dB of it, 16 is not
}

int tier_attenuation_size(const RenderSettings& settings) {
    return computes_attenuation(settings.quality) ? 0 : attenuation_texture_size(settings);
}

bool sphere_touches_box(const glm::dvec3& center, double radius, const glm::dvec3& min,
                        const glm::dvec3& max) {
    glm::dvec3 nearest = glm::clamp(center, min, max);
    glm::dvec3 d = nearest - center;
    return glm::dot(d, d) < radius * radius;
}

const std::vector<glm::vec3>& light_volume_triangles() {
    static const std::vector<glm::vec3> triangles = [] {
        // An icosahedron's 12 corners, its 20 faces split in 4 twice: 320 triangles,
        // within 1.5% of the sphere, so the pass marks few pixels past the radius.
        const double g = (1.0 + std::sqrt(5.0)) / 2.0;
        std::vector<glm::dvec3> corners = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                                           {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                                           {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
        const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                  {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                  {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                  {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
        std::vector<glm::dvec3> mesh;
        for (const auto& f : faces)
            for (int k : {0, 1, 2})
                mesh.push_back(glm::normalize(corners[std::size_t(f[k])]));
        for (int level = 0; level < 2; ++level) {
            std::vector<glm::dvec3> finer;
            for (std::size_t t = 0; t < mesh.size(); t += 3) {
                const glm::dvec3 a = mesh[t], b = mesh[t + 1], c = mesh[t + 2];
                const glm::dvec3 ab = glm::normalize(a + b), bc = glm::normalize(b + c),
                                 ca = glm::normalize(c + a);
                finer.insert(finer.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
            }
            mesh = std::move(finer);
        }
        // The corners lie on the sphere, the faces inside it: push every corner out
        // by the inverse of the nearest face's distance from the center.
        double nearest = 1.0;
        for (std::size_t t = 0; t < mesh.size(); t += 3) {
            const glm::dvec3 n =
                glm::normalize(glm::cross(mesh[t + 1] - mesh[t], mesh[t + 2] - mesh[t]));
            nearest = std::min(nearest, glm::dot(n, mesh[t]));
        }
        // A float's rounding must not bring a face back inside.
        const double scale = (1.0 + 1e-6) / nearest;
        std::vector<glm::vec3> out;
        out.reserve(mesh.size());
        for (const glm::dvec3& p : mesh)
            out.push_back(glm::vec3(p * scale));
        return out;
    }();
    return triangles;
}

bool near_plane_clear_of_shadow(const glm::dvec3& light, const glm::dvec3 (&near_corners)[4],
                                const glm::dvec3& min, const glm::dvec3& max) {
    const glm::dvec3 hull[5] = {light, near_corners[0], near_corners[1], near_corners[2],
                                near_corners[3]};
    // Separating planes among the faces of both convex shapes: the box's six...
    for (int axis = 0; axis < 3; ++axis) {
        bool below = true, above = true;
        for (const glm::dvec3& p : hull) {
            below = below && p[axis] < min[axis];
            above = above && p[axis] > max[axis];
        }
        if (below || above)
            return true;
    }
    // ... and the hull's: the near rectangle and the four triangles to the light.
    glm::dvec3 center(0.0);
    for (const glm::dvec3& p : hull)
        center += p / 5.0;
    auto separates = [&](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
        glm::dvec3 n = glm::cross(b - a, c - a);
        if (glm::dot(n, n) == 0.0)
            return false;
        if (glm::dot(n, center - a) > 0.0)
            n = -n; // out of the hull
        for (int k = 0; k < 8; ++k)
            if (glm::dot(n, box_corner(min, max, k) - a) <= 0.0)
                return false;
        return true;
    };
    if (separates(near_corners[0], near_corners[1], near_corners[2]))
        return true;
    for (int i = 0; i < 4; ++i)
        if (separates(light, near_corners[i], near_corners[(i + 1) % 4]))
            return true;
    return false;
}

bool shadow_volume_bounds(const glm::dvec3& light, double reach, const glm::dvec3& min,
                          const glm::dvec3& max, glm::dvec3* volume_min, glm::dvec3* volume_max) {
    const glm::dvec3 nearest = glm::clamp(light, min, max);
    const double distance = glm::length(nearest - light);
    if (!(distance > 0.0) || !std::isfinite(reach))
        return false;
    // Every point of the volume within reach lies on a ray from the light through the
    // box, at most reach / distance times as far as its point in the box: between a
    // box corner and that corner pushed out by the same factor (the hull of both).
    const double push = std::max(1.0, reach / distance);
    *volume_min = min;
    *volume_max = max;
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 pushed = light + (box_corner(min, max, k) - light) * push;
        *volume_min = glm::min(*volume_min, pushed);
        *volume_max = glm::max(*volume_max, pushed);
    }
    return true;
}

Scissor sphere_scissor(const glm::dvec3& center, double radius, const glm::dmat4& view,
                       const glm::dmat4& projection, double near, const Scissor& viewport) {
    glm::dvec3 c = glm::dvec3(view * glm::dvec4(center, 1.0));
    // The sphere reaches the near plane: its projection is unbounded.
    if (-c.z - radius <= near)
        return viewport;
    // Per screen axis, the two planes through the eye tangent to the sphere bound
    // its projection exactly: in the plane of that axis and the view direction,
    // the tangents from the eye leave at +-asin(r / d) around the direction of c.
    auto bounds = [&](double along, double scale, double shift, double& lo, double& hi) {
        double depth = -c.z;
        double d = std::sqrt(along * along + depth * depth);
        double center = std::atan2(along, depth), spread = std::asin(std::min(1.0, radius / d));
        lo = scale * std::tan(center - spread) - shift;
        hi = scale * std::tan(center + spread) - shift;
    };
    double x0, x1, y0, y1;
    bounds(c.x, projection[0][0], projection[2][0], x0, x1);
    bounds(c.y, projection[1][1], projection[2][1], y0, y1);
    return ndc_scissor(x0, x1, y0, y1, viewport);
}

SpotPyramid spot_pyramid(const LightState& spot, double reach) {
    SpotPyramid out;
    const glm::dmat4 view = spot_view(spot);
    const glm::dmat4 to_world = glm::inverse(view);
    const double tx = spot.tan_half_x, ty = spot.tan_half_y;
    out.corners[0] = spot.position;
    const double signs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int i = 0; i < 4; ++i)
        out.corners[i + 1] = glm::dvec3(
            to_world * glm::dvec4(signs[i][0] * tx * reach, signs[i][1] * ty * reach, -reach, 1.0));
    // In the spot's view space (looking down -z), then to world: plane . (view p).
    // The four sides, the far cut, and the plane through the apex across the axis:
    // alone, the sides do not reject a box behind the light, which each half-holds.
    const glm::dvec4 in_view[6] = {{-1, 0, -tx, 0}, {1, 0, -tx, 0},   {0, -1, -ty, 0},
                                   {0, 1, -ty, 0},  {0, 0, 1, reach}, {0, 0, -1, 0}};
    for (int i = 0; i < 6; ++i)
        out.planes[i] = glm::transpose(view) * in_view[i];
    return out;
}

bool pyramid_touches_box(const SpotPyramid& pyramid, const glm::dvec3& min, const glm::dvec3& max) {
    return box_in_frustum({std::begin(pyramid.planes), std::end(pyramid.planes)}, min, max);
}

Scissor pyramid_scissor(const SpotPyramid& pyramid, const glm::dmat4& view,
                        const glm::dmat4& projection, double near, const Scissor& viewport) {
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    for (const glm::dvec3& corner : pyramid.corners) {
        const glm::dvec4 v = view * glm::dvec4(corner, 1.0);
        // At or behind the near plane the projection is unbounded (the pyramid is
        // the hull of its corners only in front of the eye).
        if (!(-v.z > near) || !std::isfinite(v.z))
            return viewport;
        const glm::dvec4 c = projection * v;
        x0 = std::min(x0, c.x / c.w);
        x1 = std::max(x1, c.x / c.w);
        y0 = std::min(y0, c.y / c.w);
        y1 = std::max(y1, c.y / c.w);
    }
    return ndc_scissor(x0, x1, y0, y1, viewport);
}

CullData build_cull_data(const Scene& scene) {
    CullData cull;
    for (const Object& object : scene.objects) {
        CullData::PerObject out;
        const Mesh& mesh = scene.meshes[static_cast<std::size_t>(object.mesh)];
        out.model = object_transform(object);
        const glm::dmat4& model = out.model;
        // Mirrored transforms (negative scale on one or three axes) turn the
        // winding over: without this the object renders inside out, and a
        // triangle's front is on the other side of its plane.
        out.mirrored = glm::determinant(glm::dmat3(model)) < 0.0;
        const double handedness = out.mirrored ? -1.0 : 1.0;
        const WorldBox box = world_box(mesh, model);
        out.min = box.min;
        out.max = box.max;
        cull.scene_min = glm::min(cull.scene_min, box.min);
        cull.scene_max = glm::max(cull.scene_max, box.max);
        for (const Submesh& submesh : mesh.submeshes) {
            std::vector<Cluster> clusters;
            for (std::uint32_t t0 = 0; t0 * 3 < submesh.index_count; t0 += cluster_triangles) {
                Cluster cluster;
                std::uint32_t triangles = std::min(cluster_triangles, submesh.index_count / 3 - t0);
                cluster.range = {submesh.first_index + t0 * 3, triangles * 3};
                cluster.min = glm::dvec3(1e300);
                cluster.max = glm::dvec3(-1e300);
                cluster.flat = true;
                for (std::uint32_t t = 0; t < triangles; ++t) {
                    glm::dvec3 p[3];
                    for (int k = 0; k < 3; ++k) {
                        std::uint32_t index = mesh.indices[cluster.range.first + t * 3 + k];
                        p[k] = world_point(model, mesh.vertices[index].position);
                        cluster.min = glm::min(cluster.min, p[k]);
                        cluster.max = glm::max(cluster.max, p[k]);
                    }
                    glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]) * handedness;
                    double length = glm::length(n);
                    if (length <= 0.0)
                        continue; // degenerate: no plane of its own, draws nothing
                    n /= length;
                    double offset = glm::dot(n, p[0]);
                    if (glm::dot(cluster.normal, cluster.normal) == 0.0) {
                        cluster.normal = n;
                        cluster.offset = offset;
                    } else if (glm::dot(n, cluster.normal) < 1.0 - 1e-9 ||
                               std::abs(offset - cluster.offset) >
                                   1e-6 * (1.0 + std::abs(cluster.offset))) {
                        cluster.flat = false;
                    }
                }
                if (glm::dot(cluster.normal, cluster.normal) == 0.0)
                    cluster.flat = false;
                clusters.push_back(cluster);
            }
            out.submeshes.push_back(std::move(clusters));
        }
        cull.objects.push_back(std::move(out));
    }
    if (any_light_has_shadows(scene)) {
        std::vector<int> of_mesh(scene.meshes.size(), -1);
        for (std::size_t o = 0; o < scene.objects.size(); ++o) {
            if (!scene.objects[o].cast_shadows)
                continue;
            int& index = of_mesh[static_cast<std::size_t>(scene.objects[o].mesh)];
            if (index < 0) {
                index = int(cull.adjacency.size());
                const Mesh& mesh = scene.meshes[std::size_t(scene.objects[o].mesh)];
                cull.adjacency.push_back(build_edge_adjacency(mesh));
                cull.convex.push_back(convex_closed_shell(cull.adjacency.back(), mesh));
                cull.shells.push_back(caster_shells(mesh, cull.adjacency.back()));
            }
            cull.objects[o].adjacency = index;
        }
    }
    return cull;
}

LightFeatures light_features(const Material& m, const RenderToggles& t,
                             const RenderSettings& settings) {
    LightFeatures f;
    if (settings.economy) {
        f.normal = source_of(m.normal);
        f.diffuse = m.diffuse.is_texture() ? Source::Texture : Source::Constant;
        f.height = source_of(m.height);
        f.gloss = source_of(m.gloss);
    } else {
        // The tutorial's one program for everything: every map fetched, absent
        // ones bound as neutral 1x1 textures.
        f.normal = f.diffuse = f.height = f.gloss = Source::Texture;
    }
    if (!t.normal_maps)
        f.normal = Source::None;
    if (!t.parallax)
        f.height = Source::None;
    if (!t.specular)
        f.gloss = Source::None;
    f.attenuation = t.attenuation;
    f.quality = settings.quality;
    return f;
}

AmbientFeatures ambient_features(const Material& m, const RenderToggles& t,
                                 const RenderSettings& settings) {
    AmbientFeatures f;
    if (settings.economy) {
        f.diffuse = m.diffuse.is_texture() ? Source::Texture : Source::Constant;
        f.emissive = source_of(m.emissive);
    } else {
        f.diffuse = f.emissive = Source::Texture;
    }
    if (!t.emissive)
        f.emissive = Source::None;
    return f;
}

namespace {

// The volumes of the casters that can darken what the light pass draws. With the
// economy off, every caster's, with caps.
void plan_shadow_volumes(const Scene& scene, const CullData& cull, FramePlan& plan,
                         const std::vector<glm::dvec4>& frustum,
                         const glm::dvec3 (&near_corners)[4], bool economy, double reach,
                         LightPass& pass) {
    pass.shadows = true;
    const LightState& state = pass.state;
    const bool directional = state.type == LightType::Directional;
    // Off the surface of any caster it lies on (issue 19), as the reference casts it.
    const glm::dvec4 homogeneous = shadow_position(scene, plan.models, state);
    const glm::dvec3 light = directional ? state.position : glm::dvec3(homogeneous);
    // The reach is the light's, around its own position: around the shadows' one, it
    // grows by the move.
    if (!directional)
        reach += glm::length(light - state.position);
    // A spot's reach is a depth along its axis: its pyramid's far corners are farther.
    if (state.type == LightType::Spot)
        reach *= std::sqrt(1.0 + state.tan_half_x * state.tan_half_x +
                           state.tan_half_y * state.tan_half_y);
    std::vector<ShadowCaster> casters;
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
        const CullData::PerObject& object = cull.objects[o];
        if (object.adjacency < 0)
            continue; // casts no shadow
        // A directional light reaches every caster, and its volumes are not bounded.
        if (economy && !directional) {
            // Beyond the light's reach a caster's shadow falls where the light is zero.
            if (!sphere_touches_box(light, reach, object.min, object.max))
                continue;
            glm::dvec3 min, max;
            if (shadow_volume_bounds(light, reach, object.min, object.max, &min, &max) &&
                !box_in_frustum(frustum, min, max))
                continue;
        }
        // Depth-pass is proven only for a light at a point, and only for a closed caster:
        // it leaves the caps out because an eye ray meets a closed caster's surface, whose
        // depth the ambient pass laid, before or at its near cap. A sheet seen from
        // behind is culled there and lays none, so its cap would go uncounted.
        const EdgeAdjacency& adjacency = cull.adjacency[std::size_t(object.adjacency)];
        ShadowCaster caster;
        caster.object = int(o);
        caster.depth_fail =
            !economy || directional || volume_shape(adjacency) == VolumeShape::Sheet ||
            !near_plane_clear_of_shadow(light, near_corners, object.min, object.max);
        caster.object_light = glm::inverse(object.model) * homogeneous;
        caster.eye = glm::dvec3(glm::inverse(object.model) * glm::dvec4(plan.eye, 1.0));
        casters.push_back(caster);
    }
    append_shadow_volumes(scene, cull, casters, plan, pass);
}

} // namespace

namespace {

// What a light reaches: a spot's pyramid cut at its reach, a point light's sphere, or
// everything (a directional light; a light without attenuation, in front of it).
struct LightReach {
    bool spot = false, directional = false, bounded_pyramid = false;
    double reach = HUGE_VAL;
    glm::dvec3 position{0.0};
    SpotPyramid pyramid;

    LightReach(const LightState& light, const RenderToggles& toggles)
        : spot(light.type == LightType::Spot), directional(light.type == LightType::Directional),
          reach(toggles.attenuation && !directional ? light.radius : HUGE_VAL),
          position(light.position) {
        bounded_pyramid = spot && std::isfinite(reach);
        if (bounded_pyramid)
            pyramid = spot_pyramid(light, reach);
    }
    bool touches(const glm::dvec3& min, const glm::dvec3& max) const {
        if (directional || (spot && !bounded_pyramid))
            return true;
        if (spot)
            return pyramid_touches_box(pyramid, min, max);
        return sphere_touches_box(position, reach, min, max);
    }
};

void plan_ambient(const Scene& scene, const CullData& cull, const RenderSettings& settings,
                  const RenderToggles& toggles, TextureBinding engine_textures, FramePlan& plan) {
    plan.models.reserve(scene.objects.size());
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
        const Object& object = scene.objects[o];
        const Mesh& mesh = scene.meshes[static_cast<std::size_t>(object.mesh)];
        plan.models.push_back(cull.objects[o].model);
        const bool mirrored = cull.objects[o].mirrored;
        for (std::size_t s = 0; s < mesh.submeshes.size(); ++s) {
            int material = object.submesh_materials[s];
            const Material& m = scene.materials[static_cast<std::size_t>(material)];
            const Submesh& submesh = mesh.submeshes[s];
            AmbientFeatures features = ambient_features(m, toggles, settings);
            features.vertex_colors = mesh.has_colors();
            plan.ambient.push_back({int(o),
                                    int(s),
                                    material,
                                    features,
                                    engine_textures,
                                    {submesh.first_index, submesh.index_count},
                                    mirrored,
                                    m.polygon_offset});
        }
    }
}

// Whether a point light's or spot's sphere touches some object's box; a directional
// light reaches everything.
bool reaches_any_object(const LightState& light, const CullData& cull) {
    if (light.type == LightType::Directional)
        return true;
    return std::any_of(cull.objects.begin(), cull.objects.end(), [&](const auto& o) {
        return sphere_touches_box(light.position, light.radius, o.min, o.max);
    });
}

// The economy's verdict on a light before its interactions: dark, outside the view or
// off screen, and otherwise its scissor.
void cull_light(const LightReach& reach, const std::vector<glm::dvec4>& frustum, double near,
                const FramePlan& plan, LightPass& pass) {
    const LightState& light = pass.state;
    if (pass.dark) {
        pass.skip = SkipReason::Dark;
    } else if (reach.bounded_pyramid) {
        // Outside the view when all its corners are beyond one plane of it.
        for (const glm::dvec4& plane : frustum)
            if (std::all_of(std::begin(reach.pyramid.corners), std::end(reach.pyramid.corners),
                            [&](const glm::dvec3& q) {
                                return glm::dot(glm::dvec3(plane), q) + plane.w < 0.0;
                            }))
                pass.skip = SkipReason::OutsideView;
        if (pass.skip == SkipReason::None) {
            pass.scissor =
                pyramid_scissor(reach.pyramid, plan.view, plan.projection, near, plan.viewport);
            if (pass.scissor.area() == 0)
                pass.skip = SkipReason::OffScreen;
        }
    } else if (!reach.spot && !reach.directional) {
        if (!sphere_in_frustum(frustum, light.position, reach.reach))
            pass.skip = SkipReason::OutsideView;
        else {
            pass.scissor = sphere_scissor(light.position, reach.reach, plan.view, plan.projection,
                                          near, plan.viewport);
            if (pass.scissor.area() == 0)
                pass.skip = SkipReason::OffScreen;
        }
    }
}

// Whether plan_light_volume's "auto" rule decides the light's volume, by whether a
// drawn cluster reaches past the sphere's depth (point lights with the economy).
bool volume_by_depth(const RenderSettings& settings, const LightReach& reach) {
    return settings.economy && settings.light_volumes == RenderSettings::LightVolumes::Auto &&
           !reach.spot && std::isfinite(reach.reach);
}

// Whether the box reaches nearer to the eye or farther from it than the sphere does.
bool past_sphere_depth(const glm::dmat4& view, const glm::dvec3& min, const glm::dvec3& max,
                       const glm::dvec3& center, double radius) {
    const glm::dvec3 axis(view[0][2], view[1][2], view[2][2]); // the view's depth row
    const double box_depth = glm::dot(axis, 0.5 * (min + max));
    const double box_extent = glm::dot(glm::abs(axis), 0.5 * (max - min));
    const double sphere_depth = glm::dot(axis, center);
    return box_depth - box_extent < sphere_depth - radius ||
           box_depth + box_extent > sphere_depth + radius;
}

// The light on the ambient draw's surface: its program and the clusters it reaches
// and faces (with the economy); no ranges when it reaches none.
Interaction interaction_of(const Scene& scene, const CullData& cull, const RenderSettings& settings,
                           const RenderToggles& toggles, TextureBinding engine_textures,
                           const FramePlan& plan, const LightReach& reach, const LightState& light,
                           const AmbientDraw& d) {
    const Material& m = scene.materials[std::size_t(d.material)];
    Interaction interaction;
    interaction.object = d.object;
    interaction.submesh = d.submesh;
    interaction.material = d.material;
    interaction.mirrored = d.mirrored;
    interaction.toward_eye = d.toward_eye;
    if (m.has_program) {
        interaction.program = CustomLightProgram{d.material};
        interaction.textures = TextureBinding::EveryUnit;
        const glm::dmat4& model = plan.models[std::size_t(d.object)];
        const glm::dvec3 p = glm::dvec3(glm::inverse(model) * glm::dvec4(light.position, 1.0));
        const double scale = std::cbrt(std::abs(glm::determinant(glm::dmat3(model))));
        interaction.object_light = glm::dvec4(p, 0.5 * scale / light.radius);
    } else {
        LightFeatures features = light_features(m, toggles, settings);
        features.light = light.type;
        features.attenuation = features.attenuation && !reach.directional;
        features.vertex_colors = d.features.vertex_colors; // the mesh's, as in the ambient pass
        interaction.program = features;
        interaction.textures = engine_textures;
    }
    const bool economy = settings.economy;
    const bool by_depth = volume_by_depth(settings, reach); // else nobody asks
    for (const Cluster& cluster :
         cull.objects[std::size_t(d.object)].submeshes[std::size_t(d.submesh)]) {
        if (economy && settings.cull_clusters) {
            if (!reach.touches(cluster.min, cluster.max))
                continue;
            if (cluster.flat) {
                // Behind the plane the programs' side gate lights nothing (exactly,
                // where the vertex normals are the plane's); beyond the radius from it,
                // a point light reaches nothing (a spot's reach is a depth, not this).
                double side = reach.directional
                                  ? -glm::dot(cluster.normal, light.direction)
                                  : glm::dot(cluster.normal, light.position) - cluster.offset;
                if (side <= 0.0 || (!reach.spot && side >= reach.reach))
                    continue;
            }
        }
        interaction.past_sphere_depth =
            interaction.past_sphere_depth ||
            (by_depth &&
             past_sphere_depth(plan.view, cluster.min, cluster.max, light.position, reach.reach));
        if (!interaction.ranges.empty() &&
            interaction.ranges.back().first + interaction.ranges.back().count ==
                cluster.range.first)
            interaction.ranges.back().count += cluster.range.count;
        else
            interaction.ranges.push_back(cluster.range);
    }
    return interaction;
}

// Point lights only: a spot lights its pyramid, which reaches past the sphere of its
// radius at the corners, and a directional light reaches everything.
// Auto also leaves the volume out where every cluster the pass draws lies within the
// sphere's depth from the eye: then what the scissor holds outside the sphere is only
// the corners around its disc (at most 21% of a plane seen face-on), which on llvmpipe
// the volume's stencil clear and two draws cost more than they save (the tutorial's
// quad under its lamp: 16% of the frame; 64 small lamps over it: the frame 2.8 times).
// Surfaces that reach in front of or behind the sphere (a floor seen at a grazing
// angle, a wall behind the light) are where it pays.
void plan_light_volume(const RenderSettings& settings, const LightReach& reach,
                       bool draws_past_depth, LightPass& pass) {
    if (pass.skip != SkipReason::None || !settings.economy || reach.spot ||
        !std::isfinite(reach.reach))
        return;
    using LV = RenderSettings::LightVolumes;
    pass.light_volume =
        settings.light_volumes == LV::On || (volume_by_depth(settings, reach) && draws_past_depth &&
                                             pass.scissor.area() >= light_volume_min_area);
    // The radius itself. Linear filtering of the attenuation texture lights a little
    // past it (up to a texel's diagonal beyond the last texel inside, 5% of the radius
    // at 64^3), light the exact equation and the reference do not have: the volume cuts
    // it, which brings the frame closer to the reference and shades 13% fewer fragments
    // on the hall than a volume holding it.
    pass.light_volume_radius = reach.reach;
}

// Reversed depth where the camera's far / near needs it (reversed_depth_min_ratio),
// or as the settings force.
DepthPlan plan_depth(const RenderSettings& settings, const CameraState& camera, double aspect) {
    using RD = RenderSettings::ReversedDepth;
    const bool reversed = settings.reversed_depth == RD::On ||
                          (settings.reversed_depth == RD::Auto && needs_reversed_depth(camera));
    DepthPlan depth;
    depth.range = reversed ? DepthRange::Reversed : DepthRange::Standard;
    depth.projection = drawing_projection(camera, aspect, depth.range);
    depth.clear = far_plane_depth(camera, depth.range);
    return depth;
}

// The distance from `from` to the farthest corner of the scene's bounds (0 for a
// scene without objects).
double farthest_reach(const glm::dvec3& from, const CullData& cull) {
    double reach = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec3 c(corner & 1 ? cull.scene_max.x : cull.scene_min.x,
                           corner & 2 ? cull.scene_max.y : cull.scene_min.y,
                           corner & 4 ? cull.scene_max.z : cull.scene_min.z);
        reach = std::max(reach, glm::length(c - from));
    }
    return reach;
}

// The factor of the vectors to the surfaces the light vertex program hands over:
// 0.5 / radius (in radii, as the attenuation), unless the radius is larger than the
// scene's farthest reach from where they start (a radius or far plane of 1e16 in a
// 10 m room), where it would shrink them under the fragment program's normalization
// guard; then 0.5 / that reach, which keeps them at most half a unit long.
double vector_scale(double radius, double reach) {
    const bool known = reach > 0.0 && std::isfinite(reach);
    return 0.5 / (known ? std::min(radius, reach) : radius);
}

} // namespace

bool needs_reversed_depth(const CameraState& camera) {
    return camera.far / camera.near > reversed_depth_min_ratio;
}

FramePlan plan_frame(const Scene& scene, const CullData& cull, const RenderSettings& settings,
                     const FrameView& view, const RenderToggles& toggles) {
    FramePlan plan;
    double aspect = view.height > 0 ? double(view.width) / view.height : 1.0;
    plan.projection = projection_matrix(view.camera, aspect);
    plan.view = view_matrix(view.camera);
    plan.depth = plan_depth(settings, view.camera, aspect);
    plan.eye = view.camera.position;
    plan.viewport = {0, 0, view.width, view.height};
    plan.markers = toggles.light_markers;
    plan.count_fragments = view.count_fragments;
    const std::vector<glm::dvec4> frustum = frustum_planes(plan.projection * plan.view);
    const bool economy = settings.economy;
    // Without the economy every draw uses the one full program (see light_features).
    const TextureBinding engine_textures =
        economy ? TextureBinding::MaterialTextures : TextureBinding::EveryUnit;

    glm::dvec3 near_corners[4];
    {
        const glm::dmat4 to_world = glm::inverse(plan.projection * plan.view);
        const double ndc[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (int i = 0; i < 4; ++i) {
            const glm::dvec4 p = to_world * glm::dvec4(ndc[i][0], ndc[i][1], -1.0, 1.0);
            near_corners[i] = glm::dvec3(p) / p.w;
        }
    }
    plan_ambient(scene, cull, settings, toggles, engine_textures, plan);

    // The eye's vector scale differs between lights only by their radii.
    const double eye_reach = farthest_reach(view.camera.position, cull);
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
        LightPass pass;
        pass.light = int(l);
        pass.state = light_at(scene.lights[l], view.time);
        pass.scissor = plan.viewport;
        // A directional light has no radius: the far plane scales its eye vector
        // (the vertex program's 0.5 / radius), which only needs the scene's scale.
        if (pass.state.type == LightType::Directional)
            pass.state.radius = view.camera.far;
        const LightState& light = pass.state;
        const bool directional = light.type == LightType::Directional;
        const double light_reach = directional ? 0.0 : farthest_reach(light.position, cull);
        pass.vector_scale =
            glm::vec4(directional ? 1.0f : float(vector_scale(light.radius, light_reach)),
                      float(vector_scale(light.radius, eye_reach)), 0.0f, 0.0f);
        const LightReach reach(light, toggles);
        const glm::dvec3 shine = light.color * light.intensity;
        pass.dark = std::max({shine.r, shine.g, shine.b}) <= 0.0;
        if (economy && !pass.dark && !reaches_any_object(light, cull))
            pass.skip = SkipReason::ReachesNoObject;
        else if (economy)
            cull_light(reach, frustum, view.camera.near, plan, pass);
        bool draws_past_depth = false;
        if (pass.skip == SkipReason::None) {
            // Last to first: see LightPass.
            for (auto it = plan.ambient.rbegin(); it != plan.ambient.rend(); ++it) {
                const CullData::PerObject& bounds = cull.objects[std::size_t(it->object)];
                if (economy && !reach.touches(bounds.min, bounds.max))
                    continue;
                Interaction interaction = interaction_of(scene, cull, settings, toggles,
                                                         engine_textures, plan, reach, light, *it);
                if (interaction.ranges.empty())
                    continue;
                draws_past_depth = draws_past_depth || interaction.past_sphere_depth;
                pass.interactions.push_back(std::move(interaction));
            }
            if (economy && pass.interactions.empty())
                pass.skip = SkipReason::ReachesNothing;
        }
        plan_light_volume(settings, reach, draws_past_depth, pass);
        if (pass.skip == SkipReason::None && toggles.shadows && scene.lights[l].shadows)
            plan_shadow_volumes(scene, cull, plan, frustum, near_corners, economy, reach.reach,
                                pass);
        plan.lights.push_back(std::move(pass));
    }
    return plan;
}

} // namespace lanterne
