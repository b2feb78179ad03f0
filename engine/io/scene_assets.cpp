// Phase 2 of scene loading: the meshes, MTL materials, images and custom ARB
// program text that phase 1 named. Every failing asset is reported, under the scene
// file and the JSON pointer that named it.
#include "base/files.h"
#include "io/image_file.h"
#include "io/io.h"
#include "io/json_reader.h"
#include "io/obj.h"
#include "scene/builder.h"
#include "scene/color.h"
#include "scene/framing.h"
#include "scene/precision.h"
#include "scene/scene.h"
#include "scene/view_check.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace lanterne {

namespace fs = std::filesystem;
using json_reader::child;

namespace {

// framed_background moved to the nearest grey the scene's 8-bit output holds
// exactly (with its exposure and the clamp curve): 0.18 itself rounds, by 0.34 of
// a level in sRGB, on every background pixel, which held a framed model's error
// against the reference near 57.3 dB whatever the tier. Other curves keep 0.18.
double framed_background_of(const ColorPipeline& color) {
    if (color.tone != ToneCurve::Clamp)
        return framed_background;
    const double scale = exposure_scale(color.exposure_ev);
    const bool srgb = color.output == ColorEncoding::Srgb;
    const double shown = framed_background * scale;
    const double level = std::round((srgb ? linear_to_srgb(shown) : shown) * 255.0) / 255.0;
    return (srgb ? srgb_to_linear(level) : level) / scale;
}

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

// Images decoded once for the whole of phase 2, whoever needs one first: the MTL
// conversion reads a bump map's image to decide what it holds, and the texture
// loop then finds it decoded. Without `keep_images` (lanterne check) each image is
// freed as soon as it is decoded and only its size and mean color are kept.
class DecodedImages {
  public:
    explicit DecodedImages(const LoadOptions& options) : options_(options) {}
    // Nothing is decoded from now on; every image reads as fine and empty (the load
    // has failed already: its images are over the scene's budget).
    void skip_decoding() { skip_ = true; }
    // Whether the image at `path` decodes; `failure` says why not.
    bool decodes(const std::string& path, std::string* failure) {
        return entry(path, failure).failure.empty();
    }
    // Its mean color; zero when it does not decode.
    glm::vec4 mean(const std::string& path) {
        std::string failure;
        Entry& e = entry(path, &failure);
        return options_.keep_images ? mean_color(e.image) : e.mean;
    }
    // The image at `path`, a copy; empty, with `failure` saying why, when it cannot be
    // read. Without `keep_images`, its size and no pixels.
    Image get(const std::string& path, std::string* failure) { return entry(path, failure).image; }
    // The same, handing the image over: for its last user, so that no decoded image
    // is held twice (here and in a Texture) once phase 2 is done with it.
    Image take(const std::string& path, std::string* failure) {
        Image image = std::move(entry(path, failure).image);
        images_.erase(path);
        return image;
    }

  private:
    struct Entry {
        Image image;
        glm::vec4 mean{0.0f}; // without keep_images
        std::string failure;
    };
    Entry& entry(const std::string& path, std::string* failure) {
        auto it = images_.find(path);
        if (it == images_.end()) {
            Diagnostics diag;
            Entry loaded;
            if (!skip_)
                loaded.image =
                    load_image(path, "", "", diag, options_.confinement, options_.max_image_pixels);
            if (!diag.empty())
                loaded.failure = diag.items()[0].message;
            if (!options_.keep_images) {
                loaded.mean = mean_color(loaded.image);
                loaded.image = Image{loaded.image.width, loaded.image.height, {}};
            }
            it = images_.emplace(path, std::move(loaded)).first;
        }
        *failure = it->second.failure;
        return it->second;
    }
    std::map<std::string, Entry> images_;
    const LoadOptions& options_;
    bool skip_ = false;
};

// An RGB tangent-space normal map stored under map_bump (exporters do write them
// there) averages near (0.5, 0.5, 1): flat, and every texel's blue high. Height maps
// are gray (r = g = b) or, in color, far from that point. The thresholds come from
// the measurements in the README ("OBJ and MTL").
bool looks_like_normal_map(const glm::vec4& mean) {
    return mean.b > 0.75f && std::abs(mean.r - 0.5f) < 0.1f && std::abs(mean.g - 0.5f) < 0.1f;
}

std::string mean_text(const glm::vec4& mean) {
    char text[64];
    std::snprintf(text, sizeof text, "(%.2f, %.2f, %.2f)", mean.r, mean.g, mean.b);
    return text;
}

// The materials of an OBJ's MTL files in the scene's terms. Textures are registered
// with the flags of Texture, so MTL conversion shares the images that JSON materials
// already use. A map whose image cannot be read is a warning at its MTL line and
// leaves the slot as if the map were absent, so the model still renders.
class MtlConverter {
  public:
    MtlConverter(SceneBuilder& builder, DecodedImages& images, bool srgb_colors,
                 std::vector<Diagnostic>& notes, Diagnostics& diag)
        : builder_(builder), images_(images), srgb_colors_(srgb_colors), notes_(notes),
          diag_(diag) {}

