// Phase 2 of scene loading: the meshes, MTL materials, images and custom ARB
// program text that phase 1 named. Every failing asset is reported, under the scene
// file and the JSON pointer that named it.
#include "scene/framing.h"
#include "scene/json_reader.h"
#include "scene/scene.h"
#include "scene/scene_builder.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <tuple>

namespace lanterne {

namespace fs = std::filesystem;
using json_reader::child;

namespace {

Slot texture_slot(int texture) {
    Slot slot;
    slot.kind = Slot::Kind::Texture;
    slot.texture = texture;
    return slot;
}

Slot constant_slot(const glm::vec3& color) {
    Slot slot;
    slot.kind = Slot::Kind::Constant;
    slot.constant = color;
    return slot;
}

bool non_zero(const glm::vec3& v) {
    return v.x != 0.0f || v.y != 0.0f || v.z != 0.0f;
}

// The material an MTL entry describes, in the scene's terms; its textures are
// registered by (path, flip_green, from_height), so MTL conversion shares the
// images that JSON materials already use.
Material convert_mtl(const MtlMaterial& mtl, const std::string& name, SceneBuilder& builder,
                     const std::string& pointer, std::vector<std::string>& pointers) {
    Material m;
    m.name = name;
    auto texture = [&](const std::string& path, bool from_height = false) {
        bool added = false;
        int index = builder.add_texture(path, false, from_height, &added);
        if (added)
            pointers.push_back(pointer);
        return texture_slot(index);
    };
    m.diffuse = mtl.diffuse_map.empty() ? constant_slot(glm::max(mtl.diffuse, glm::vec3(0.0f)))
                                        : texture(mtl.diffuse_map);
    if (!mtl.normal_map.empty())
        m.normal = texture(mtl.normal_map);
    if (!mtl.specular_map.empty())
        m.gloss = texture(mtl.specular_map);
    else if (non_zero(mtl.specular))
        m.gloss = constant_slot(glm::max(mtl.specular, glm::vec3(0.0f)));
    if (!mtl.emissive_map.empty())
        m.emissive = texture(mtl.emissive_map);
    else if (non_zero(mtl.emissive))
        m.emissive = constant_slot(glm::max(mtl.emissive, glm::vec3(0.0f)));
    if (!mtl.height_map.empty()) {
        m.height = texture(mtl.height_map);
        if (mtl.normal_map.empty())
            m.normal = texture(mtl.height_map, true);
    }
    if (mtl.shininess > 0.0f && std::isfinite(mtl.shininess))
        m.specular_power = mtl.shininess;
    return m;
}

bool read_text(const std::string& path, std::string& out, std::string& error) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        error = "it is a directory";
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        error = std::strerror(errno);
        return false;
    }
    out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) {
        error = "read error";
        return false;
    }
    return true;
}

} // namespace

