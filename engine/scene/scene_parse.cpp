// Phase 1 of scene loading: the JSON document to plain structs. Every key is
// validated against the README's tables, every error of the file is reported, and
// no other file is opened. Also the closed-form state queries (light_at, camera_at,
// object_transform).
#include "scene/json_reader.h"
#include "scene/scene.h"
#include "scene/texture_registry.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

namespace lanterne {

using json_reader::Check;
using json_reader::child;
using json_reader::Json;
using json_reader::quote;
using json_reader::Reader;

namespace fs = std::filesystem;

namespace json_reader {

void camera_view(Reader& r, const Json& value, const std::string& pointer, Camera& camera) {
    if (const Json* v = Reader::find(value, "position"))
        r.vector(*v, child(pointer, "position"), camera.position);
    if (const Json* v = Reader::find(value, "target"))
        r.vector(*v, child(pointer, "target"), camera.target);
    if (const Json* v = Reader::find(value, "up")) {
        glm::dvec3 up = camera.up;
        if (r.vector(*v, child(pointer, "up"), up)) {
            if (up == glm::dvec3(0.0))
                r.wrong(child(pointer, "up"), "must be a non-zero vector", *v);
            else
                camera.up = up;
        }
    }
    if (const Json* v = Reader::find(value, "fov_y_deg")) {
        double fov = v->is_number() ? v->get<double>() : std::nan("");
        if (fov > 0.0 && fov < 180.0)
            camera.fov_y_deg = fov;
        else
            r.wrong(child(pointer, "fov_y_deg"), "must be a number in (0, 180)", *v);
    }
    bool near_ok = true;
    if (const Json* v = Reader::find(value, "near"))
        near_ok = r.number(*v, child(pointer, "near"), camera.near, Check::Positive);
    if (const Json* v = Reader::find(value, "far")) {
        double far = camera.far;
        if (r.number(*v, child(pointer, "far"), far)) {
            if (near_ok && !(far > camera.near))
                r.wrong(child(pointer, "far"),
                        "must be greater than near (" + json_reader::format_number(camera.near) +
                            ")",
                        *v);
            else
                camera.far = far;
        }
    } else if (near_ok && !(camera.far > camera.near)) {
        r.error(child(pointer, "near"), "must be less than far (" +
                                            json_reader::format_number(camera.far) + "), got " +
                                            json_reader::format_number(camera.near));
    }
    if (camera.position == camera.target) {
        r.error(pointer, "position and target must differ");
    } else {
        glm::dvec3 forward = glm::normalize(camera.target - camera.position);
        if (glm::length(glm::cross(forward, glm::normalize(camera.up))) < 1e-6)
            r.error(child(pointer, "up"),
                    "must not point along the view direction (position to target); for a camera "
                    "looking straight down, give \"up\": [0, 0, -1]");
    }
}

} // namespace json_reader

namespace {

constexpr double kPi = 3.14159265358979323846;

// The reference frame of an orbit, as animation.h defines it: `u` is +X projected on
// the orbit plane (+Z when the axis is within ~25 degrees of X), v = axis x u.
void orbit_basis(const glm::dvec3& axis, glm::dvec3& a, glm::dvec3& u, glm::dvec3& v) {
    a = glm::normalize(axis);
    glm::dvec3 reference =
        std::fabs(a.x) > 0.9 ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(1.0, 0.0, 0.0);
    u = glm::normalize(reference - a * glm::dot(reference, a));
    v = glm::cross(a, u);
}

// Which keys of an ORBIT were given (the camera derives the others).
struct OrbitKeys {
    bool center = false, radius = false, phase = false;
};

const std::vector<std::string> kTopKeys = {"camera", "ambient", "materials",       "objects",
                                           "lights", "quality", "attenuation_size"};
const std::vector<std::string> kCameraKeys = {"position", "target", "up",       "fov_y_deg",
                                              "near",     "far",    "animation"};
const std::vector<std::string> kCameraAnimationKeys = {"orbit", "path"};
const std::vector<std::string> kOrbitKeys = {"center", "axis", "radius", "period_s", "phase_deg"};
const std::vector<std::string> kPathKeys = {"keys", "interpolation", "loop"};
const std::vector<std::string> kInterpolations = {"step", "linear", "catmull-rom"};
const std::vector<std::string> kPulseKeys = {"amplitude", "period_s", "phase_deg"};
const std::vector<std::string> kMaterialKeys = {
    "diffuse",  "normal",         "normal_green",   "height",        "gloss",
    "emissive", "specular_power", "parallax_scale", "parallax_bias", "program"};
const std::vector<std::string> kProgramKeys = {"vertex", "fragment"};
const std::vector<std::string> kObjectKeys = {"mesh",         "material", "name",    "position",
                                              "rotation_deg", "scale",    "uv_scale"};
const std::vector<std::string> kLightKeys = {"name",      "position", "color",
                                             "intensity", "radius",   "animation"};
const std::vector<std::string> kLightAnimationKeys = {"orbit", "path", "pulse", "color"};

class SceneParser {
  public:
    SceneParser(const std::string& path, Diagnostics& diag, Scene& scene)
        : r_(path, diag), scene_(scene), directory_(fs::path(path).parent_path()) {}

