// Deep shadows (issue 19): a light's shadow volumes, from the casters the front end
// kept, into the plan, counted in one batch when their depths fit the stencil's
// count, else in batches with folds between them, a mesh of several shells split
// into volumes that fit. Internal to the front end.
#pragma once

#include "frontend/plan.h"

#include <glm/glm.hpp>

#include <vector>

namespace lanterne {

// A caster whose volume a light pass draws, as the front end chose it.
struct ShadowCaster {
    int object = 0;
    bool depth_fail = true;
    glm::dvec4 object_light{0.0}; // ShadowVolumeDraw::object_light
    glm::dvec3 eye{0.0};          // the camera, in the caster's space
};

// Appends the casters' volumes to plan.shadow_vertices and pass.shadow_volumes, in
// order, and sets pass.shadow_folds, shadow_count_bits and shadow_overflows. A light
// whose volumes hold at most max_shadow_depth triangles, or whose bounds add up to at
// most that, gets one batch: every caster's whole volume, no fold.
void append_shadow_volumes(const Scene& scene, const CullData& cull,
                           const std::vector<ShadowCaster>& casters, FramePlan& plan,
                           LightPass& pass);

// The shells of a casting mesh, each its own mesh with its adjacency, when it has 2 to
// max_split_shells of them; nothing otherwise.
CullData::CasterShells caster_shells(const Mesh& mesh, const EdgeAdjacency& adjacency);

} // namespace lanterne
