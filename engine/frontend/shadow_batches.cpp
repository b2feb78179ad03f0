#include "frontend/shadow_batches.h"

#include "geometry/shadow_depth.h"
#include "geometry/volume.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace lanterne {

namespace {

// Float rounding of a volume's coordinates, relative to their size: a triangle whose
// plane passes closer to the eye than this is edge-on to it (drop_edge_on_triangles).
constexpr double kEdgeOnTolerance = 2.5e-7;

// Whether the eye lies in the plane of the volume triangle `v` (three vertices, the
// caster's space) to the rounding of its coordinates: its points (w = 1) taken from
// the eye, its directions to infinity (w = 0) away from the light at `light`, or for a
// directional light (light.w = 0) the one direction -light. `eye_size`: |eye|.
bool edge_on_to_the_eye(const glm::vec4* v, const glm::dvec3& eye, double eye_size,
                        const glm::dvec4& light) {
    glm::dvec3 points[3], directions[3];
    int finite = 0, infinite = 0;
    double largest = 0.0; // the largest squared distance of a point from the eye
    for (int k = 0; k < 3; ++k) {
        const glm::dvec3 p(v[k]);
        if (v[k].w != 0.0f) {
            points[finite] = p - eye;
            largest = std::max(largest, glm::dot(points[finite], points[finite]));
            ++finite;
        } else {
            directions[infinite++] = light.w == 0.0 ? -glm::dvec3(light) : p - glm::dvec3(light);
        }
    }
    if (finite == 0)
        return false; // a far cap, wholly at infinity
    const glm::dvec3 normal = finite == 3 ? glm::cross(points[1] - points[0], points[2] - points[0])
                              : finite == 2 ? glm::cross(points[1] - points[0], directions[0])
                                            : glm::cross(directions[0], directions[1]);
    // |normal . p| / |normal|, the eye's distance from the plane, against the size of
    // the coordinates (squared: one root a triangle).
    const double distance = glm::dot(normal, points[0]);
    const double size = kEdgeOnTolerance * (std::sqrt(largest) + eye_size);
    return distance * distance <= size * size * glm::dot(normal, normal) &&
           glm::dot(normal, normal) > 0.0; // a degenerate one covers nothing either way
}

// Leaves out the triangles of the volume at `first` (its caps then its sides) whose
// plane holds the eye: the camera on a caster's vertex or edge, or in the plane of one
// of its faces. Exactly edge-on, a triangle covers no pixel center and counts
// nothing; rasterized, rounding makes it a sliver whose depths scatter in front of
// and behind the surfaces, false counts along a line. Keeps the order: caps first.
void drop_edge_on_triangles(std::vector<glm::vec4>& vertices, ShadowVolumeDraw& draw,
                            const glm::dvec3& eye, const glm::dvec4& light) {
    const double eye_size = glm::length(eye);
    std::uint32_t kept = draw.first, kept_caps = 0;
    for (std::uint32_t t = draw.first; t < std::uint32_t(vertices.size()); t += 3) {
        if (edge_on_to_the_eye(&vertices[t], eye, eye_size, light))
            continue;
        std::copy_n(vertices.begin() + t, 3, vertices.begin() + kept);
        kept += 3;
        kept_caps += t < draw.first + draw.cap_vertices ? 3 : 0;
    }
    vertices.resize(kept);
    draw.cap_vertices = kept_caps;
}

// A part of a caster's volume: the whole mesh, or one of its shells.
struct VolumePart {
    const EdgeAdjacency* adjacency;
    const Mesh* mesh;
};

// One volume of `parts` of the caster into the plan's vertices: every part's caps,
// then every part's sides, as a ShadowVolumeDraw lays them out.
ShadowVolumeDraw append_volume(const ShadowCaster& caster, const CullData& cull,
                               const std::vector<VolumePart>& parts, std::uint32_t depth,
                               FramePlan& plan) {
    ShadowVolumeDraw draw;
    draw.object = caster.object;
    draw.mirrored = cull.objects[std::size_t(caster.object)].mirrored;
    draw.depth_fail = caster.depth_fail;
    draw.object_light = caster.object_light;
    draw.depth = depth;
    draw.first = std::uint32_t(plan.shadow_vertices.size());
    const glm::vec4 light(caster.object_light);
    if (parts.size() == 1) {
        const ShadowVolumeCounts counts = append_shadow_volume(
            *parts[0].adjacency, *parts[0].mesh, light, caster.depth_fail, plan.shadow_vertices);
        draw.cap_vertices = 3 * counts.cap_triangles;
    } else {
        std::vector<glm::vec4> sides, part;
        for (const VolumePart& p : parts) {
            part.clear();
            const ShadowVolumeCounts counts =
                append_shadow_volume(*p.adjacency, *p.mesh, light, caster.depth_fail, part);
            const std::size_t caps = 3 * std::size_t(counts.cap_triangles);
            plan.shadow_vertices.insert(plan.shadow_vertices.end(), part.begin(),
                                        part.begin() + std::ptrdiff_t(caps));
            sides.insert(sides.end(), part.begin() + std::ptrdiff_t(caps), part.end());
            draw.cap_vertices += std::uint32_t(caps);
        }
        plan.shadow_vertices.insert(plan.shadow_vertices.end(), sides.begin(), sides.end());
    }
    drop_edge_on_triangles(plan.shadow_vertices, draw, caster.eye, caster.object_light);
    draw.count = std::uint32_t(plan.shadow_vertices.size()) - draw.first;
    return draw;
}

// Batches of at most max_batch_depth layers, in the order the volumes come.
class Batcher {
  public:
    explicit Batcher(LightPass& pass) : pass_(pass) {
        pass.shadow_count_bits = stencil_bits::batch_count;
    }
    void add(const ShadowVolumeDraw& draw) {
        if (draw.count == 0)
            return; // nothing to draw, no layer
        if (in_batch_ > 0 && in_batch_ + draw.depth > max_batch_depth) {
            pass_.shadow_folds.push_back(std::uint32_t(pass_.shadow_volumes.size()));
            in_batch_ = 0;
        }
        // A volume deeper than a batch is alone in its own, and overflows.
        if (draw.depth > max_batch_depth)
            pass_.shadow_overflows.push_back({draw.object, draw.depth, ""});
        in_batch_ += draw.depth;
        pass_.shadow_volumes.push_back(draw);
    }