    void parse(const Json& document) {
        if (!document.is_object()) {
            r_.error("", "the scene must be a JSON object, got " + json_reader::describe(document));
            return;
        }
        r_.object(document, "", kTopKeys);
        if (const Json* v = Reader::find(document, "camera"))
            camera(*v, "/camera", scene_.camera);
        if (const Json* v = Reader::find(document, "ambient"))
            r_.vector(*v, "/ambient", scene_.ambient, Check::NonNegative);
        if (const Json* v = Reader::find(document, "materials"))
            materials(*v, "/materials");
        if (const Json* v = Reader::find(document, "objects"))
            objects(*v, "/objects");
        if (const Json* v = Reader::find(document, "lights"))
            lights(*v, "/lights");
        if (const Json* v = Reader::find(document, "quality")) {
            int index = r_.choice(*v, "/quality", quality_names());
            if (index >= 0)
                scene_.quality = static_cast<Quality>(index);
        }
        if (const Json* v = Reader::find(document, "attenuation_size")) {
            double size = 0.0;
            if (r_.number(*v, "/attenuation_size", size, Check::Positive)) {
                if (size != std::floor(size) || size < 16 || size > 128)
                    r_.error("/attenuation_size", "must be a whole number from 16 to 128, got " +
                                                      json_reader::describe(*v));
                else
                    scene_.attenuation_size = static_cast<int>(size);
            }
        }
    }

  private:
    std::string resolve(const std::string& relative) const {
        return (directory_ / fs::path(relative)).lexically_normal().string();
    }

    // A "name": a non-empty string no other entry of its kind has (`names` maps
    // the names seen to their pointers). True when it was read.
    bool unique_name(const Json& value, const std::string& pointer, const char* kind,
                     std::string& name, std::map<std::string, std::string>& names) {
        if (!r_.non_empty_string(value, pointer, name))
            return false;
        auto [it, inserted] = names.emplace(name, pointer);
        if (!inserted)
            r_.error(pointer, std::string("duplicate ") + kind + " name " + quote(name) +
                                  " (also at " + it->second + ")");
        return true;
    }

    int texture(const std::string& path, bool flip_green, bool from_height) {
        return textures_.add(path, flip_green, from_height);
    }

    // ---- animation ----