void load_scene_assets(Scene& scene, Diagnostics& diag) {
    // Where phase 1 found each texture and mesh: failing files are reported there.
    std::vector<std::string> texture_pointers(scene.textures.size());
    for (std::size_t t = 0; t < scene.textures.size(); ++t)
        texture_pointers[t] = scene.textures[t].json_path;
    std::vector<std::string> mesh_pointers = scene.mesh_json_paths;
    mesh_pointers.resize(scene.mesh_paths.size());
    scene.meshes.assign(scene.mesh_paths.size(), Mesh{});
    SceneBuilder builder(scene);
    std::vector<std::vector<MtlMaterial>> mtl(scene.mesh_paths.size());
    for (std::size_t i = 0; i < scene.mesh_paths.size(); ++i) {
        ObjModel model;
        if (load_obj(scene.mesh_paths[i], scene.file, mesh_pointers[i], model, diag)) {
            builder.set_mesh(static_cast<int>(i), std::move(model.mesh));
            mtl[i] = std::move(model.materials);
        }
    }

    // Materials from MTL files, once per mesh, for the objects that name none, in
    // the order the objects first need them (the builder resolves the others).
    std::vector<std::vector<int>> mtl_to_material(scene.mesh_paths.size());
    std::vector<bool> converted(scene.mesh_paths.size(), false);
    for (Object& object : scene.objects) {
        object.submesh_materials.clear();
        if (object.material >= 0 || object.mesh < 0 ||
            static_cast<std::size_t>(object.mesh) >= scene.meshes.size())
            continue;
        std::size_t mesh = static_cast<std::size_t>(object.mesh);
        const Mesh& m = scene.meshes[mesh];
        if (!converted[mesh]) {
            converted[mesh] = true;
            std::string stem = fs::path(scene.mesh_paths[mesh]).stem().string();
            for (const MtlMaterial& entry : mtl[mesh])
                mtl_to_material[mesh].push_back(
                    builder.add_material(convert_mtl(entry, stem + "/" + entry.name, builder,
                                                     mesh_pointers[mesh], texture_pointers)));
        }
        for (const Submesh& submesh : m.submeshes) {
            int index = submesh.mtl_material;
            if (index >= 0 && static_cast<std::size_t>(index) < mtl_to_material[mesh].size())
                object.submesh_materials.push_back(
                    mtl_to_material[mesh][static_cast<std::size_t>(index)]);
            else
                object.submesh_materials.push_back(builder.default_material());
        }
    }
    builder.finish();

    // Every texture; each file is read once (a height map and the normal map derived
    // from it share the file, and a failure is reported once).
    texture_pointers.resize(scene.textures.size());
    // Only the textures of materials some object draws are decoded; the others
    // are only checked to exist, so a typo still shows but costs no memory.
    std::vector<bool> used(scene.textures.size(), false);
    for (const Object& object : scene.objects) {
        // The named material counts even when the mesh failed, so its images are checked.
        std::vector<int> materials = object.submesh_materials;
        if (object.material >= 0)
            materials.push_back(object.material);
        for (int index : materials) {
            const Material& m = scene.materials[static_cast<std::size_t>(index)];
            for (const Slot* slot : {&m.diffuse, &m.normal, &m.height, &m.gloss, &m.emissive})
                if (slot->is_texture() && static_cast<std::size_t>(slot->texture) < used.size())
                    used[static_cast<std::size_t>(slot->texture)] = true;
        }
    }
    std::map<std::string, Image> files;
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        Texture& texture = scene.textures[i];
        if (!used[i]) {
            if (!std::ifstream(texture.path))
                diag.error(scene.file, texture_pointers[i],
                           "cannot read image " + json_reader::quote(texture.path) +
                               ": no such file or not readable");
            continue;
        }
        auto it = files.find(texture.path);
        if (it == files.end())
            it = files
                     .emplace(texture.path,
                              load_image(texture.path, scene.file, texture_pointers[i], diag))
                     .first;
        Image image = it->second;
        if (!image.empty()) {
            if (texture.depth)
                invert_colors(image);
            if (texture.flip_green)
                flip_green(image);
            if (texture.from_height)
                image = normal_map_from_height(image);
        }
        texture.image = std::move(image);
    }

    // Custom light-pass programs.
    for (Material& m : scene.materials) {
        if (!m.has_program)
            continue;
        std::string base = child(m.json_path, "program");
        std::string error;
        if (!read_text(m.program.vertex_path, m.program.vertex_source, error))
            diag.error(scene.file, child(base, "vertex"),
                       "cannot read vertex program " + json_reader::quote(m.program.vertex_path) +
                           ": " + error);
        if (!read_text(m.program.fragment_path, m.program.fragment_source, error))
            diag.error(scene.file, child(base, "fragment"),
                       "cannot read fragment program " +
                           json_reader::quote(m.program.fragment_path) + ": " + error);
    }

    // Framed only once the meshes are in; a failed load has nothing worth framing.
    if (diag.empty())
        apply_default_view(scene, diag);
}

Scene load_scene(const std::string& path, Diagnostics& diag) {
    std::size_t before = diag.size();
    Scene scene = parse_scene(path, diag);
    if (diag.size() == before)
        load_scene_assets(scene, diag);
    return scene;
}

} // namespace lanterne
