// Phase 1 of scene loading: the JSON document to plain structs. Every key is
// validated against the README's tables, every error of the file is reported, and
// no other file is opened.
#include "io/io.h"
#include "io/json_reader.h"
#include "io/key_table.h"
#include "scene/color.h"
#include "scene/scene.h"
#include "scene/texture_registry.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <unordered_map>
#include <utility>

namespace lanterne {

using json_reader::Check;
using json_reader::child;
using json_reader::Json;
using json_reader::quote;
using json_reader::Reader;

namespace fs = std::filesystem;

namespace json_reader {

namespace {

// A number for a message about a computed value: 9 significant digits, so a time
// computed as 2.0000000000000004 reads "2".
std::string short_number(double value) {
    if (!std::isfinite(value))
        return format_number(value);
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

// |v| without underflow: the length of [1e-200, 0, 0] is 1e-200, not 0.
double magnitude(const glm::dvec3& v) {
    const double largest = std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
    if (!(largest > 0.0) || !std::isfinite(largest))
        return largest;
    return largest * glm::length(v / largest);
}

// Whether `value` as a float is finite, non-zero and not subnormal.
bool normal_float(double value) {
    const float f = static_cast<float>(value);
    return std::isfinite(f) && std::fabs(f) >= FLT_MIN;
}

// A non-zero vector at `at` into `out`; `out` is left as it was when the value is not one.
void read_non_zero_vector(Reader& r, const Json& value, const std::string& at, glm::dvec3& out) {
    glm::dvec3 read = out, unit;
    if (!r.vector(value, at, read))
        return;
    if (!normalize_direction(read, unit))
        r.wrong(at, "must be a non-zero vector", value);
    else
        out = read;
}

void read_camera_fov(Reader& r, const Json& value, const std::string& pointer, Camera& camera) {
    const Json* v = Reader::find(value, "fov_y_deg");
    if (!v)
        return;
    const key_table::Key& key = key_table::camera_table()["fov_y_deg"];
    double fov = v->is_number() ? v->get<double>() : std::nan("");
    if (!(fov > key.range->lo && fov < key.range->hi)) {
        r.wrong(child(pointer, "fov_y_deg"), key_table::range_requirement(key), *v);
        return;
    }
    // The projection's scale; near 180 degrees it stays above 2e-16, so only a
    // tiny field of view can push it out of single precision.
    const double scale = 1.0 / std::tan(glm::radians(fov) * 0.5);
    if (!(scale < kMaxProjectionScale)) {
        const double least = glm::degrees(2.0 * std::atan(1.0 / kMaxProjectionScale));
        char hint[32];
        std::snprintf(hint, sizeof hint, "%.2g", least * 1.01);
        r.error(child(pointer, "fov_y_deg"),
                "is too small: the projection scale 1/tan(fov_y_deg / 2) = " + short_number(scale) +
                    " must be below " + format_number(kMaxProjectionScale) +
                    " to fit single precision; use at least " + hint + " degrees, got " +
                    describe(*v));
    } else {
        camera.fov_y_deg = fov;
    }
}

// The depth terms of the projection matrix. Within kLength they always fit; this
// states the requirement where the projection is built from them.
void check_depth_terms(Reader& r, const std::string& pointer, bool far_given, double near,
                       double far) {
    const double depth = near - far;
    const double a = (far + near) / depth;
    const double b = 2.0 * far * near / depth;
    if (normal_float(a) && normal_float(b))
        return;
    std::string message = "with near " + format_number(near) + " and far " + format_number(far) +
                          ", the projection's depth terms ";
    message += "(far + near) / (near - far) = " + short_number(a);
    message += " and 2 * far * near / (near - far) = " + short_number(b);
    message += " must be non-zero normal single-precision numbers";
    r.error(child(pointer, far_given ? "far" : "near"), message);
}

// "near" and "far", each optional: one not given is fitted to the scene's bounds at
// every frame (fit_depth_range), so only planes both given are checked together. A
// capture frame's camera starts from the scene's, and may give either.
void read_camera_depth_range(Reader& r, const Json& value, const std::string& pointer,
                             Camera& camera) {
    const key_table::Table& keys = key_table::camera_table();
    bool near_ok = true, far_ok = true;
    bool near_read = false;
    if (Reader::find(value, "near")) {
        double near = camera_default_near;
        near_ok = key_table::read(r, value, pointer, keys, "near", near);
        if (near_ok) {
            camera.near = near;
            near_read = true;
        }
    }
    const Json* far_json = Reader::find(value, "far");
    if (far_json) {
        double far = camera_default_far;
        far_ok = key_table::read(r, value, pointer, keys, "far", far);
        if (far_ok) {
            if (near_ok && camera.near && !(far > *camera.near)) {
                r.wrong(child(pointer, "far"),
                        "must be greater than near (" + format_number(*camera.near) + ")",
                        *far_json);
                far_ok = false;
            } else {
                camera.far = far;
            }
        }
    } else if (near_read && camera.far && !(*camera.far > *camera.near)) {
        r.error(child(pointer, "near"), "must be less than far (" + format_number(*camera.far) +
                                            "), got " + format_number(*camera.near));
        near_ok = false;
    }
    if (near_ok && far_ok && camera.near && camera.far)
        check_depth_terms(r, pointer, far_json != nullptr, *camera.near, *camera.far);
}

// A camera that gives no "up" and looks straight up or down gets the up spots and
// animated cameras pick in that case (scene/state.cpp: -Z), with a warning; an "up"
// given along the view is the writer's mistake.
void check_view_direction(Reader& r, const std::string& pointer, bool up_given, Camera& camera) {
    const glm::dvec3 offset = camera.target - camera.position;
    glm::dvec3 forward;
    const double distance = magnitude(offset);
    const double limit =
        kMinViewDistance * std::max(magnitude(camera.position), magnitude(camera.target));
    if (camera.position == camera.target) {
        r.error(pointer, "position and target must differ");
    } else if (!normalize_direction(offset, forward) || !(distance > limit)) {
        r.error(pointer, "position and target are only " + short_number(distance) +
                             " apart, too close for a view direction; they must be more than " +
                             short_number(limit) + " apart");
    } else {
        glm::dvec3 up;
        normalize_direction(camera.up, up);
        if (glm::length(glm::cross(forward, up)) >= 1e-6)
            return;
        if (!up_given) {
            camera.up = glm::dvec3(0.0, 0.0, -1.0);
            r.warning(child(pointer, "up"),
                      "not given, and the default [0, 1, 0] points along the view direction; "
                      "using [0, 0, -1] (-Z at the top of the image); give \"up\" to choose");
        } else
            r.error(child(pointer, "up"),
                    "must not point along the view direction (position to target); for a camera "
                    "looking straight down, give \"up\": [0, 0, -1]");
    }
}

} // namespace

bool camera_view(Reader& r, const Json& value, const std::string& pointer, Camera& camera) {
    bool placed = true;
    const key_table::Table& keys = key_table::camera_table();
    if (Reader::find(value, "position"))
        placed = key_table::read(r, value, pointer, keys, "position", camera.position) && placed;
    if (Reader::find(value, "target"))
        placed = key_table::read(r, value, pointer, keys, "target", camera.target) && placed;
    if (const Json* v = Reader::find(value, "up"))
        read_non_zero_vector(r, *v, child(pointer, "up"), camera.up);
    read_camera_fov(r, value, pointer, camera);
    read_camera_depth_range(r, value, pointer, camera);
    check_view_direction(r, pointer, Reader::find(value, "up") != nullptr, camera);
    return placed;
}

} // namespace json_reader

namespace {

constexpr double kPi = 3.14159265358979323846;

using json_reader::magnitude;
using json_reader::short_number;

// The least distance of an animated camera from its target over its motion, and the
// first time it is reached.
struct Approach {
    double time = 0.0;
    double distance = 0.0;
    std::size_t key = 0; // paths: the key, or the first key of the segment
    bool segment = false;
};

// An orbit's closest approach to `point`, in closed form. With d = point - center split
// into h along the axis and w in the orbit plane, the distance at angle theta is
// sqrt(h^2 + |w|^2 + r^2 - 2 r |w| cos(theta - angle of w)): least, sqrt(h^2 + (|w| - r)^2),
// where theta is the angle of w, first reached at the time below.
Approach orbit_approach(const Orbit& o, const glm::dvec3& point) {
    glm::dvec3 a, u, v;
    orbit_basis(o.axis, a, u, v);
    const glm::dvec3 d = point - o.center;
    const double h = glm::dot(d, a);
    const double wu = glm::dot(d, u), wv = glm::dot(d, v);
    const double in_plane = std::hypot(wu, wv);
    Approach out;
    out.distance = std::hypot(h, in_plane - o.radius);
    // On the axis, or on an orbit of radius 0, every time is as close: the first is 0.
    if (in_plane > 0.0 && o.radius > 0.0) {
        const double phase = std::fmod(o.phase_deg, 360.0) * (kPi / 180.0);
        double turns = (std::atan2(wv, wu) - phase) / (2.0 * kPi);
        turns -= std::floor(turns);
        out.time = turns < 1.0 ? turns * o.period_s : 0.0;
    }
    return out;
}

// The least of `f` on [lo, hi], where it has one minimum (golden-section search).
template <typename F> std::pair<double, double> golden_minimum(F f, double lo, double hi) {
    const double g = 0.6180339887498949; // (sqrt(5) - 1) / 2
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    for (int i = 0; i < 200 && x1 < x2; ++i) {
        if (f1 <= f2) {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    return f1 <= f2 ? std::make_pair(x1, f1) : std::make_pair(x2, f2);
}

// The first time (in key order) at which `path` comes within `limit` of `point`. Step
// paths take only their keys' values; a linear segment is closest to the point at its
// projection; a Catmull-Rom segment is a cubic whose distance may have several local
// minima, so 256 samples bracket each and a golden-section search refines it.
std::optional<Approach> path_approach(const Path& path, const glm::dvec3& point, double limit) {
    const std::vector<PathKey>& keys = path.keys;
    if (path.interpolation == Interpolation::Step || keys.size() == 1) {
        for (std::size_t i = 0; i < keys.size(); ++i) {
            const double distance = magnitude(keys[i].value - point);
            if (distance <= limit)
                return Approach{keys[i].time, distance, i, false};
        }
        return std::nullopt;
    }
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
        const double t0 = keys[i].time, h = keys[i + 1].time - t0;
        auto found = [&](double s, double distance) {
            return Approach{t0 + s * h, distance, i, true};
        };
        if (path.interpolation == Interpolation::Linear) {
            const glm::dvec3 p0 = keys[i].value, d = keys[i + 1].value - p0;
            const double length2 = glm::dot(d, d);
            const double s =
                length2 > 0.0 ? std::clamp(glm::dot(point - p0, d) / length2, 0.0, 1.0) : 0.0;
            const double distance = magnitude(path_segment_value(path, i, s) - point);
            if (distance <= limit)
                return found(s, distance);
            continue;
        }
        constexpr int kSamples = 256;
        auto distance_at = [&](double s) {
            return magnitude(path_segment_value(path, i, s) - point);
        };
        double samples[kSamples + 1];
        for (int k = 0; k <= kSamples; ++k)
            samples[k] = distance_at(static_cast<double>(k) / kSamples);
        for (int k = 0; k <= kSamples; ++k) {
            // The first sample of each local minimum (of a plateau, its first).
            if ((k > 0 && !(samples[k] < samples[k - 1])) ||
                (k < kSamples && samples[k] > samples[k + 1]))
                continue;
            double s = static_cast<double>(k) / kSamples, distance = samples[k];
            auto [refined, least] =
                golden_minimum(distance_at, std::max(0, k - 1) / double(kSamples),
                               std::min(kSamples, k + 1) / double(kSamples));
            if (least < distance) {
                s = refined;
                distance = least;
            }
            if (distance <= limit)
                return found(s, distance);
        }
    }
    return std::nullopt;
}

std::string format_vector(const glm::dvec3& v) {
    return "[" + short_number(v.x) + ", " + short_number(v.y) + ", " + short_number(v.z) + "]";
}

// Which keys of an ORBIT were given (the camera derives the others).
struct OrbitKeys {
    bool center = false, radius = false, phase = false;
};

// The slots whose textures hold colors; normal and height maps are always linear data.
const std::vector<std::string>& encoded_slots() {
    static const std::vector<std::string> slots = key_table::material_encoding_table().names();
    return slots;
}

class SceneParser {
  public:
    SceneParser(const std::string& path, Diagnostics& diag, Scene& scene, LoadRecord& record)
        : r_(path, diag), scene_(scene), record_(record), directory_(fs::path(path).parent_path()) {
    }

    void parse(const Json& document) {
        if (!document.is_object()) {
            r_.error("", "the scene must be a JSON object, got " + json_reader::describe(document));
            return;
        }
        key_table::object(r_, document, "", key_table::scene_table());
        if (const Json* v = Reader::find(document, "$schema")) {
            std::string ignored;
            r_.string(*v, "/$schema", ignored, "must be the path or URL of a JSON Schema");
        }
        // Before the materials: their color textures take its encoding.
        if (const Json* v = Reader::find(document, "color"))
            color(*v, "/color", scene_.color);
        if (const Json* v = Reader::find(document, "camera"))
            camera(*v, "/camera", scene_.camera);
        else
            record_.camera_given = false;
        key_table::read(r_, document, "", key_table::scene_table(), "ambient", scene_.ambient);
        if (Reader::find(document, "background")) {
            record_.background_given = true;
            key_table::read(r_, document, "", key_table::scene_table(), "background",
                            scene_.background);
        }
        if (const Json* v = Reader::find(document, "materials"))
            materials(*v, "/materials");
        if (const Json* v = Reader::find(document, "objects"))
            objects(*v, "/objects");
        if (const Json* v = Reader::find(document, "lights"))
            lights(*v, "/lights");
        const int quality =
            key_table::read_choice(r_, document, "", key_table::scene_table(), "quality");
        if (quality >= 0)
            scene_.quality = static_cast<Quality>(quality);
        if (const Json* v = Reader::find(document, "attenuation_size")) {
            const key_table::Range& range = *key_table::scene_table()["attenuation_size"].range;
            double size = 0.0;
            if (r_.number(*v, "/attenuation_size", size, Check::Positive)) {
                if (size != std::floor(size) || size < range.lo || size > range.hi)
                    r_.error("/attenuation_size",
                             "must be a whole number from " + format_number(range.lo) + " to " +
                                 format_number(range.hi) + ", got " + json_reader::describe(*v));
                else
                    scene_.attenuation_size = static_cast<int>(size);
            }
        }
        if (const Json* v = Reader::find(document, "antialias"))
            antialias(*v);
    }

  private:
    void antialias(const Json& v) {
        double samples = 0.0;
        if (!r_.number(v, "/antialias", samples, Check::Positive))
            return;
        if (samples != std::floor(samples) || samples > antialias_max ||
            !valid_antialias(static_cast<int>(samples)))
            r_.error("/antialias",
                     "must be 1, 2, 4 or 8 samples per pixel, got " + json_reader::describe(v));
        else
            scene_.antialias = static_cast<int>(samples);
    }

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

    int texture(const std::string& path, bool flip_green, bool from_height, bool depth,
                const std::string& json_path, bool srgb = false) {
        Texture wanted;
        wanted.srgb = srgb;
        wanted.path = path;
        wanted.flip_green = flip_green;
        wanted.from_height = from_height;
        wanted.depth = depth;
        wanted.where = here(json_path);
        return textures_.add(std::move(wanted));
    }

    // ---- color ----

    void color(const Json& value, const std::string& pointer, ColorPipeline& out) {
        if (!key_table::object(r_, value, pointer, key_table::color_table()))
            return;
        auto encoding = [&](const char* key, ColorEncoding& encoding_out) {
            if (const Json* v = Reader::find(value, key)) {
                int index = encoding_choice(*v, child(pointer, key));
                if (index >= 0)
                    encoding_out = static_cast<ColorEncoding>(index);
            }
        };
        encoding("textures", out.textures);
        encoding("output", out.output);
        if (const Json* v = Reader::find(value, "exposure_ev")) {
            const key_table::Key& key = key_table::color_table()["exposure_ev"];
            double ev = 0.0;
            if (r_.number(*v, child(pointer, "exposure_ev"), ev)) {
                if (ev < key.range->lo || ev > key.range->hi)
                    r_.wrong(child(pointer, "exposure_ev"),
                             key_table::range_requirement(key) +
                                 " (stops: each doubles or halves the light)",
                             *v);
                else
                    out.exposure_ev = ev;
            }
        }
        const int tone =
            key_table::read_choice(r_, value, pointer, key_table::color_table(), "tone");
        if (tone >= 0)
            out.tone = static_cast<ToneCurve>(tone);
    }

    // "srgb" or "linear". Writers spell it "sRGB" as often as not, and that is too
    // far from "srgb" for the closest-key suggestion: named here.
    int encoding_choice(const Json& value, const std::string& pointer) {
        const std::vector<std::string>& names = color_encoding_names();
        if (value.is_string()) {
            std::string lower = value.get<std::string>();
            for (char& c : lower)
                c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
            auto found = std::find(names.begin(), names.end(), lower);
            if (found != names.end() && *found != value.get<std::string>()) {
                r_.error(pointer, "must be one of \"linear\", \"srgb\", got " +
                                      json_reader::describe(value) + "; did you mean " +
                                      quote(lower) + "? (the names are lower case)");
                return -1;
            }
        }
        return r_.choice(value, pointer, names);
    }

    // A material's "encoding": {"diffuse": "linear"} overrides the scene's
    // "color"/"textures" for one color slot's texture (a texture set that mixes
    // sRGB and linear maps). Returns the encoding of each of encoded_slots().
    std::vector<ColorEncoding> slot_encodings(const Json* value, const std::string& pointer) {
        std::vector<ColorEncoding> encodings(encoded_slots().size(), scene_.color.textures);
        if (!value)
            return encodings;
        if (!value->is_object()) {
            r_.wrong(pointer, "must be an object of slot -> \"srgb\" or \"linear\"", *value);
            return encodings;
        }
        // Normal and height maps hold vectors and heights, never colors: a
        // dedicated message rather than "unknown key".
        Json color_slots = Json::object();
        for (auto it = value->begin(); it != value->end(); ++it) {
            if (it.key() == "normal" || it.key() == "height")
                r_.error(child(pointer, it.key()),
                         it.key() + " maps are always linear data; only diffuse, gloss and "
                                    "emissive textures take an encoding");
            else
                color_slots[it.key()] = it.value();
        }
        key_table::object(r_, color_slots, pointer, key_table::material_encoding_table());
        for (std::size_t i = 0; i < encoded_slots().size(); ++i)
            if (const Json* v = Reader::find(color_slots, encoded_slots()[i])) {
                int index = encoding_choice(*v, child(pointer, encoded_slots()[i]));
                if (index >= 0)
                    encodings[i] = static_cast<ColorEncoding>(index);
            }
        return encodings;
    }

    // ---- animation ----

    void orbit(const Json& value, const std::string& pointer, Orbit& out, OrbitKeys& given) {
        if (!key_table::object(r_, value, pointer, key_table::orbit_table()))
            return;
        Orbit o = out;
        const key_table::Table& keys = key_table::orbit_table();
        given.center = key_table::read(r_, value, pointer, keys, "center", o.center);
        if (const Json* v = Reader::find(value, "axis")) {
            // Only the direction matters, and orbit_basis finds one for any non-zero
            // finite axis, however small or large its components.
            json_reader::read_non_zero_vector(r_, *v, child(pointer, "axis"), o.axis);
        }
        given.radius = key_table::read(r_, value, pointer, keys, "radius", o.radius);
        key_table::read(r_, value, pointer, keys, "period_s", o.period_s);
        given.phase = key_table::read(r_, value, pointer, keys, "phase_deg", o.phase_deg);
        out = o;
    }

    // A PATH of [t, a, b, c] keys; `names` is "x, y, z" or "r, g, b" for messages,
    // the table's "keys" says what the three values must be.
    bool path(const Json& value, const std::string& pointer, Path& out, const std::string& names,
              const key_table::Table& table) {
        if (!key_table::object(r_, value, pointer, table))
            return false;
        const Check check = table["keys"].check;
        const json_reader::Bounds& bounds = table["keys"].bounds;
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
                                       k.value[c], check, bounds) &&
                             ok;
                    if (std::isfinite(k.time)) {
                        if (have_previous && !(k.time > previous)) {
                            r_.error(child(key_pointer, 0),
                                     "key times must be strictly increasing: got " +
                                         json_reader::describe(key[0]) + " after " +
                                         format_number(previous));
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
        const int interpolation =
            key_table::read_choice(r_, value, pointer, table, "interpolation");
        if (interpolation >= 0)
            p.interpolation = static_cast<Interpolation>(interpolation);
        if (key_table::read(r_, value, pointer, table, "loop", p.loop) && p.loop) {
            const Json* keys = Reader::find(value, "keys");
            std::size_t count = keys && keys->is_array() ? keys->size() : 0;
            if (keys && keys->is_array() && count < 2)
                r_.error(child(pointer, "loop"),
                         "a looping path needs at least 2 keys, got " + std::to_string(count));
        }
        if (r_.errors() != errors)
            return false;
        out = std::move(p);
        return true;
    }

    void pulse(const Json& value, const std::string& pointer, std::optional<Pulse>& out) {
        if (!key_table::object(r_, value, pointer, key_table::pulse_table()))
            return;
        Pulse p;
        const key_table::Table& keys = key_table::pulse_table();
        key_table::read(r_, value, pointer, keys, "amplitude", p.amplitude);
        key_table::read(r_, value, pointer, keys, "period_s", p.period_s);
        key_table::read(r_, value, pointer, keys, "phase_deg", p.phase_deg);
        out = p;
    }

    // ---- camera ----

    void camera(const Json& value, const std::string& pointer, Camera& camera) {
        if (!key_table::object(r_, value, pointer, key_table::camera_table()))
            return;
        const bool placed = json_reader::camera_view(r_, value, pointer, camera);
        if (const Json* v = Reader::find(value, "animation")) {
            std::string animation_pointer = child(pointer, "animation");
            camera_animation(*v, animation_pointer, camera);
            if (placed)
                camera_keeps_off_target(camera, animation_pointer);
        }
    }

    // camera_view checks the camera at rest; a moving camera must keep off its target
    // at every time too, or that frame has no view direction (lookAt of a zero vector:
    // a black frame, and a reference that casts every ray from one point). "Off" is
    // further than kMinViewDistance * max(|target|, the largest coordinate the
    // motion reaches), a distance that rounding of those coordinates cannot fake.
    void camera_keeps_off_target(Camera& camera, const std::string& pointer) {
        const glm::dvec3& target = camera.target;
        std::optional<Approach> approach;
        std::string motion_pointer, where, remedy;
        double extent = 0.0;
        if (camera.motion.orbit) {
            const Orbit& o = *camera.motion.orbit;
            extent = magnitude(o.center) + o.radius;
            approach = orbit_approach(o, target);
            motion_pointer = child(pointer, "orbit");
            remedy = "move the orbit's center, axis or radius, or the target";
        } else if (camera.motion.path) {
            for (const PathKey& key : camera.motion.path->keys)
                extent = std::max(extent, magnitude(key.value));
            motion_pointer = child(pointer, "path");
            remedy = "move the path's keys or the target";
        } else {
            return;
        }
        const double limit = kMinViewDistance * std::max(magnitude(target), extent);
        if (camera.motion.path) {
            approach = path_approach(*camera.motion.path, target, limit);
            if (approach)
                where = approach->segment ? " (between keys " + std::to_string(approach->key) +
                                                " and " + std::to_string(approach->key + 1) + ")"
                                          : " (key " + std::to_string(approach->key) + ")";
        }
        if (!approach || approach->distance > limit)
            return;
        r_.error(motion_pointer, "the camera comes within " + short_number(approach->distance) +
                                     " of its target " + format_vector(target) +
                                     " at t = " + short_number(approach->time) + " s" + where +
                                     ", too close for a view direction (it must stay more than " +
                                     short_number(limit) + " away); " + remedy);
        camera.motion = Motion{};
    }

    void camera_animation(const Json& value, const std::string& pointer, Camera& camera) {
        if (!key_table::object(r_, value, pointer, key_table::camera_animation_table()))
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
                   // Coordinates within kCoordinate keep these finite; the defaults may
                   // reach a few times kMaxCoordinate, which single precision still squares.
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
            if (path(*path_json, child(pointer, "path"), p, "x, y, z",
                     key_table::position_path_table()) &&
                !orbit_json)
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
            material.where = here(child(pointer, it.key()));
            material_(it.value(), material.where.pointer, material);
            material_index_.emplace(material.name, static_cast<int>(material_names_.size()));
            material_names_.push_back(material.name);
            scene_.materials.push_back(std::move(material));
        }
    }

    void material_(const Json& value, const std::string& pointer, Material& m) {
        if (!key_table::object(r_, value, pointer, key_table::material_table()))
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
        bool height_is_depth = false;
        const key_table::Table& keys = key_table::material_table();
        key_table::read(r_, value, pointer, keys, "height_is_depth", height_is_depth);
        // A depth map's white is deep: a constant height is inverted here, a
        // texture at load (Texture::depth), so parallax and a derived normal map
        // both see heights.
        if (height_is_depth && m.height.kind == Slot::Kind::Constant)
            m.height.constant = glm::vec3(1.0f) - m.height.constant;
        flip_green = key_table::read_choice(r_, value, pointer, keys, "normal_green") == 1;
        key_table::read(r_, value, pointer, keys, "specular_power", m.specular_power);
        key_table::read(r_, value, pointer, keys, "parallax_scale", m.parallax_scale);
        key_table::read(r_, value, pointer, keys, "parallax_bias", m.parallax_bias);
        key_table::read(r_, value, pointer, keys, "polygon_offset", m.polygon_offset);
        if (const Json* v = Reader::find(value, "program"))
            program(*v, child(pointer, "program"), m);

        const std::vector<ColorEncoding> encodings =
            slot_encodings(Reader::find(value, "encoding"), child(pointer, "encoding"));
        auto srgb_slot = [&](const char* key) {
            for (std::size_t i = 0; i < encoded_slots().size(); ++i)
                if (encoded_slots()[i] == key)
                    return encodings[i] == ColorEncoding::Srgb;
            return false; // normal and height maps: linear data
        };

        // Register textures in slot order; the normal map may be flipped.
        for (SlotRead& s : slots) {
            if (s.slot->kind != Slot::Kind::Texture)
                continue;
            bool flip = s.slot == &m.normal && flip_green;
            bool depth = s.slot == &m.height && height_is_depth;
            s.slot->texture =
                texture(s.path, flip, false, depth, child(pointer, s.key), srgb_slot(s.key));
        }
        // A height map and no normal map (absent or null): derive the normal map from it.
        if (m.normal.kind == Slot::Kind::None && m.height.kind == Slot::Kind::Texture) {
            m.normal = Slot{};
            m.normal.kind = Slot::Kind::Texture;
            m.normal.texture =
                texture(scene_.textures[static_cast<std::size_t>(m.height.texture)].path, false,
                        true, height_is_depth, child(pointer, "height"));
        }
    }

    void program(const Json& value, const std::string& pointer, Material& m) {
        if (!key_table::object(r_, value, pointer, key_table::program_table()))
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

    // An array of more than `limit` entries is one error, and none of them is read.
    bool within_limit(const Json& array, const std::string& pointer, const char* what,
                      std::size_t limit, const char* why = "") {
        if (array.size() <= limit)
            return true;
        r_.error(pointer, std::to_string(array.size()) + " " + what + ", more than the limit of " +
                              std::to_string(limit) + why);
        return false;
    }

    // ---- objects ----

    void objects(const Json& value, const std::string& pointer) {
        if (!value.is_array()) {
            r_.wrong(pointer, "must be an array of objects", value);
            return;
        }
        if (!within_limit(value, pointer, "objects", kMaxObjects))
            return;
        std::map<std::string, std::string> explicit_names; // name -> pointer of its first use
        std::vector<bool> named;
        std::map<std::string, int> mesh_index;
        for (std::size_t i = 0; i < value.size(); ++i) {
            std::string object_pointer = child(pointer, i);
            const Json& o = value[i];
            Object object;
            object.where = here(object_pointer);
            bool has_name = false;
            if (key_table::object(r_, o, object_pointer, key_table::object_table())) {
                if (const Json* v = r_.required(o, object_pointer, "mesh")) {
                    std::string mesh;
                    if (r_.non_empty_string(*v, child(object_pointer, "mesh"), mesh,
                                            "must be a non-empty path to an OBJ file")) {
                        object.mesh_path = resolve(mesh);
                        auto [it, inserted] = mesh_index.emplace(
                            object.mesh_path, static_cast<int>(scene_.mesh_paths.size()));
                        if (inserted) {
                            scene_.mesh_paths.push_back(object.mesh_path);
                            scene_.mesh_sources.push_back(here(child(object_pointer, "mesh")));
                        }
                        object.mesh = it->second;
                    }
                }
                if (const Json* v = Reader::find(o, "material"))
                    object.material = material_reference(*v, child(object_pointer, "material"));
                if (const Json* v = Reader::find(o, "name"))
                    has_name = unique_name(*v, child(object_pointer, "name"), "object", object.name,
                                           explicit_names);
                const key_table::Table& keys = key_table::object_table();
                key_table::read(r_, o, object_pointer, keys, "position", object.position);
                key_table::read(r_, o, object_pointer, keys, "rotation_deg", object.rotation_deg);
                key_table::read(r_, o, object_pointer, keys, "scale", object.scale);
                key_table::read(r_, o, object_pointer, keys, "uv_scale", object.uv_scale);
                key_table::read(r_, o, object_pointer, keys, "cast_shadows", object.cast_shadows);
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
        auto found = material_index_.find(name);
        if (found != material_index_.end())
            return found->second;
        if (r_.muted()) {
            r_.error("", ""); // counted, not shown: spare the suggestion over every name
            return -1;
        }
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
        if (!within_limit(value, pointer, "lights", kMaxLights,
                          " (the light passes' single-precision sum stays finite for at most "
                          "that many)"))
            return;
        std::map<std::string, std::string> explicit_names;
        std::vector<bool> named;
        for (std::size_t i = 0; i < value.size(); ++i) {
            std::string light_pointer = child(pointer, i);
            const Json& l = value[i];
            Light light;
            light.where = here(light_pointer);
            bool has_name = false;
            if (key_table::object(r_, l, light_pointer, key_table::light_table())) {
                if (const Json* v = Reader::find(l, "name"))
                    has_name = unique_name(*v, child(light_pointer, "name"), "light", light.name,
                                           explicit_names);
                const key_table::Table& keys = key_table::light_table();
                key_table::read(r_, l, light_pointer, keys, "position", light.position);
                key_table::read(r_, l, light_pointer, keys, "color", light.color);
                key_table::read(r_, l, light_pointer, keys, "intensity", light.intensity);
                key_table::read(r_, l, light_pointer, keys, "radius", light.radius);
                key_table::read(r_, l, light_pointer, keys, "shadows", light.shadows);
                const int type = key_table::read_choice(r_, l, light_pointer, keys, "type");
                if (type >= 0)
                    light.type = static_cast<LightType>(type);
                light_shape(l, light_pointer, light);
                if (const Json* v = Reader::find(l, "animation"))
                    light_animation(*v, child(light_pointer, "animation"), light);
                light_power(light, light_pointer, Reader::find(l, "color") != nullptr);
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

    // The most a light sends to the GPU, its largest color component (at rest or a key
    // of its color path; a Catmull-Rom overshoot stays below 1.3 times the largest key,
    // inside kMaxLightPower's margin) x intensity x the pulse's peak, must stay within
    // kMaxLightPower, however fine each factor is alone. Judged on the values read, so
    // a factor already reported wrong counts at its default.
    void light_power(const Light& light, const std::string& pointer, bool color_given) {
        double color = -1.0;
        std::string source;
        // `first`: the index of the red component in the JSON array at `where`.
        auto consider = [&](const glm::dvec3& value, const std::string& where, std::size_t first) {
            for (int c = 0; c < 3; ++c)
                if (value[c] > color) {
                    color = value[c];
                    source = child(where, first + static_cast<std::size_t>(c));
                }
        };
        consider(light.color, child(pointer, "color"), 0);
        if (!color_given)
            source = "the default color";
        if (light.color_path) {
            const std::string keys = child(child(child(pointer, "animation"), "color"), "keys");
            for (std::size_t k = 0; k < light.color_path->keys.size(); ++k)
                consider(light.color_path->keys[k].value, child(keys, k), 1);
        }
        const double peak = light.pulse ? 1.0 + std::fabs(light.pulse->amplitude) : 1.0;
        const double power = color * light.intensity * peak;
        if (power <= kMaxLightPower)
            return;
        std::string message = "light power too large: color * intensity * pulse peak ";
        message += "(1 + |amplitude|) = " + format_number(color) + " (" + source + ") * " +
                   format_number(light.intensity) + " * " + short_number(peak) + " = ";
        message += std::isfinite(power) ? short_number(power) : std::string("more than 1e+308");
        message += "; it must be at most " + format_number(kMaxLightPower) +
                   " so that the light passes stay finite in single precision; lower the "
                   "intensity or the color";
        r_.error(pointer, message);
    }

    // The keys of a light that depend on its type. A key another type reads is an
    // error here, as an unknown key is: a directional light's "position" would
    // otherwise be silently meaningless.
    void light_shape(const Json& l, const std::string& pointer, Light& light) {
        const key_table::Table& keys = key_table::light_table();
        const char* type = light_type_names()[static_cast<std::size_t>(light.type)].c_str();
        std::vector<const char*> unused;
        if (light.type != LightType::Spot)
            unused = {"target", "fov_deg", "aspect", "texture"};
        if (light.type == LightType::Directional)
            unused.insert(unused.end(), {"position", "radius"});
        else
            unused.push_back("direction");
        for (const char* key : unused)
            if (Reader::find(l, key))
                r_.error(child(pointer, key),
                         std::string("does not apply to a ") + type + " light (see \"type\")");
        if (light.type == LightType::Spot) {
            if (!Reader::find(l, "target"))
                r_.error(pointer, "a spot light needs \"target\", the point it aims at");
            else if (key_table::read(r_, l, pointer, keys, "target", light.target) &&
                     light.target == light.position)
                r_.error(child(pointer, "target"),
                         "is the spot's position: the spot has no direction");
            key_table::read(r_, l, pointer, keys, "fov_deg", light.fov_deg);
            key_table::read(r_, l, pointer, keys, "aspect", light.aspect);
            std::string path;
            if (const Json* v = Reader::find(l, "texture");
                v && r_.non_empty_string(*v, child(pointer, "texture"), path)) {
                Texture wanted;
                wanted.path = resolve(path);
                wanted.srgb = scene_.color.textures == ColorEncoding::Srgb;
                wanted.clamp = true; // the pyramid's edge is the image's edge
                wanted.where = here(child(pointer, "texture"));
                light.texture = textures_.add(std::move(wanted));
            }
        }
        if (light.type == LightType::Directional) {
            const Json* v = Reader::find(l, "direction");
            glm::dvec3 direction, unit;
            if (!v)
                r_.error(pointer, "a directional light needs \"direction\", where it shines");
            else if (r_.vector(*v, child(pointer, "direction"), direction)) {
                if (!normalize_direction(direction, unit))
                    r_.wrong(child(pointer, "direction"), "must be a non-zero vector", *v);
                else
                    light.direction = direction;
            }
        }
    }

    void light_animation(const Json& value, const std::string& pointer, Light& light) {
        if (!key_table::object(r_, value, pointer, key_table::light_animation_table()))
            return;
        if (light.type == LightType::Directional)
            for (const char* key : {"orbit", "path"})
                if (Reader::find(value, key))
                    r_.error(child(pointer, key),
                             "does not apply to a directional light: it has no position");
        if (const Json* v = Reader::find(value, "target")) {
            const std::string at = child(pointer, "target");
            if (light.type != LightType::Spot)
                r_.error(at, "does not apply to a " +
                                 light_type_names()[static_cast<std::size_t>(light.type)] +
                                 " light: only a spot has a target");
            else if (key_table::object(r_, *v, at, key_table::target_animation_table()))
                motion(*v, at, light.target_motion,
                       [](Orbit&, const OrbitKeys&, const std::string&) { return true; });
        }
        motion(value, pointer, light.motion,
               [](Orbit&, const OrbitKeys&, const std::string&) { return true; });
        if (const Json* v = Reader::find(value, "pulse"))
            pulse(*v, child(pointer, "pulse"), light.pulse);
        if (const Json* v = Reader::find(value, "color")) {
            Path p;
            if (path(*v, child(pointer, "color"), p, "r, g, b", key_table::color_path_table()))
                light.color_path = std::move(p);
        }
    }

    // The entity at `pointer` of this scene file.
    Provenance here(const std::string& pointer) const { return {r_.file(), 0, 0, pointer}; }

    Reader r_;
    Scene& scene_;
    LoadRecord& record_;
    fs::path directory_;
    std::vector<std::string> material_names_;
    std::unordered_map<std::string, int> material_index_; // name -> index in material_names_
    TextureRegistry textures_{scene_};
};

} // namespace

Scene parse_scene(const std::string& path, Diagnostics& diag, const LoadOptions& options,
                  LoadRecord* record) {
    const LoadOptions given = options; // `options` may be the record's own
    LoadRecord own;
    LoadRecord& kept = record ? *record : own;
    kept = LoadRecord{};
    kept.options = given;
    Scene scene;
    scene.file = path;
    fs::path directory = fs::path(path).parent_path().lexically_normal();
    scene.directory = directory.empty() ? "." : directory.string();
    try {
        Json document;
        if (!json_reader::read_json_file(path, "scene file", document, diag, options.confinement))
            return scene;
        SceneParser(path, diag, scene, kept).parse(document);
    } catch (const std::exception& ex) { // never expected; never let one escape
        diag.error(path, "", std::string("internal error while reading the scene: ") + ex.what());
    }
    return scene;
}

} // namespace lanterne