    void orbit(const Json& value, const std::string& pointer, Orbit& out, OrbitKeys& given) {
        if (!r_.object(value, pointer, kOrbitKeys))
            return;
        Orbit o = out;
        if (const Json* v = Reader::find(value, "center"))
            given.center = r_.vector(*v, child(pointer, "center"), o.center);
        if (const Json* v = Reader::find(value, "axis")) {
            glm::dvec3 axis = o.axis;
            if (r_.vector(*v, child(pointer, "axis"), axis)) {
                // Only the direction matters; keep huge components from overflowing.
                double largest =
                    glm::max(glm::abs(axis.x), glm::max(glm::abs(axis.y), glm::abs(axis.z)));
                if (largest > 0.0 && !std::isfinite(glm::length(axis)))
                    axis /= largest;
                if (axis == glm::dvec3(0.0))
                    r_.wrong(child(pointer, "axis"), "must be a non-zero vector", *v);
                else
                    o.axis = axis;
            }
        }
        if (const Json* v = Reader::find(value, "radius"))
            given.radius = r_.number(*v, child(pointer, "radius"), o.radius, Check::NonNegative);
        if (const Json* v = Reader::find(value, "period_s"))
            r_.number(*v, child(pointer, "period_s"), o.period_s, Check::Positive);
        if (const Json* v = Reader::find(value, "phase_deg"))
            given.phase = r_.number(*v, child(pointer, "phase_deg"), o.phase_deg);
        out = o;
    }

    // A PATH of [t, a, b, c] keys; `names` is "x, y, z" or "r, g, b" for messages,
    // `check` applies to the three values.
    bool path(const Json& value, const std::string& pointer, Path& out, const std::string& names,
              Check check) {
        if (!r_.object(value, pointer, kPathKeys))
            return false;
        std::size_t errors = r_.errors();
        Path p;
        if (const Json* keys = r_.required(value, pointer, "keys")) {
            std::string keys_pointer = child(pointer, "keys");
            if (!keys->is_array() || keys->empty()) {
                r_.wrong(keys_pointer, "must be a non-empty array of [t, " + names + "] keys",
                         *keys);
            } else {
                bool have_previous = false;
                double previous = 0.0;
                for (std::size_t i = 0; i < keys->size(); ++i) {
                    const Json& key = (*keys)[i];
                    std::string key_pointer = child(keys_pointer, i);
                    if (!Reader::is_number_array(key, 4)) {
                        r_.wrong(key_pointer, "must be an array of 4 numbers [t, " + names + "]",
                                 key);
                        have_previous = false;
                        continue;
                    }
                    PathKey k;
                    bool ok = r_.number(key[0], child(key_pointer, 0), k.time);
                    for (int c = 0; c < 3; ++c)
                        ok = r_.number(key[static_cast<std::size_t>(c + 1)],
                                       child(key_pointer, static_cast<std::size_t>(c + 1)),
                                       k.value[c], check) &&
                             ok;
                    if (std::isfinite(k.time)) {
                        if (have_previous && !(k.time > previous)) {
                            r_.error(child(key_pointer, 0),
                                     "key times must be strictly increasing: got " +
                                         json_reader::describe(key[0]) + " after " +
                                         json_reader::format_number(previous));
                            ok = false;
                        }
                        have_previous = true;
                        previous = k.time;
                    }
                    if (ok)
                        p.keys.push_back(k);
                }
            }
        }
        if (const Json* v = Reader::find(value, "interpolation")) {
            int index = r_.choice(*v, child(pointer, "interpolation"), kInterpolations);
            if (index >= 0)
                p.interpolation = static_cast<Interpolation>(index);
        }
        if (const Json* v = Reader::find(value, "loop")) {
            if (r_.boolean(*v, child(pointer, "loop"), p.loop) && p.loop) {
                const Json* keys = Reader::find(value, "keys");
                std::size_t count = keys && keys->is_array() ? keys->size() : 0;
                if (keys && keys->is_array() && count < 2)
                    r_.error(child(pointer, "loop"),
                             "a looping path needs at least 2 keys, got " + std::to_string(count));
            }
        }
        if (r_.errors() != errors)
            return false;
        out = std::move(p);
        return true;
    }

    void pulse(const Json& value, const std::string& pointer, std::optional<Pulse>& out) {
        if (!r_.object(value, pointer, kPulseKeys))
            return;
        Pulse p;
        if (const Json* v = Reader::find(value, "amplitude"))
            r_.number(*v, child(pointer, "amplitude"), p.amplitude);
        if (const Json* v = Reader::find(value, "period_s"))
            r_.number(*v, child(pointer, "period_s"), p.period_s, Check::Positive);
        if (const Json* v = Reader::find(value, "phase_deg"))
            r_.number(*v, child(pointer, "phase_deg"), p.phase_deg);
        out = p;
    }