    // `where`: where the scene names the mesh, for the material and the textures this adds.
    Material convert(const MtlMaterial& mtl, const std::string& name, const Provenance& where) {
        where_ = where;
        Material m;
        m.name = name;
        m.where = where;
        m.diffuse = readable(mtl.diffuse_map)
                        ? color(mtl.diffuse_map)
                        : constant_slot(glm::max(mtl.diffuse, glm::vec3(0.0f)));
        if (readable(mtl.normal_map))
            m.normal = data(mtl.normal_map);
        if (readable(mtl.specular_map))
            m.gloss = color(mtl.specular_map);
        else if (non_zero(mtl.specular))
            m.gloss = constant_slot(glm::max(mtl.specular, glm::vec3(0.0f)));
        if (readable(mtl.emissive_map))
            m.emissive = color(mtl.emissive_map);
        else if (non_zero(mtl.emissive))
            m.emissive = constant_slot(glm::max(mtl.emissive, glm::vec3(0.0f)));

        const MtlMap& bump = mtl.bump_map;
        if (readable(bump)) {
            const glm::vec4 mean = images_.mean(bump.path);
            const std::string what = bump.key + " " + lanterne::quoted(bump.name) + " read as ";
            if (looks_like_normal_map(mean)) {
                const bool used = !m.normal.present();
                note(bump,
                     what + "a normal map (its mean color is " + mean_text(mean) + ")" +
                         (used ? "" : "; unused: " + mtl.normal_map.key + " gives the normal map"));
                if (used)
                    m.normal = data(bump);
            } else {
                note(bump, what + "a height map");
                m.height = data(bump);
                // -bm scales the relief: the parallax shift and the derived slopes.
                m.parallax_scale *= bump.bump_multiplier;
                m.parallax_bias *= bump.bump_multiplier;
                if (!m.normal.present())
                    m.normal = derived_normal(bump, 2.0f * bump.bump_multiplier);
            }
        }
        const MtlMap& disp = mtl.height_map;
        if (readable(disp)) {
            if (m.height.present()) {
                note(disp, disp.key + " " + lanterne::quoted(disp.name) + " unused: " + bump.key +
                               " gives the height");
            } else {
                m.height = data(disp);
                if (!m.normal.present())
                    m.normal = derived_normal(disp, 2.0f);
            }
        }
        if (mtl.shininess > 0.0f && std::isfinite(mtl.shininess))
            m.specular_power = mtl.shininess;
        return m;
    }

  private:
    bool readable(const MtlMap& map) {
        if (map.empty())
            return false;
        std::string failure;
        if (images_.decodes(map.path, &failure))
            return true;
        if (warned_.insert(map.path).second)
            diag_.warning({map.mtl_file, map.line, 0},
                          map.key + ": " + failure + "; the material is drawn without it");
        return false;
    }
    void note(const MtlMap& map, const std::string& message) {
        notes_.push_back({map.mtl_file, map.line, 0, "", message});
    }
    Slot add(const MtlMap& map, Texture wanted) {
        wanted.path = map.path;
        wanted.clamp = map.clamp;
        wanted.where = where_;
        return texture_slot(builder_.add_texture(std::move(wanted)));
    }
    Slot color(const MtlMap& map) {
        Texture wanted;
        wanted.srgb = srgb_colors_;
        return add(map, wanted);
    }
    Slot data(const MtlMap& map) { return add(map, Texture{}); }
    Slot derived_normal(const MtlMap& height, float strength) {
        Texture wanted;
        wanted.from_height = true;
        wanted.height_strength = strength;
        return add(height, wanted);
    }

