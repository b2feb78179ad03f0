// The key tables of scene files and capture scripts. Descriptions are the README's
// ("Scene format", "Capture scripts and reports"), for editors to show as you type.
#include "io/key_table.h"

#include "scene/color.h"
#include "scene/scene.h"

#include <cfloat>
#include <stdexcept>

namespace lanterne::key_table {

namespace {

using json_reader::kCoordinate;
using json_reader::kLength;
using json_reader::kNormalFloat;
using json_reader::kParallax;

// The largest capture size, each side.
constexpr int kMaxCaptureSide = 16384;

Key number(std::string name, Check check, Bounds bounds, std::string default_json,
           std::string description) {
    Key k;
    k.name = std::move(name);
    k.shape = Shape::Number;
    k.check = check;
    k.bounds = bounds;
    k.default_json = std::move(default_json);
    k.description = std::move(description);
    return k;
}

Key ranged(std::string name, Shape shape, Range range, std::string default_json,
           std::string description) {
    Key k;
    k.name = std::move(name);
    k.shape = shape;
    k.range = range;
    k.default_json = std::move(default_json);
    k.description = std::move(description);
    return k;
}

Key vector(std::string name, Shape shape, int count, Check check, Bounds bounds,
           std::string default_json, std::string description) {
    Key k = number(std::move(name), check, bounds, std::move(default_json), std::move(description));
    k.shape = shape;
    k.count = count;
    return k;
}

Key plain(std::string name, Shape shape, std::string default_json, std::string description) {
    Key k;
    k.name = std::move(name);
    k.shape = shape;
    k.default_json = std::move(default_json);
    k.description = std::move(description);
    return k;
}

Key choice(std::string name, std::vector<std::string> choices, std::string default_json,
           std::string description) {
    Key k = plain(std::move(name), Shape::Choice, std::move(default_json), std::move(description));
    k.choices = std::move(choices);
    return k;
}

Key nested(std::string name, Shape shape, const Table& table, std::string description) {
    Key k = plain(std::move(name), shape, "", std::move(description));
    k.table = &table;
    return k;
}

Key required(Key k) {
    k.required = true;
    return k;
}

Key non_empty(Key k) {
    k.non_empty = true;
    return k;
}

Key schema_key() {
    return plain("$schema", Shape::String, "",
                 "the JSON Schema editors check this file against, e.g. "
                 "\"../configs/schema/scene.schema.json\"; the loader ignores it");
}

// The keys a capture frame's camera shares with the scene camera.
std::vector<Key> view_keys() {
    return {
        vector("position", Shape::Vector, 3, Check::Any, kCoordinate, "[0, 1.6, 4]",
               "eye position, each coordinate in [-1e18, 1e18]"),
        vector("target", Shape::Vector, 3, Check::Any, kCoordinate, "[0, 1, 0]",
               "point looked at, each coordinate in [-1e18, 1e18]; away from position"),
        plain("up", Shape::Direction, "[0, 1, 0]",
              "up direction, any non-zero vector not along the view; not given, a camera looking "
              "straight up or down takes [0, 0, -1] (with a warning)"),
        ranged("fov_y_deg", Shape::Number, {0.0, 180.0, true}, "60",
               "vertical field of view in degrees, in (0, 180), with 1/tan(fov_y_deg/2) below "
               "1e18 (at least 1.2e-16)"),
        number("near", Check::Positive, kLength, "",
               "near clip plane, 0 < near < far, at least 1e-18; not given: half the depth of "
               "the scene bounds' nearest corner at each frame, at least far / 10000"),
        number("far", Check::Any, kCoordinate, "",
               "far clip plane, greater than near, at most 1e18; not given: 1.1 times the "
               "depth of the scene bounds' farthest corner at each frame"),
    };
}

Table make_path(std::string name, std::string values, Check check, Bounds bounds,
                std::string description) {
    Key keys = vector("keys", Shape::PathKeys, 4, check, bounds, "",
                      "keys [t, " + values + "] in strictly increasing time");
    return {std::move(name),
            std::move(description),
            {required(keys),
             choice("interpolation", {"step", "linear", "catmull-rom"}, "\"linear\"",
                    "how values between keys are found"),
             plain("loop", Shape::Boolean, "false",
                   "repeat the path with period last t - first t (needs at least 2 keys)")},
            {}};
}

} // namespace

std::vector<std::string> Table::names() const {
    std::vector<std::string> out;
    for (const Key& k : keys)
        out.push_back(k.name);
    return out;
}

const Key& Table::operator[](const std::string& key) const {
    for (const Key& k : keys)
        if (k.name == key)
            return k;
    throw std::logic_error("key table " + name + " has no key " + key);
}

const Table& orbit_table() {
    static const Table t{
        "orbit",
        "ORBIT: a circle around center, turning right-handedly about axis; at angle 0 the point "
        "lies along +X (or +Z when the axis is close to X)",
        {vector("center", Shape::Vector, 3, Check::Any, kCoordinate, "[0, 0, 0]",
                "the orbit's center, each coordinate in [-1e18, 1e18] (a camera's defaults to the "
                "point of the axis through its target)"),
         plain("axis", Shape::Direction, "[0, 1, 0]", "any non-zero vector"),
         number("radius", Check::NonNegative, kCoordinate, "1",
                "at most 1e18 (a camera's defaults to its distance from the center)"),
         number("period_s", Check::Positive, {}, "10", "seconds per turn"),
         number("phase_deg", Check::Any, {}, "0", "the angle at time 0")},
        {}};
    return t;
}

const Table& position_path_table() {
    static const Table t = make_path("position_path", "x, y, z", Check::Any, kCoordinate,
                                     "PATH of positions: coordinates in [-1e18, 1e18]; before "
                                     "the first key the first value holds, after the last the "
                                     "last, unless loop");
    return t;
}

const Table& color_path_table() {
    static const Table t = make_path("color_path", "r, g, b", Check::NonNegative, {},
                                     "PATH of linear RGB colors, each >= 0");
    return t;
}

const Table& pulse_table() {
    static const Table t{
        "pulse",
        "PULSE: intensity times 1 + amplitude * sin(2 pi t / period + phase), never below zero",
        {number("amplitude", Check::Any, {}, "0", "the pulse's amplitude"),
         number("period_s", Check::Positive, {}, "1", "seconds per pulse"),
         number("phase_deg", Check::Any, {}, "0", "the phase at time 0")},
        {}};
    return t;
}

const Table& camera_animation_table() {
    static const Table t{
        "camera_animation",
        "{\"orbit\": ORBIT} or {\"path\": PATH} (positions); the camera keeps "
        "looking at target",
        {nested("orbit", Shape::Object, orbit_table(), "the camera's orbit"),
         nested("path", Shape::Object, position_path_table(), "the camera's path")},
        {{"orbit", "path"}}};
    return t;
}

const Table& camera_table() {
    static const Table t = [] {
        Table table{"camera", "the camera", view_keys(), {}};
        table.keys.push_back(nested("animation", Shape::Object, camera_animation_table(),
                                    "{\"orbit\": ORBIT} or {\"path\": PATH}; the camera keeps "
                                    "looking at target"));
        return table;
    }();
    return t;
}

const Table& color_table() {
    static const Table t{
        "color",
        "the color pipeline: texture and output encodings, exposure and tone curve",
        {choice("textures", color_encoding_names(), "\"linear\"",
                "the encoding of color textures (diffuse, gloss, emissive)"),
         choice("output", color_encoding_names(), "\"linear\"", "the encoding of the output"),
         ranged("exposure_ev", Shape::Number, {-exposure_ev_limit, exposure_ev_limit, false}, "0",
                "stops: each doubles or halves the light"),
         choice("tone", tone_curve_names(), "\"clamp\"", "the tone curve")},
        {}};
    return t;
}

const Table& program_table() {
    static const Table t{
        "program",
        "your own ARB light-pass programs",
        {required(plain("vertex", Shape::NonEmptyString, "", "path to an ARB vertex program")),
         required(plain("fragment", Shape::NonEmptyString, "", "path to an ARB fragment program"))},
        {}};
    return t;
}

const Table& material_encoding_table() {
    static const Table t{
        "material_encoding",
        "the encoding of this material's color textures, for a texture set that mixes sRGB and "
        "linear maps; normal and height maps are always linear data",
        {choice("diffuse", color_encoding_names(), "", "the diffuse texture's encoding"),
         choice("gloss", color_encoding_names(), "", "the gloss texture's encoding"),
         choice("emissive", color_encoding_names(), "", "the emissive texture's encoding")},
        {}};
    return t;
}

const Table& material_table() {
    static const Table t{
        "material",
        "a material; a SLOT is a texture path (PNG, JPEG, TGA, BMP), a constant color [r, g, b], "
        "a number v meaning [v, v, v], or null (absent)",
        {plain("diffuse", Shape::Slot, "1", "SLOT: color at full light, without baked lighting"),
         plain("normal", Shape::Slot, "null",
               "SLOT: tangent-space normal map (OpenGL convention: green points to +v)"),
         choice("normal_green", {"up", "down"}, "\"up\"",
                "\"down\" for DirectX-convention normal maps (green channel flipped at load)"),
         plain("height", Shape::Slot, "null",
               "SLOT: height map (red channel) for parallax; with no normal, the normal map is "
               "derived from it"),
         plain("polygon_offset", Shape::Boolean, "false",
               "true for a decal: drawn a little toward the eye in every pass (Doom 3's "
               "polygonOffset), so it shows over the surface in its plane"),
         plain("height_is_depth", Shape::Boolean, "false",
               "true when the height map is a depth map (white is deep, black high)"),
         plain("gloss", Shape::Slot, "null",
               "SLOT: RGB specular color, so highlights can be colored"),
         plain("emissive", Shape::Slot, "null",
               "SLOT: light the surface emits, added in the ambient pass"),
         number("specular_power", Check::Positive, kNormalFloat, "8",
                "Blinn-Phong exponent, > 0 and a normal float: in [1.18e-38, 3.4e38]"),
         number("parallax_scale", Check::Any, kParallax, "0.04",
                "uv' = uv + (height * scale + bias) * V.xy; in [-1e18, 1e18]"),
         number("parallax_bias", Check::Any, kParallax, "-0.02",
                "uv' = uv + (height * scale + bias) * V.xy; in [-1e18, 1e18]"),
         nested("program", Shape::Object, program_table(),
                "{\"vertex\": \"my.vp\", \"fragment\": \"my.fp\"}: your own ARB light-pass "
                "programs"),
         nested("encoding", Shape::Object, material_encoding_table(),
                "{\"diffuse\": \"linear\"}: the encoding of this material's diffuse, gloss or "
                "emissive texture (default: the scene's color/textures)")},
        {}};
    return t;
}

const Table& object_table() {
    static const Table t{
        "object",
        "an object to draw",
        {required(plain("mesh", Shape::NonEmptyString, "",
                        "OBJ file (polygons are triangulated; all shapes and groups are drawn)")),
         plain("material", Shape::String, "",
               "a name from materials; without it, the OBJ's MTL materials are used"),
         plain("name", Shape::NonEmptyString, "",
               "shown in reports (default: the mesh file's stem)"),
         vector("position", Shape::Vector, 3, Check::Any, kCoordinate, "[0, 0, 0]",
                "translation, each coordinate in [-1e18, 1e18]"),
         vector("rotation_deg", Shape::Vector, 3, Check::Any, {}, "[0, 0, 0]",
                "Euler XYZ in degrees (X applied first)"),
         vector("scale", Shape::NumberOrVector, 3, Check::NonZero, kLength, "1",
                "a number or [x, y, z], each of magnitude in [1e-18, 1e18]"),
         vector("uv_scale", Shape::NumberOrVector, 2, Check::NonZero, kNormalFloat, "[1, 1]",
                "multiplies texture coordinates (a number or [u, v]), each of magnitude in "
                "[1.18e-38, 3.4e38]"),
         plain("cast_shadows", Shape::Boolean, "true",
               "blocks the light of lights with \"shadows\": true (a stencil shadow volume)")},
        {}};
    return t;
}

const Table& target_animation_table() {
    static const Table t{
        "target_animation",
        "{\"orbit\": ORBIT} or {\"path\": PATH}: the motion of a spot's target",
        {nested("orbit", Shape::Object, orbit_table(), "the target's orbit"),
         nested("path", Shape::Object, position_path_table(), "the target's path")},
        {{"orbit", "path"}}};
    return t;
}

const Table& light_animation_table() {
    static const Table t{
        "light_animation",
        "orbit or path (position), pulse (intensity), color (a PATH of [t, r, g, b] keys), "
        "target (a spot's target: orbit or path)",
        {nested("orbit", Shape::Object, orbit_table(), "the light's orbit"),
         nested("path", Shape::Object, position_path_table(), "the light's path"),
         nested("pulse", Shape::Object, pulse_table(), "the intensity's pulse"),
         nested("color", Shape::Object, color_path_table(), "the color over time"),
         nested("target", Shape::Object, target_animation_table(),
                "spot lights: {\"orbit\": ORBIT} or {\"path\": PATH} moving the target")},
        {{"orbit", "path"}}};
    return t;
}

const Table& light_table() {
    static const Table t{
        "light",
        "a point, spot or directional light",
        {plain("name", Shape::NonEmptyString, "", "shown in reports (default: light<i>)"),
         choice("type", light_type_names(), "\"point\"",
                "\"point\", \"spot\" (a pyramid toward target, with a projected texture) or "
                "\"directional\" (one direction everywhere, no falloff)"),
         vector("target", Shape::Vector, 3, Check::Any, kCoordinate, "",
                "spot, required: the point it aims at, away from position; each coordinate in "
                "[-1e18, 1e18]"),
         ranged("fov_deg", Shape::Number, {spot_fov_min_deg, spot_fov_max_deg, false}, "45",
                "spot: the pyramid's full vertical angle in degrees, from 1 to 170"),
         ranged("aspect", Shape::Number, {spot_aspect_min, spot_aspect_max, false}, "1",
                "spot: the pyramid's width over its height, from 0.01 to 100"),
         plain("texture", Shape::NonEmptyString, "",
               "spot: the image it projects (PNG, JPEG, TGA, BMP), clamped, black outside the "
               "pyramid (default: white)"),
         plain("direction", Shape::Direction, "",
               "directional, required: the direction the light travels, any non-zero vector"),
         vector("position", Shape::Vector, 3, Check::Any, kCoordinate, "[0, 0, 0]",
                "rest position (used when no motion is given), each coordinate in [-1e18, 1e18]"),
         vector("color", Shape::Vector, 3, Check::NonNegative, {}, "[1, 1, 1]",
                "linear RGB, each >= 0"),
         number("intensity", Check::NonNegative, {}, "1",
                ">= 0, multiplies the color; color * intensity * the pulse's peak must be at "
                "most 1e30"),
         number("radius", Check::Positive, kLength, "5",
                "reach in world units, in [1e-18, 1e18]; attenuation is clamp(1 - (d/r)^2, 0, 1), "
                "for a spot d is the depth along its axis"),
         plain("shadows", Shape::Boolean, "false",
               "objects with cast_shadows block this light (stencil shadow volumes; off, the "
               "light passes through objects as in the tutorial and costs no stencil work)"),
         nested("animation", Shape::Object, light_animation_table(),
                "orbit or path (position), pulse (intensity), color (a PATH of [t, r, g, b] "
                "keys)")},
        {}};
    return t;
}

// A color stored as float (the ambient): the schema states the single-precision
// limit that the reader checks.
constexpr json_reader::Bounds kSingleColor{0.0, FLT_MAX, "", "the largest single-precision number"};

const Table& scene_table() {
    static const Table t{
        "scene",
        "A Lanterne scene: paths are relative to the scene file; right-handed, Y up, meters, "
        "linear RGB, angles in degrees",
        {schema_key(),
         nested("camera", Shape::Object, camera_table(),
                "the camera (default: framed to the scene)"),
         vector("ambient", Shape::NumberOrVector, 3, Check::NonNegative, kSingleColor,
                "[0.08, 0.08, 0.1]",
                "ambient light color (a number v means [v, v, v]); the ambient pass draws "
                "ambient * diffuse + emissive"),
         vector("background", Shape::NumberOrVector, 3, Check::NonNegative, kSingleColor,
                "[0, 0, 0]",
                "linear RGB of the pixels no object covers (a number v means [v, v, v]), "
                "exposed, tone-mapped and encoded as the lit ones; a scene without \"camera\" "
                "defaults to grey [0.18, 0.18, 0.18]"),
         nested("materials", Shape::MapOf, material_table(), "name -> material"),
         nested("objects", Shape::ArrayOf, object_table(), "the objects to draw"),
         nested("lights", Shape::ArrayOf, light_table(),
                "point, spot and directional lights; none: a default light at the camera"),
         choice("quality", quality_names(), "\"fast\"", "the quality tier"),
         ranged("attenuation_size", Shape::Integer,
                {double(attenuation_size_min), double(attenuation_size_max), false}, "",
                "side of the 3D attenuation texture, 16 to 128 (default: the tier's)"),
         ranged("antialias", Shape::Integer, {1.0, double(antialias_max), false}, "1",
                "multisampling: 1 (off), 2, 4 or 8 samples per pixel"),
         nested("color", Shape::Object, color_table(),
                "the color pipeline (default: all linear, exposure 0, clamp)")},
        {}};
    return t;
}

const Table& frame_camera_table() {
    static const Table t{"frame_camera",
                         "replaces the scene camera for this frame; keys it leaves out keep the "
                         "scene camera's",
                         view_keys(),
                         {}};
    return t;
}

const Table& frame_table() {
    static const Table t{
        "frame",
        "a frame to render",
        {number("time", Check::Any, {}, "0", "scene time in seconds"),
         plain("name", Shape::FileName, "",
               "the PNG's stem, letters, digits, '-', '_' and '.' (default: frame_0000, ...)"),
         nested("camera", Shape::Object, frame_camera_table(),
                "replaces the scene camera for this frame")},
        {}};
    return t;
}

const Table& capture_table() {
    static const Table t = [] {
        Key size = ranged("size", Shape::Size, {1.0, double(kMaxCaptureSide), false}, "",
                          "[width, height] in pixels, each a positive integer at most 16384");
        size.count = 2;
        Key schema = schema_key();
        schema.description = "the JSON Schema editors check this file against, e.g. "
                             "\"../schema/capture.schema.json\"; the loader ignores it";
        return Table{"capture",
                     "A Lanterne capture script: which frames to render, at what size, from which "
                     "camera",
                     {schema, size,
                      required(non_empty(nested("frames", Shape::ArrayOf, frame_table(),
                                                "the frames to render, in order")))},
                     {}};
    }();
    return t;
}

std::string range_requirement(const Key& key) {
    const Range& r = *key.range;
    if (r.open)
        return "must be a number in (" + format_number(r.lo) + ", " + format_number(r.hi) + ")";
    return "must be from " + format_number(r.lo) + " to " + format_number(r.hi);
}

bool object(Reader& r, const Json& value, const std::string& pointer, const Table& table) {
    return r.object(value, pointer, table.names());
}

namespace {

template <typename T>
bool read_number(Reader& r, const Json& object, const std::string& pointer, const Table& table,
                 const std::string& name, T& out) {
    const Json* v = Reader::find(object, name);
    if (!v)
        return false;
    const Key& key = table[name];
    if (key.range) {
        // A ranged key: within its range, or the range is the message.
        const Range& range = *key.range;
        const double x = v->is_number() ? v->get<double>() : std::nan("");
        const bool inside =
            range.open ? x > range.lo && x < range.hi : x >= range.lo && x <= range.hi;
        if (!inside) {
            r.wrong(json_reader::child(pointer, name), range_requirement(key), *v);
            return false;
        }
        out = static_cast<T>(x);
        return true;
    }
    return r.number(*v, json_reader::child(pointer, name), out, key.check, key.bounds);
}

} // namespace

bool read(Reader& r, const Json& object, const std::string& pointer, const Table& table,
          const std::string& key, double& out) {
    return read_number(r, object, pointer, table, key, out);
}

bool read(Reader& r, const Json& object, const std::string& pointer, const Table& table,
          const std::string& key, float& out) {
    return read_number(r, object, pointer, table, key, out);
}

bool read(Reader& r, const Json& object, const std::string& pointer, const Table& table,
          const std::string& key, bool& out) {
    const Json* v = Reader::find(object, key);
    table[key]; // a key the table lacks is a programming error, found here
    return v && r.boolean(*v, json_reader::child(pointer, key), out);
}

int read_choice(Reader& r, const Json& object, const std::string& pointer, const Table& table,
                const std::string& key) {
    const Json* v = Reader::find(object, key);
    const Key& k = table[key];
    return v ? r.choice(*v, json_reader::child(pointer, key), k.choices) : -1;
}

} // namespace lanterne::key_table