    // ---- camera ----

    void camera(const Json& value, const std::string& pointer, Camera& camera) {
        if (!r_.object(value, pointer, kCameraKeys))
            return;
        json_reader::camera_view(r_, value, pointer, camera);
        if (const Json* v = Reader::find(value, "animation"))
            camera_animation(*v, child(pointer, "animation"), camera);
    }

    void camera_animation(const Json& value, const std::string& pointer, Camera& camera) {
        if (!r_.object(value, pointer, kCameraAnimationKeys))
            return;
        // A camera orbit's center, radius and phase default to where the camera rests.
        motion(value, pointer, camera.motion,
               [&](Orbit& o, const OrbitKeys& given, const std::string& orbit_pointer) {
                   glm::dvec3 a, u, v;
                   orbit_basis(o.axis, a, u, v);
                   if (!given.center)
                       o.center = camera.target + a * glm::dot(camera.position - camera.target, a);
                   glm::dvec3 offset = camera.position - o.center;
                   glm::dvec3 in_plane = offset - a * glm::dot(offset, a);
                   double distance = glm::length(in_plane);
                   if (!std::isfinite(distance) || !std::isfinite(glm::length(o.center))) {
                       r_.error(orbit_pointer, "the camera is too far from the orbit axis");
                       return false;
                   }
                   if (!given.radius)
                       o.radius = distance;
                   if (!given.phase && distance > 0.0)
                       o.phase_deg =
                           std::atan2(glm::dot(in_plane, v), glm::dot(in_plane, u)) * 180.0 / kPi;
                   return true;
               });
    }

    // The "orbit" or "path" of an animation (not both) into `out`. `complete`
    // fills an orbit's defaults and may reject it; it runs only on a valid orbit.
    template <typename CompleteOrbit>
    void motion(const Json& value, const std::string& pointer, Motion& out,
                CompleteOrbit complete) {
        const Json* orbit_json = Reader::find(value, "orbit");
        const Json* path_json = Reader::find(value, "path");
        if (orbit_json && path_json)
            r_.error(pointer, "may have \"orbit\" or \"path\", not both");
        if (orbit_json) {
            std::string orbit_pointer = child(pointer, "orbit");
            std::size_t errors = r_.errors();
            Orbit o;
            OrbitKeys given;
            orbit(*orbit_json, orbit_pointer, o, given);
            if (r_.errors() == errors && complete(o, given, orbit_pointer) && !path_json)
                out.orbit = o;
        }
        if (path_json) {
            Path p;
            if (path(*path_json, child(pointer, "path"), p, "x, y, z", Check::Any) && !orbit_json)
                out.path = std::move(p);
        }
    }

    // ---- materials ----

    // A SLOT. A texture path is returned in `texture_path` (registered by the caller,
    // which knows the flags); returns false on error.
    bool slot(const Json& value, const std::string& pointer, Slot& out, std::string& texture_path) {
        texture_path.clear();
        if (value.is_null()) {
            out = Slot{};
            return true;
        }
        if (value.is_string()) {
            if (value.get_ref<const std::string&>().empty()) {
                r_.wrong(pointer, "must be a texture path, a color [r, g, b], a number or null",
                         value);
                return false;
            }
            texture_path = resolve(value.get<std::string>());
            out = Slot{};
            out.kind = Slot::Kind::Texture;
            return true;
        }
        if (value.is_number() || Reader::is_number_array(value, 3)) {
            glm::vec3 color(0.0f);
            if (!r_.number_or_vector(value, pointer, color, Check::NonNegative))
                return false;
            out = Slot{};
            out.kind = Slot::Kind::Constant;
            out.constant = color;
            return true;
        }
        r_.wrong(pointer, "must be a texture path, a color [r, g, b], a number or null", value);
        return false;
    }