    SceneBuilder& builder_;
    DecodedImages& images_;
    const bool srgb_colors_;
    std::vector<Diagnostic>& notes_;
    Diagnostics& diag_;
    Provenance where_;
    std::set<std::string> warned_; // a missing image is reported once
};

// A program outside the confinement is refused before it is read: the GL loader's
// error quotes the offending line of the text.
bool read_text(const std::string& path, const Confinement& confinement, std::string& out,
               std::string& error) {
    return read_regular_file(path, kMaxProgramBytes, &out, &error, confinement);
}

// What the OBJ files gave, per mesh: their MTL materials and notes.
struct LoadedMeshes {
    std::vector<std::vector<MtlMaterial>> mtl;
    std::vector<std::vector<Diagnostic>> mtl_notes;
};

// Every mesh, into the builder; the scene's MTL files listed once each. More
// triangles in all than `max_scene_triangles` stops at the mesh that passed it.
LoadedMeshes load_meshes(Scene& scene, SceneBuilder& builder,
                         const std::vector<Provenance>& mesh_places, LoadRecord& record,
                         std::size_t max_scene_triangles, Diagnostics& diag) {
    LoadedMeshes out;
    out.mtl.resize(scene.mesh_paths.size());
    out.mtl_notes.resize(scene.mesh_paths.size());
    std::size_t scene_triangles = 0;
    for (std::size_t i = 0; i < scene.mesh_paths.size(); ++i) {
        ObjModel model;
        const std::string& pointer = mesh_places[i].pointer;
        const bool loaded =
            load_obj(scene.mesh_paths[i], scene.file, pointer, model, diag,
                     record.options.confinement, std::min(kMaxMeshTriangles, max_scene_triangles));
        if (loaded) {
            scene_triangles += model.mesh.triangle_count();
            if (scene_triangles > max_scene_triangles) {
                diag.error(scene.file, pointer,
                           "OBJ " + lanterne::quoted(scene.mesh_paths[i]) +
                               " brings the scene to " + std::to_string(scene_triangles) +
                               " triangles, more than the limit of " +
                               std::to_string(max_scene_triangles));
                break; // the meshes after it would only cost memory
            }
        }
        std::vector<std::string>& libraries = record.material_libraries;
        for (const std::string& library : model.material_libraries)
            if (std::find(libraries.begin(), libraries.end(), library) == libraries.end())
                libraries.push_back(library);
        if (loaded) {
            // OBJ colours are display colours (MeshLab, scanners: 8-bit sRGB over 255),
            // encoded as the scene says its colour textures are; lit in linear.
            if (scene.color.textures == ColorEncoding::Srgb)
                for (glm::vec3& c : model.mesh.colors)
                    c = glm::vec3(float(srgb_to_linear(c.r)), float(srgb_to_linear(c.g)),
                                  float(srgb_to_linear(c.b)));
            builder.set_mesh(static_cast<int>(i), std::move(model.mesh));
            out.mtl[i] = std::move(model.materials);
            out.mtl_notes[i] = std::move(model.notes);
        }
    }
    return out;
}

// Materials from MTL files, once per mesh, for the objects that name none, in the
// order the objects first need them (the builder resolves the others).
class MtlAssignment {
  public:
    MtlAssignment(Scene& scene, SceneBuilder& builder, LoadedMeshes& loaded,
                  MtlConverter& converter, const std::vector<Provenance>& mesh_places,
                  std::vector<Diagnostic>& notes)
        : scene_(scene), builder_(builder), loaded_(loaded), converter_(converter),
          mesh_places_(mesh_places), notes_(notes), mesh_count_(scene.mesh_paths.size()),
          mtl_to_material_(mesh_count_), converted_(mesh_count_, false),
          own_material_(mesh_count_, false), with_mtl_uvs_(mesh_count_, -1) {
        for (const Object& object : scene.objects)
            if (object.material >= 0 && object.mesh >= 0 && std::size_t(object.mesh) < mesh_count_)
                own_material_[std::size_t(object.mesh)] = true;
    }

