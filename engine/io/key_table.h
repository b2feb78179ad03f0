// Private to engine/scene: one table per JSON object of a scene or capture script,
// holding each key's shape, range, choices, description and default. The validator
// (scene_parse.cpp, capture_script.cpp) reads its key sets, number checks and choices
// from these tables, and the JSON Schema (schema.cpp) is generated from them, so an
// editor's completion and the loader cannot disagree about what a key accepts.
#pragma once

#include "io/json_reader.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lanterne::key_table {

using json_reader::Bounds;
using json_reader::Check;
using json_reader::Json;
using json_reader::Reader;

enum class Shape {
    Number,  // `check` and `bounds`, or `range`
    Integer, // a whole number in `range`
    Boolean,
    String,         // any string
    NonEmptyString, // a path or a name
    FileName,       // letters, digits, '-', '_', '.' (a capture frame's PNG stem)
    Choice,         // one of `choices`
    Vector,         // `count` numbers, each meeting `check` and `bounds`
    NumberOrVector, // a number v meaning [v, v, ...] or `count` numbers
    Direction,      // 3 numbers, not all zero
    Slot,           // a texture path, a color [r, g, b], a number or null
    PathKeys,       // a non-empty array of [t, a, b, c], a, b, c meeting `check` and `bounds`
    Size,           // `count` whole numbers in `range`
    Object,         // the object `table`
    ArrayOf,        // an array of `table` objects
    MapOf,          // name -> `table` object
};

// Closed [lo, hi], or open (lo, hi).
struct Range {
    double lo = 0.0;
    double hi = 0.0;
    bool open = false;
};

struct Table;

struct Key {
    std::string name;
    Shape shape = Shape::Number;
    std::string description;
    std::string default_json; // JSON text; empty when the default is computed
    Check check = Check::Any;
    Bounds bounds{};
    std::optional<Range> range;
    int count = 0;
    std::vector<std::string> choices;
    const Table* table = nullptr;
    bool required = false;
    bool non_empty = false; // ArrayOf: at least one element
};

struct Table {
    std::string name; // the schema's $defs entry
    std::string description;
    std::vector<Key> keys;
    // Pairs of keys an object may not both have.
    std::vector<std::pair<std::string, std::string>> exclusive;

    std::vector<std::string> names() const;
    // The key `name`; a name missing from the table is a programming error (throws).
    const Key& operator[](const std::string& name) const;
};

// Scene files.
const Table& scene_table();
const Table& color_table();
const Table& camera_table();
const Table& camera_animation_table();
const Table& orbit_table();
const Table& position_path_table();
const Table& color_path_table();
const Table& pulse_table();
const Table& material_table();
const Table& material_encoding_table();
const Table& program_table();
const Table& object_table();
const Table& light_table();
const Table& light_animation_table();
const Table& target_animation_table();

// Capture scripts.
const Table& capture_table();
const Table& frame_table();
const Table& frame_camera_table();

// "must be a number in (0, 180)" for a Number key with a `range`.
std::string range_requirement(const Key& key);

// Validating reads through the tables: each finds member `key` of `object` (at
// `pointer`), reads it as the table says and returns whether it was present and
// valid; on failure `out` keeps its value, as with the Reader.
bool object(Reader& r, const Json& value, const std::string& pointer, const Table& table);
bool read(Reader& r, const Json& object, const std::string& pointer, const Table& table,
          const std::string& key, double& out);
bool read(Reader& r, const Json& object, const std::string& pointer, const Table& table,
          const std::string& key, float& out);
bool read(Reader& r, const Json& object, const std::string& pointer, const Table& table,
          const std::string& key, bool& out);
// Choice keys: the index of the choice, or -1 when absent or invalid.
int read_choice(Reader& r, const Json& object, const std::string& pointer, const Table& table,
                const std::string& key);

template <int N, typename T>
bool read(Reader& r, const Json& object, const std::string& pointer, const Table& table,
          const std::string& name, glm::vec<N, T, glm::defaultp>& out) {
    const Json* v = Reader::find(object, name);
    if (!v)
        return false;
    const Key& key = table[name];
    const std::string at = json_reader::child(pointer, name);
    if (key.shape == Shape::NumberOrVector)
        return r.number_or_vector(*v, at, out, key.check, key.bounds);
    return r.vector(*v, at, out, key.check, key.bounds);
}

} // namespace lanterne::key_table