    void materials(const Json& value, const std::string& pointer) {
        if (!value.is_object()) {
            r_.wrong(pointer, "must be an object of name -> material", value);
            return;
        }
        for (auto it = value.begin(); it != value.end(); ++it) {
            Material material;
            material.name = it.key();
            material.diffuse.kind = Slot::Kind::Constant;
            material.diffuse.constant = glm::vec3(1.0f);
            material_(it.value(), child(pointer, it.key()), material);
            material_names_.push_back(material.name);
            scene_.materials.push_back(std::move(material));
        }
    }

    void material_(const Json& value, const std::string& pointer, Material& m) {
        if (!r_.object(value, pointer, kMaterialKeys))
            return;
        struct SlotRead {
            const char* key;
            Slot* slot;
            std::string path;
        };
        SlotRead slots[] = {{"diffuse", &m.diffuse, {}},
                            {"normal", &m.normal, {}},
                            {"height", &m.height, {}},
                            {"gloss", &m.gloss, {}},
                            {"emissive", &m.emissive, {}}};
        for (SlotRead& s : slots)
            if (const Json* v = Reader::find(value, s.key))
                slot(*v, child(pointer, s.key), *s.slot, s.path);

        bool flip_green = false;
        if (const Json* v = Reader::find(value, "normal_green")) {
            int index = r_.choice(*v, child(pointer, "normal_green"), {"up", "down"});
            flip_green = index == 1;
        }
        if (const Json* v = Reader::find(value, "specular_power"))
            r_.number(*v, child(pointer, "specular_power"), m.specular_power, Check::Positive);
        if (const Json* v = Reader::find(value, "parallax_scale"))
            r_.number(*v, child(pointer, "parallax_scale"), m.parallax_scale);
        if (const Json* v = Reader::find(value, "parallax_bias"))
            r_.number(*v, child(pointer, "parallax_bias"), m.parallax_bias);
        if (const Json* v = Reader::find(value, "program"))
            program(*v, child(pointer, "program"), m);

        // Register textures in slot order; the normal map may be flipped.
        for (SlotRead& s : slots) {
            if (s.slot->kind != Slot::Kind::Texture)
                continue;
            bool flip = s.slot == &m.normal && flip_green;
            s.slot->texture = texture(s.path, flip, false);
        }
        // A height map and no normal map (absent or null): derive the normal map from it.
        if (m.normal.kind == Slot::Kind::None && m.height.kind == Slot::Kind::Texture) {
            m.normal = Slot{};
            m.normal.kind = Slot::Kind::Texture;
            m.normal.texture = texture(
                scene_.textures[static_cast<std::size_t>(m.height.texture)].path, false, true);
        }
    }

    void program(const Json& value, const std::string& pointer, Material& m) {
        if (!r_.object(value, pointer, kProgramKeys))
            return;
        std::string vertex, fragment;
        bool ok = true;
        for (const char* key : {"vertex", "fragment"}) {
            std::string& out = key[0] == 'v' ? vertex : fragment;
            if (const Json* v = r_.required(value, pointer, key))
                ok = r_.non_empty_string(*v, child(pointer, key), out,
                                         "must be a non-empty path to an ARB program file") &&
                     ok;
            else
                ok = false;
        }
        if (!ok)
            return;
        m.has_program = true;
        m.program.vertex_path = resolve(vertex);
        m.program.fragment_path = resolve(fragment);
    }

    // ---- objects ----