    void run() {
        for (Object& object : scene_.objects) {
            object.submesh_materials.clear();
            if (object.material >= 0 || object.mesh < 0 ||
                static_cast<std::size_t>(object.mesh) >= mesh_count_)
                continue;
            std::size_t mesh = static_cast<std::size_t>(object.mesh);
            if (!converted_[mesh])
                convert(mesh);
            object.mesh = with_mtl_uvs_[mesh];
            const Mesh& m = scene_.meshes[std::size_t(object.mesh)];
            for (const Submesh& submesh : m.submeshes) {
                int index = submesh.mtl_material;
                if (index >= 0 && static_cast<std::size_t>(index) < mtl_to_material_[mesh].size())
                    object.submesh_materials.push_back(
                        mtl_to_material_[mesh][static_cast<std::size_t>(index)]);
                else
                    object.submesh_materials.push_back(builder_.default_material());
            }
        }
        if (copied_)
            builder_.order_meshes_by_first_use();
    }

  private:
    void convert(std::size_t mesh) {
        converted_[mesh] = true;
        const std::vector<Diagnostic>& mesh_notes = loaded_.mtl_notes[mesh];
        notes_.insert(notes_.end(), mesh_notes.begin(), mesh_notes.end());
        const std::vector<MtlMaterial>& mtl = loaded_.mtl[mesh];
        std::string stem = fs::path(scene_.mesh_paths[mesh]).stem().string();
        for (const MtlMaterial& entry : mtl)
            mtl_to_material_[mesh].push_back(builder_.add_material(
                converter_.convert(entry, stem + "/" + entry.name, mesh_places_[mesh])));
        with_mtl_uvs_[mesh] = int(mesh);
        bake_uv_transforms(mesh);
    }

    // MTL -s/-o belong to the MTL materials: the objects that draw them get the mesh
    // with the transforms baked in; those with a material of their own keep the
    // file's UVs (a copy when both kinds share the OBJ).
    void bake_uv_transforms(std::size_t mesh) {
        const std::vector<MtlMaterial>& mtl = loaded_.mtl[mesh];
        const bool transforms = std::any_of(mtl.begin(), mtl.end(), [](const MtlMaterial& m) {
            return m.uv_scale != glm::vec2(1.0f) || m.uv_offset != glm::vec2(0.0f);
        });
        if (!transforms)
            return;
        Mesh baked = scene_.meshes[mesh];
        if (!apply_mtl_uv_transforms(mtl, baked))
            return;
        if (own_material_[mesh]) {
            with_mtl_uvs_[mesh] = builder_.add_mesh(scene_.mesh_paths[mesh], std::move(baked));
            // The copy is named where the original is.
            scene_.mesh_sources.resize(scene_.mesh_paths.size());
            scene_.mesh_sources[std::size_t(with_mtl_uvs_[mesh])] = mesh_places_[mesh];
            copied_ = true;
        } else {
            builder_.set_mesh(int(mesh), std::move(baked));
        }
    }

