#include "scene/builder.h"

#include <map>
#include <stdexcept>
#include <tuple>

namespace lanterne {

namespace {

std::string object_label(const Object& object, std::size_t index) {
    return "object " + std::to_string(index) + " (\"" + object.name + "\")";
}

} // namespace

SceneBuilder::SceneBuilder(Scene& scene) : scene_(scene), textures_(scene) {
    // A scene whose meshes are not loaded yet gets them through set_mesh.
    if (scene_.meshes.size() < scene_.mesh_paths.size())
        scene_.meshes.resize(scene_.mesh_paths.size());
}

int SceneBuilder::add_texture(const std::string& path, bool flip_green, bool from_height,
                              bool* added) {
    Texture wanted;
    wanted.path = path;
    wanted.flip_green = flip_green;
    wanted.from_height = from_height;
    return add_texture(std::move(wanted), added);
}

int SceneBuilder::add_texture(Texture wanted, bool* added) {
    wanted.image = Image{};
    return textures_.add(std::move(wanted), added);
}

int SceneBuilder::add_material(Material material) {
    scene_.materials.push_back(std::move(material));
    return static_cast<int>(scene_.materials.size()) - 1;
}

int SceneBuilder::default_material() {
    if (default_material_ < 0) {
        Material m;
        m.name = "default";
        m.diffuse.kind = Slot::Kind::Constant;
        m.diffuse.constant = glm::vec3(0.8f);
        default_material_ = add_material(std::move(m));
    }
    return default_material_;
}

int SceneBuilder::add_mesh(const std::string& path, Mesh mesh) {
    scene_.mesh_paths.push_back(path);
    scene_.meshes.push_back(std::move(mesh));
    return static_cast<int>(scene_.meshes.size()) - 1;
}

void SceneBuilder::set_mesh(int index, Mesh mesh) {
    if (index < 0 || static_cast<std::size_t>(index) >= scene_.meshes.size())
        throw std::invalid_argument("SceneBuilder::set_mesh: no mesh " + std::to_string(index));
    scene_.meshes[static_cast<std::size_t>(index)] = std::move(mesh);
}

void SceneBuilder::order_meshes_by_first_use() {
    const std::size_t count = scene_.meshes.size();
    std::vector<int> renumbered(count, -1);
    std::vector<std::size_t> order;
    for (const Object& object : scene_.objects)
        if (object.mesh >= 0 && std::size_t(object.mesh) < count &&
            renumbered[std::size_t(object.mesh)] < 0) {
            renumbered[std::size_t(object.mesh)] = int(order.size());
            order.push_back(std::size_t(object.mesh));
        }
    for (std::size_t m = 0; m < count; ++m)
        if (renumbered[m] < 0) {
            renumbered[m] = int(order.size());
            order.push_back(m);
        }
    scene_.mesh_sources.resize(count);
    std::vector<Mesh> meshes;
    std::vector<std::string> paths;
    std::vector<Provenance> sources;
    for (std::size_t m : order) {
        meshes.push_back(std::move(scene_.meshes[m]));
        paths.push_back(std::move(scene_.mesh_paths[m]));
        sources.push_back(std::move(scene_.mesh_sources[m]));
    }
    scene_.meshes = std::move(meshes);
    scene_.mesh_paths = std::move(paths);
    scene_.mesh_sources = std::move(sources);
    for (Object& object : scene_.objects)
        if (object.mesh >= 0 && std::size_t(object.mesh) < count)
            object.mesh = renumbered[std::size_t(object.mesh)];
}

int SceneBuilder::add_object(Object object) {
    const std::size_t index = scene_.objects.size();
    if (object.mesh < 0 || static_cast<std::size_t>(object.mesh) >= scene_.meshes.size())
        throw std::invalid_argument("SceneBuilder::add_object: " + object_label(object, index) +
                                    " names mesh " + std::to_string(object.mesh) + " of " +
                                    std::to_string(scene_.meshes.size()));
    if (object.material < -1 ||
        (object.material >= 0 &&
         static_cast<std::size_t>(object.material) >= scene_.materials.size()))
        throw std::invalid_argument("SceneBuilder::add_object: " + object_label(object, index) +
                                    " names material " + std::to_string(object.material) + " of " +
                                    std::to_string(scene_.materials.size()));
    object.mesh_path = scene_.mesh_paths[static_cast<std::size_t>(object.mesh)];
    scene_.objects.push_back(std::move(object));
    return static_cast<int>(index);
}

void SceneBuilder::add_light(Light light) {
    scene_.lights.push_back(std::move(light));
}

const Mesh& SceneBuilder::mesh_of(const Object& object, std::size_t index) const {
    if (object.mesh < 0 || static_cast<std::size_t>(object.mesh) >= scene_.meshes.size())
        throw std::logic_error("scene builder: " + object_label(object, index) + " names mesh " +
                               std::to_string(object.mesh) + " of " +
                               std::to_string(scene_.meshes.size()));
    return scene_.meshes[static_cast<std::size_t>(object.mesh)];
}

void SceneBuilder::finish() {
    auto fail = [](const std::string& what) { throw std::logic_error("scene builder: " + what); };
    const std::size_t materials = scene_.materials.size();
    if (scene_.meshes.size() != scene_.mesh_paths.size())
        fail(std::to_string(scene_.meshes.size()) + " meshes for " +
             std::to_string(scene_.mesh_paths.size()) + " mesh paths");

    std::size_t next_new_mesh = 0; // meshes in order of first use
    for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
        Object& object = scene_.objects[i];
        const Mesh& mesh = mesh_of(object, i);
        std::size_t m = static_cast<std::size_t>(object.mesh);
        if (m > next_new_mesh)
            fail(object_label(object, i) + " is the first to use mesh " + std::to_string(m) +
                 ", before mesh " + std::to_string(next_new_mesh));
        if (m == next_new_mesh)
            ++next_new_mesh;
        if (object.mesh_path != scene_.mesh_paths[m])
            fail(object_label(object, i) + " has mesh path \"" + object.mesh_path +
                 "\" for mesh \"" + scene_.mesh_paths[m] + "\"");
        if (object.material < -1 ||
            (object.material >= 0 && static_cast<std::size_t>(object.material) >= materials))
            fail(object_label(object, i) + " names material " + std::to_string(object.material) +
                 " of " + std::to_string(materials));
        if (object.material >= 0)
            object.submesh_materials.assign(mesh.submeshes.size(), object.material);
        if (object.submesh_materials.size() != mesh.submeshes.size())
            fail(object_label(object, i) + " has " +
                 std::to_string(object.submesh_materials.size()) + " submesh materials for " +
                 std::to_string(mesh.submeshes.size()) + " submeshes");
        for (int s : object.submesh_materials)
            if (s < 0 || static_cast<std::size_t>(s) >= scene_.materials.size())
                fail(object_label(object, i) + " has submesh material " + std::to_string(s) +
                     " of " + std::to_string(scene_.materials.size()));
    }

