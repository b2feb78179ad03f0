// A scene of the quad of quad_mesh.h alone: a white constant material lit by the
// ambient light only, no lights, seen from z = 2 with 90 degrees of view (its right
// edge crosses column 3 of a 5x5 image at x = 0.75). The edge tests of multisampling
// and of the reference's supersampling.
#pragma once

#include "scene/builder.h"
#include "support/quad_mesh.h"

namespace lanterne::test {

inline Scene ambient_quad_scene(float ambient, ColorEncoding output) {
    Scene scene;
    scene.ambient = glm::vec3(ambient);
    scene.color.output = output;
    SceneBuilder builder(scene);
    Material m;
    m.name = "white";
    m.diffuse.kind = Slot::Kind::Constant;
    m.diffuse.constant = {1.0f, 1.0f, 1.0f};
    Object object;
    object.name = "quad";
    object.mesh = builder.add_mesh("quad", quad_mesh());
    object.material = builder.add_material(m);
    builder.add_object(object);
    builder.finish();
    scene.lights.clear(); // the ambient alone
    scene.camera.position = {0.0, 0.0, 2.0};
    scene.camera.target = {0.0, 0.0, 0.0};
    scene.camera.fov_y_deg = 90.0;
    return scene;
}

} // namespace lanterne::test