    Scene& scene_;
    SceneBuilder& builder_;
    LoadedMeshes& loaded_;
    MtlConverter& converter_;
    const std::vector<Provenance>& mesh_places_;
    std::vector<Diagnostic>& notes_;
    const std::size_t mesh_count_;
    std::vector<std::vector<int>> mtl_to_material_;
    std::vector<bool> converted_, own_material_;
    std::vector<int> with_mtl_uvs_;
    bool copied_ = false;
};

// Two OBJs may share an MTL file: its notes once.
void keep_notes_once(std::vector<Diagnostic>& notes, std::vector<Diagnostic>& kept) {
    std::set<std::tuple<std::string, int, std::string>> noted;
    for (Diagnostic& n : notes)
        if (noted.emplace(n.file, n.line, n.message).second)
            kept.push_back(std::move(n));
}

// The textures of materials some object draws, and the spots' projected images.
std::vector<bool> used_textures(const Scene& scene) {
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
    for (const Light& light : scene.lights) // a spot's projected image
        if (light.texture >= 0 && static_cast<std::size_t>(light.texture) < used.size())
            used[static_cast<std::size_t>(light.texture)] = true;
    return used;
}

// Every image file phase 2 decodes, each once: the textures of the materials some
// object draws and the spots' projected images, and every map of the MTL materials of
// the meshes drawn without a material of their own (the conversion decodes each to
// see that it reads). Before the MTL conversion, which adds its textures.
std::vector<std::string> images_to_decode(const Scene& scene, const LoadedMeshes& loaded) {
    std::vector<std::string> paths;
    std::set<std::string> seen;
    auto add = [&](const std::string& path) {
        if (!path.empty() && seen.insert(path).second)
            paths.push_back(path);
    };
    const std::vector<bool> used = used_textures(scene);
    for (std::size_t i = 0; i < scene.textures.size(); ++i)
        if (used[i])
            add(scene.textures[i].path);
    std::vector<bool> mesh_seen(loaded.mtl.size(), false);
    for (const Object& object : scene.objects) {
        if (object.material >= 0 || object.mesh < 0 ||
            static_cast<std::size_t>(object.mesh) >= loaded.mtl.size() ||
            mesh_seen[static_cast<std::size_t>(object.mesh)])
            continue;
        mesh_seen[static_cast<std::size_t>(object.mesh)] = true;
        for (const MtlMaterial& m : loaded.mtl[static_cast<std::size_t>(object.mesh)])
            for (const MtlMap* map : {&m.diffuse_map, &m.normal_map, &m.specular_map,
                                      &m.emissive_map, &m.bump_map, &m.height_map})
                add(map->path);
    }
    return paths;
}

// Whether the images at `paths` fit the scene's budget together, by their headers
// (nothing decoded); over it, one error naming the largest. A file whose header
// does not read, or one over the limit of one image, is left to its decoding, which
// reports it where the scene names it.
bool images_within_budget(const std::vector<std::string>& paths, const Scene& scene,
                          const LoadOptions& options, Diagnostics& diag) {
    struct Sized {
        long long pixels;
        int width, height;
        const std::string* path;
    };
    std::vector<Sized> sized;
    long long total = 0;
    for (const std::string& path : paths) {
        int w = 0, h = 0;
        std::string error;
        if (!read_image_size(path, options.confinement, &w, &h, &error))
            continue;
        const long long pixels = static_cast<long long>(w) * h;
        if (pixels > options.max_image_pixels)
            continue;
        sized.push_back({pixels, w, h, &path});
        total += pixels;
    }
    if (total <= options.max_total_image_pixels)
        return true;
    std::stable_sort(sized.begin(), sized.end(),
                     [](const Sized& a, const Sized& b) { return a.pixels > b.pixels; });
    constexpr std::size_t listed = 5;
    std::string list;
    for (std::size_t i = 0; i < sized.size() && i < listed; ++i)
        list += (i ? ", " : "") + json_reader::quote(*sized[i].path, kMaxFileNameBytes) + " " +
                std::to_string(sized[i].width) + "x" + std::to_string(sized[i].height);
    if (sized.size() > listed)
        list += " and " + std::to_string(sized.size() - listed) + " more";
    diag.error(scene.file, "",
               std::to_string(sized.size()) + " images decode to " + std::to_string(total) +
                   " pixels together, more than the limit of " +
                   std::to_string(options.max_total_image_pixels) + " pixels for a scene" +
                   (options.max_total_image_pixels == kMaxSceneImagePixels
                        ? " (1 GiB as RGBA; --max-total-image-pixels raises it): "
                        : " (--max-total-image-pixels): ") +
                   list);
    return false;
}

// Every texture; each file is read once (a height map and the normal map derived
// from it share the file, and a failure is reported once). Only the textures some
// object draws are decoded; the others are only checked to exist, so a typo still
// shows but costs no memory.
void fill_textures(Scene& scene, DecodedImages& images, const Confinement& confinement,
                   Diagnostics& diag) {
    const std::vector<bool> used = used_textures(scene);
    std::set<std::string> failed;
    std::map<std::string, int> uses_left; // per file, the used textures still to fill
    for (std::size_t i = 0; i < scene.textures.size(); ++i)
        if (used[i])
            ++uses_left[scene.textures[i].path];
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        Texture& texture = scene.textures[i];
        if (!used[i]) {
            // Opened, not read: an unused texture costs no decoding, but a FIFO there
            // must not block the open.
            std::string reason;
            if (!readable_regular_file(texture.path, &reason, confinement))
                diag.error(scene.file, texture.where.pointer,
                           "cannot read image " +
                               json_reader::quote(texture.path, kMaxFileNameBytes) + ": " + reason);
            continue;
        }
        std::string failure;
        Image image = --uses_left[texture.path] == 0 ? images.take(texture.path, &failure)
                                                     : images.get(texture.path, &failure);
        if (!failure.empty() && failed.insert(texture.path).second)
            diag.error(scene.file, texture.where.pointer, failure);
        if (!image.empty()) {
            if (texture.depth)
                invert_colors(image);
            if (texture.flip_green)
                flip_green(image);
            if (texture.from_height)
                image = normal_map_from_height(image, texture.height_strength);
        }
        texture.image = std::move(image);
    }
}