    for (const Mesh& mesh : scene_.meshes) {
        if (mesh.indices.size() % 3 != 0)
            fail("a mesh's index count is not a multiple of 3");
        for (std::uint32_t index : mesh.indices)
            if (index >= mesh.vertices.size())
                fail("a mesh's index is out of range");
        for (const Submesh& s : mesh.submeshes)
            if (static_cast<std::size_t>(s.first_index) + s.index_count > mesh.indices.size())
                fail("a submesh runs past its mesh's indices");
    }

    std::map<TextureRegistry::Key, std::size_t> seen;
    for (std::size_t t = 0; t < scene_.textures.size(); ++t) {
        const Texture& texture = scene_.textures[t];
        if (!seen.emplace(TextureRegistry::key_of(texture), t).second)
            fail("texture " + std::to_string(t) + " (\"" + texture.path +
                 "\") is registered twice");
    }
    for (const Material& material : scene_.materials)
        for (const Slot* slot : {&material.diffuse, &material.normal, &material.height,
                                 &material.gloss, &material.emissive})
            if (slot->is_texture() &&
                (slot->texture < 0 ||
                 static_cast<std::size_t>(slot->texture) >= scene_.textures.size()))
                fail("material \"" + material.name + "\" names texture " +
                     std::to_string(slot->texture) + " of " +
                     std::to_string(scene_.textures.size()));
}

} // namespace lanterne
