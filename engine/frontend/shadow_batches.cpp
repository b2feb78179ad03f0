#include "frontend/shadow_batches.h"

#include "geometry/shadow_depth.h"
#include "geometry/volume.h"

#include <algorithm>
#include <string>

namespace lanterne {

namespace {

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