  private:
    LightPass& pass_;
    std::uint32_t in_batch_ = 0;
};

// A caster too deep for a batch, split into runs of its shells that fit; a shell too
// deep alone overflows.
void add_split_volume(const ShadowCaster& caster, const CullData& cull,
                      const CullData::CasterShells& shells, FramePlan& plan, Batcher& batcher) {
    const glm::vec4 light(caster.object_light);
    std::vector<VolumePart> group;
    std::uint32_t depth = 0;
    auto flush = [&] {
        if (!group.empty())
            batcher.add(append_volume(caster, cull, group, depth, plan));
        group.clear();
        depth = 0;
    };
    for (std::size_t s = 0; s < shells.meshes.size(); ++s) {
        const Mesh& mesh = shells.meshes[s];
        const std::uint32_t shell_depth =
            shells.convex[s] ? 1u
                             : std::min(std::uint32_t(mesh.triangle_count()),
                                        shadow_depth_bound(shells.adjacency[s], mesh, light));
        if (shell_depth == 0)
            continue; // an empty volume
        if (depth + shell_depth > max_batch_depth)
            flush();
        group.push_back({&shells.adjacency[s], &mesh});
        depth += shell_depth;
    }
    flush();
}

} // namespace

void append_shadow_volumes(const Scene& scene, const CullData& cull,
                           const std::vector<ShadowCaster>& casters, FramePlan& plan,
                           LightPass& pass) {
    auto whole = [&](const ShadowCaster& c) {
        const int index = cull.objects[std::size_t(c.object)].adjacency;
        const Mesh& mesh = scene.meshes[std::size_t(scene.objects[std::size_t(c.object)].mesh)];
        return VolumePart{&cull.adjacency[std::size_t(index)], &mesh};
    };
    // Known at load: a convex caster is one layer deep, and a ray crosses each cap
    // of another once at most, so its triangles bound its layers.
    auto convex = [&](const ShadowCaster& c) {
        return cull.convex[std::size_t(cull.objects[std::size_t(c.object)].adjacency)] != 0;
    };
    std::vector<std::uint32_t> depth;
    std::uint64_t total = 0;
    for (const ShadowCaster& c : casters) {
        depth.push_back(convex(c) ? 1u : std::uint32_t(whole(c).mesh->triangle_count()));
        total += depth.back();
    }
    if (total > max_shadow_depth) {
        total = 0;
        for (std::size_t i = 0; i < casters.size(); ++i) {
            const VolumePart part = whole(casters[i]);
            if (!convex(casters[i]))
                depth[i] =
                    std::min(depth[i], shadow_depth_bound(*part.adjacency, *part.mesh,
                                                          glm::vec4(casters[i].object_light)));
            total += depth[i];
        }
    }
    if (total <= max_shadow_depth) {
        for (std::size_t i = 0; i < casters.size(); ++i) {
            const ShadowVolumeDraw draw =
                append_volume(casters[i], cull, {whole(casters[i])}, depth[i], plan);
            if (draw.count > 0)
                pass.shadow_volumes.push_back(draw);
        }
        return;
    }
    Batcher batcher(pass);
    for (std::size_t i = 0; i < casters.size(); ++i) {
        const ShadowCaster& c = casters[i];
        const int index = cull.objects[std::size_t(c.object)].adjacency;
        const CullData::CasterShells& shells = cull.shells[std::size_t(index)];
        if (depth[i] > max_batch_depth && !shells.meshes.empty()) {
            add_split_volume(c, cull, shells, plan, batcher);
            continue;
        }
        batcher.add(append_volume(c, cull, {whole(c)}, depth[i], plan));
    }
}