// Custom light-pass programs.
void read_custom_programs(Scene& scene, const Confinement& confinement, Diagnostics& diag) {
    for (Material& m : scene.materials) {
        if (!m.has_program)
            continue;
        std::string base = child(m.where.pointer, "program");
        std::string error;
        if (!read_text(m.program.vertex_path, confinement, m.program.vertex_source, error))
            diag.error(scene.file, child(base, "vertex"),
                       "cannot read vertex program " +
                           json_reader::quote(m.program.vertex_path, kMaxFileNameBytes) + ": " +
                           error);
        if (!read_text(m.program.fragment_path, confinement, m.program.fragment_source, error))
            diag.error(scene.file, child(base, "fragment"),
                       "cannot read fragment program " +
                           json_reader::quote(m.program.fragment_path, kMaxFileNameBytes) + ": " +
                           error);
    }
}

} // namespace

void load_scene_assets(Scene& scene, Diagnostics& diag, LoadRecord& record,
                       std::size_t max_scene_triangles) {
    const Confinement& confinement = record.options.confinement;
    // Where phase 1 found each mesh, in the scene file: failing files are reported there.
    std::vector<Provenance> mesh_places(scene.mesh_paths.size());
    for (std::size_t m = 0; m < mesh_places.size(); ++m)
        mesh_places[m] = {scene.file, 0, 0,
                          m < scene.mesh_sources.size() ? scene.mesh_sources[m].pointer : ""};
    scene.meshes.assign(scene.mesh_paths.size(), Mesh{});
    SceneBuilder builder(scene);
    LoadedMeshes loaded =
        load_meshes(scene, builder, mesh_places, record, max_scene_triangles, diag);

    DecodedImages images(record.options);
    // Their sum from the headers first: a scene over the budget decodes nothing.
    if (!images_within_budget(images_to_decode(scene, loaded), scene, record.options, diag))
        images.skip_decoding();
    std::vector<Diagnostic> notes;
    MtlConverter converter(builder, images, scene.color.textures == ColorEncoding::Srgb, notes,
                           diag);
    MtlAssignment(scene, builder, loaded, converter, mesh_places, notes).run();
    builder.finish();
    keep_notes_once(notes, record.notes);

    fill_textures(scene, images, confinement, diag);
    read_custom_programs(scene, confinement, diag);

    // Framed only once the meshes are in; a failed load has nothing worth framing.
    if (diag.empty()) {
        apply_default_view(scene, record.camera_given, diag);
        if (record.options.background)
            scene.background = *record.options.background;
        else if (!record.camera_given && !record.background_given)
            scene.background = glm::vec3(float(framed_background_of(scene.color)));
        warn_of_view(scene, diag);
        warn_float_precision(scene, diag);
    }
}

std::vector<std::string> scene_files(const Scene& scene, const LoadRecord& record) {
    std::vector<std::string> files = {scene.file};
    files.insert(files.end(), scene.mesh_paths.begin(), scene.mesh_paths.end());
    files.insert(files.end(), record.material_libraries.begin(), record.material_libraries.end());
    for (const Texture& t : scene.textures)
        files.push_back(t.path);
    for (const Material& m : scene.materials)
        if (m.has_program) {
            files.push_back(m.program.vertex_path);
            files.push_back(m.program.fragment_path);
        }
    return files;
}

Scene load_scene(const std::string& path, Diagnostics& diag, const LoadOptions& options,
                 LoadRecord* record) {
    LoadRecord own;
    LoadRecord& kept = record ? *record : own;
    std::size_t before = diag.size();
    Scene scene = parse_scene(path, diag, options, &kept);
    if (diag.size() == before) {
        load_scene_assets(scene, diag, kept);
        return scene;
    }
    // The scene already failed, but its writer should see every error in one run, the
    // missing files too: phase 2 checks what phase 1 resolved, on a copy without the
    // objects whose mesh key was wrong (the builder requires every object to have a
    // mesh). Meshes and textures keep the JSON pointers that named them.
    Scene resolved = scene;
    resolved.objects.erase(std::remove_if(resolved.objects.begin(), resolved.objects.end(),
                                          [](const Object& o) { return o.mesh < 0; }),
                           resolved.objects.end());
    try {
        load_scene_assets(resolved, diag, kept);
    } catch (const std::logic_error&) {
        // An invariant phase 1's errors broke: the errors already reported stand.
    }
    return scene;
}

} // namespace lanterne