    void objects(const Json& value, const std::string& pointer) {
        if (!value.is_array()) {
            r_.wrong(pointer, "must be an array of objects", value);
            return;
        }
        std::map<std::string, std::string> explicit_names; // name -> pointer of its first use
        std::vector<bool> named;
        std::map<std::string, int> mesh_index;
        for (std::size_t i = 0; i < value.size(); ++i) {
            std::string object_pointer = child(pointer, i);
            const Json& o = value[i];
            Object object;
            bool has_name = false;
            if (r_.object(o, object_pointer, kObjectKeys)) {
                if (const Json* v = r_.required(o, object_pointer, "mesh")) {
                    std::string mesh;
                    if (r_.non_empty_string(*v, child(object_pointer, "mesh"), mesh,
                                            "must be a non-empty path to an OBJ file")) {
                        object.mesh_path = resolve(mesh);
                        auto [it, inserted] = mesh_index.emplace(
                            object.mesh_path, static_cast<int>(scene_.mesh_paths.size()));
                        if (inserted)
                            scene_.mesh_paths.push_back(object.mesh_path);
                        object.mesh = it->second;
                    }
                }
                if (const Json* v = Reader::find(o, "material"))
                    object.material = material_reference(*v, child(object_pointer, "material"));
                if (const Json* v = Reader::find(o, "name"))
                    has_name = unique_name(*v, child(object_pointer, "name"), "object", object.name,
                                           explicit_names);
                if (const Json* v = Reader::find(o, "position"))
                    r_.vector(*v, child(object_pointer, "position"), object.position);
                if (const Json* v = Reader::find(o, "rotation_deg"))
                    r_.vector(*v, child(object_pointer, "rotation_deg"), object.rotation_deg);
                if (const Json* v = Reader::find(o, "scale"))
                    r_.number_or_vector(*v, child(object_pointer, "scale"), object.scale,
                                        Check::NonZero);
                if (const Json* v = Reader::find(o, "uv_scale"))
                    r_.number_or_vector(*v, child(object_pointer, "uv_scale"), object.uv_scale,
                                        Check::NonZero);
            }
            named.push_back(has_name);
            scene_.objects.push_back(std::move(object));
        }
        // Default names: the mesh's stem, made unique against every other name.
        std::set<std::string> used;
        for (const auto& entry : explicit_names)
            used.insert(entry.first);
        for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
            if (named[i])
                continue;
            Object& object = scene_.objects[i];
            std::string stem = fs::path(object.mesh_path).stem().string();
            if (stem.empty())
                stem = "object";
            object.name = unique_name(stem, i, used);
        }
    }

    static std::string unique_name(const std::string& base, std::size_t index,
                                   std::set<std::string>& used) {
        std::string name = base;
        for (int n = 0; used.count(name); ++n)
            name = base + "#" + std::to_string(index) + (n ? "." + std::to_string(n) : "");
        used.insert(name);
        return name;
    }

    int material_reference(const Json& value, const std::string& pointer) {
        std::string name;
        if (!r_.string(value, pointer, name, "must be the name of a material"))
            return -1;
        for (std::size_t i = 0; i < material_names_.size(); ++i)
            if (material_names_[i] == name)
                return static_cast<int>(i);
        std::string message = "no material named " + quote(name);
        std::string suggestion = closest_match(name, material_names_);
        if (!suggestion.empty())
            message += "; did you mean " + quote(suggestion) + "?";
        else if (material_names_.empty())
            message += " (the scene defines no materials)";
        r_.error(pointer, message);
        return -1;
    }

    // ---- lights ----

    void lights(const Json& value, const std::string& pointer) {
        if (!value.is_array()) {
            r_.wrong(pointer, "must be an array of lights", value);
            return;
        }
        std::map<std::string, std::string> explicit_names;
        std::vector<bool> named;
        for (std::size_t i = 0; i < value.size(); ++i) {
            std::string light_pointer = child(pointer, i);
            const Json& l = value[i];
            Light light;
            bool has_name = false;
            if (r_.object(l, light_pointer, kLightKeys)) {
                if (const Json* v = Reader::find(l, "name"))
                    has_name = unique_name(*v, child(light_pointer, "name"), "light", light.name,
                                           explicit_names);
                if (const Json* v = Reader::find(l, "position"))
                    r_.vector(*v, child(light_pointer, "position"), light.position);
                if (const Json* v = Reader::find(l, "color"))
                    r_.vector(*v, child(light_pointer, "color"), light.color, Check::NonNegative);
                if (const Json* v = Reader::find(l, "intensity"))
                    r_.number(*v, child(light_pointer, "intensity"), light.intensity,
                              Check::NonNegative);
                if (const Json* v = Reader::find(l, "radius"))
                    r_.number(*v, child(light_pointer, "radius"), light.radius, Check::Positive);
                if (const Json* v = Reader::find(l, "animation"))
                    light_animation(*v, child(light_pointer, "animation"), light);
            }
            named.push_back(has_name);
            scene_.lights.push_back(std::move(light));
        }
        std::set<std::string> used;
        for (const auto& entry : explicit_names)
            used.insert(entry.first);
        for (std::size_t i = 0; i < scene_.lights.size(); ++i)
            if (!named[i])
                scene_.lights[i].name = unique_name("light" + std::to_string(i), i, used);
    }

