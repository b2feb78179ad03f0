// Additions to a scene, loaded or built in code, through the SceneBuilder: each
// builds onto the scene and checks every invariant again (SceneBuilder::finish), so
// that a test cannot make a scene the engine forbids.
#pragma once

#include "scene/builder.h"
#include "scene/scene.h"

#include <type_traits>
#include <utility>
#include <vector>

namespace lanterne::test {

// Calls `add(builder)` with a builder onto `scene`, finishes it and returns what
// `add` returns.
template <typename Add> auto build_onto(Scene& scene, Add&& add) {
    SceneBuilder builder(scene);
    if constexpr (std::is_void_v<decltype(add(builder))>) {
        add(builder);
        builder.finish();
    } else {
        auto result = add(builder);
        builder.finish();
        return result;
    }
}

inline int add_material(Scene& scene, Material material) {
    return build_onto(scene, [&](SceneBuilder& b) { return b.add_material(std::move(material)); });
}

inline int add_object(Scene& scene, Object object) {
    return build_onto(scene, [&](SceneBuilder& b) { return b.add_object(std::move(object)); });
}

inline void add_light(Scene& scene, Light light) {
    build_onto(scene, [&](SceneBuilder& b) { b.add_light(std::move(light)); });
}

// The scene's lights, in this order, instead of those it has.
inline void replace_lights(Scene& scene, std::vector<Light> lights) {
    scene.lights.clear();
    build_onto(scene, [&](SceneBuilder& b) {
        for (Light& light : lights)
            b.add_light(std::move(light));
    });
}

} // namespace lanterne::test
