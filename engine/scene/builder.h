// The one writer of a loaded scene's invariants, for the JSON loader's asset
// phase and for scenes built in code (engine/content's hall):
//   - every texture registered once per (path and the flags of Texture);
//   - meshes parallel to Scene::mesh_paths, in order of first use by the objects;
//   - every object's mesh, material, submesh materials and every slot's texture
//     in range, each object with one material per submesh of its mesh.
// Meshes arrive finished (tangent frames and bounds: load_obj and
// content::to_mesh compute them). A broken invariant is a bug in the caller,
// not bad input: it throws std::invalid_argument (add_*) or std::logic_error
// (finish), naming the object or index.
#pragma once

#include "scene/scene.h"
#include "scene/texture_registry.h"

#include <string>
#include <vector>

namespace lanterne {

class SceneBuilder {
  public:
    // Builds into `scene`, keeping what it already holds (the JSON loader's phase 1
    // result, whose textures and objects the builder then checks in finish()).
    explicit SceneBuilder(Scene& scene);

    // The texture's index; `added` tells whether it is new. Images are the caller's.
    int add_texture(const std::string& path, bool flip_green = false, bool from_height = false,
                    bool* added = nullptr);
    // The same for a texture with any of Texture's flags (its image is left empty).
    int add_texture(Texture wanted, bool* added = nullptr);
    int add_material(Material material);
    // The "default" material (0.8 gray diffuse) for submeshes without one, made on
    // first use.
    int default_material();
    // Appends a mesh under `path` (a file, or a "<generated ...>" name).
    int add_mesh(const std::string& path, Mesh mesh);
    // Fills the mesh phase 1 named at `index`.
    void set_mesh(int index, Mesh mesh);
    // Renumbers the meshes in the order the objects first use them, as finish()
    // requires, after add_mesh appended one that an earlier object draws (the loader's
    // copy of an OBJ with its MTL's UV transforms). Meshes no object draws follow.
    void order_meshes_by_first_use();
    // Appends an object; its mesh_path is set from its mesh. With a material
    // (>= 0), finish() gives every submesh that material.
    int add_object(Object object);
    void add_light(Light light);

    // Resolves submesh materials (an object with a material uses it for every
    // submesh; one without must have had them set, as the loader does from the
    // MTL file) and checks every invariant above.
    void finish();

  private:
    const Mesh& mesh_of(const Object& object, std::size_t index) const;

    Scene& scene_;
    TextureRegistry textures_;
    int default_material_ = -1;
};

} // namespace lanterne