    void light_animation(const Json& value, const std::string& pointer, Light& light) {
        if (!r_.object(value, pointer, kLightAnimationKeys))
            return;
        motion(value, pointer, light.motion,
               [](Orbit&, const OrbitKeys&, const std::string&) { return true; });
        if (const Json* v = Reader::find(value, "pulse"))
            pulse(*v, child(pointer, "pulse"), light.pulse);
        if (const Json* v = Reader::find(value, "color")) {
            Path p;
            if (path(*v, child(pointer, "color"), p, "r, g, b", Check::NonNegative))
                light.color_path = std::move(p);
        }
    }

    Reader r_;
    Scene& scene_;
    fs::path directory_;
    std::vector<std::string> material_names_;
    TextureRegistry textures_{scene_};
};

} // namespace

Scene parse_scene(const std::string& path, Diagnostics& diag) {
    Scene scene;
    scene.file = path;
    fs::path directory = fs::path(path).parent_path().lexically_normal();
    scene.directory = directory.empty() ? "." : directory.string();
    try {
        Json document;
        if (!json_reader::read_json_file(path, "scene file", document, diag))
            return scene;
        SceneParser(path, diag, scene).parse(document);
    } catch (const std::exception& ex) { // never expected; never let one escape
        diag.error(path, "", std::string("internal error while reading the scene: ") + ex.what());
    }
    return scene;
}

LightState light_at(const Light& light, double time) {
    LightState state;
    state.position = motion_position(light.motion, light.position, time);
    state.color = light.color;
    if (light.color_path && !light.color_path->keys.empty())
        state.color = glm::max(path_value(*light.color_path, time), glm::dvec3(0.0));
    state.intensity = light.intensity;
    if (light.pulse)
        state.intensity *= pulse_factor(*light.pulse, time);
    state.radius = light.radius;
    return state;
}

CameraState camera_at(const Camera& camera, double time) {
    CameraState state;
    state.position = motion_position(camera.motion, camera.position, time);
    state.target = camera.target;
    state.up = camera.up;
    // An animated camera may pass where up lines up with the view: turn up a
    // little rather than lose the view (lookAt would divide by zero).
    glm::dvec3 forward = state.target - state.position;
    if (glm::length(forward) > 0.0 &&
        glm::length(glm::cross(glm::normalize(forward), glm::normalize(state.up))) < 1e-6)
        state.up = std::abs(forward.z) < 0.9 * glm::length(forward) ? glm::dvec3(0, 0, -1)
                                                                    : glm::dvec3(0, 1, 0);
    state.fov_y_deg = camera.fov_y_deg;
    state.near = camera.near;
    state.far = camera.far;
    return state;
}

glm::dmat4 object_transform(const Object& object) {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), object.position);
    m = glm::rotate(m, glm::radians(object.rotation_deg.z), glm::dvec3(0.0, 0.0, 1.0));
    m = glm::rotate(m, glm::radians(object.rotation_deg.y), glm::dvec3(0.0, 1.0, 0.0));
    m = glm::rotate(m, glm::radians(object.rotation_deg.x), glm::dvec3(1.0, 0.0, 0.0));
    return glm::scale(m, object.scale);
}

const std::vector<std::string>& quality_names() {
    static const std::vector<std::string> names = {"fast", "tutorial", "precise"};
    return names;
}

const char* quality_name(Quality quality) {
    return quality_names()[static_cast<std::size_t>(quality)].c_str();
}

bool parse_quality(const std::string& name, Quality* quality) {
    const std::vector<std::string>& names = quality_names();
    auto found = std::find(names.begin(), names.end(), name);
    if (found == names.end())
        return false;
    *quality = static_cast<Quality>(found - names.begin());
    return true;
}

} // namespace lanterne