void shadow_overflow_warnings(const Scene& scene, const FrameStats& stats, Diagnostics& diag) {
    for (const LightStats& light : stats.lights) {
        // One warning per caster, with its deepest part.
        std::vector<ShadowOverflow> casters;
        for (const ShadowOverflow& o : light.shadow_overflows) {
            auto same = std::find_if(casters.begin(), casters.end(),
                                     [&](const ShadowOverflow& c) { return c.object == o.object; });
            if (same == casters.end())
                casters.push_back(o);
            else
                same->depth = std::max(same->depth, o.depth);
        }
        for (const ShadowOverflow& o : casters) {
            const Object& object = scene.objects[std::size_t(o.object)];
            const std::string file = object.where.file.empty() ? scene.file : object.where.file;
            const std::string pointer = object.where.pointer.empty()
                                            ? "/objects/" + std::to_string(o.object)
                                            : object.where.pointer;
            diag.warning(file, pointer,
                         "the shadow of light \"" + light.name + "\" may lie in up to " +
                             std::to_string(o.depth) + " layers of \"" + object.name +
                             "\" over one pixel, more than the stencil counts at once (" +
                             std::to_string(max_batch_depth) +
                             "): where a multiple of 64 of them overlap, the light shows "
                             "through; make it of separate parts (each connected part is "
                             "counted on its own, up to " +
                             std::to_string(max_split_shells) + " parts)");
        }
    }
}

CullData::CasterShells caster_shells(const Mesh& mesh, const EdgeAdjacency& adjacency) {
    CullData::CasterShells out;
    const MeshShells shells = mesh_shells(adjacency, mesh);
    if (shells.count() < 2 || shells.count() > max_split_shells)
        return out;
    for (std::size_t s = 0; s < shells.count(); ++s) {
        out.meshes.push_back(shell_mesh(mesh, shells, s));
        out.adjacency.push_back(build_edge_adjacency(out.meshes.back()));
        out.convex.push_back(convex_closed_shell(out.adjacency.back(), out.meshes.back()));
    }
    return out;
}

} // namespace lanterne
