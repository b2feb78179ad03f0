// JSON Schema generation from the key tables (key_table.h). Each table is one
// entry of "$defs"; a key's shape maps to the schema keywords that accept what the
// validator accepts. Checks the tables do not hold (a camera away from its target,
// strictly increasing path times, a light's total power, unique names, files that
// exist) stay the loader's: the schema accepts a superset of valid scenes and
// rejects every wrong key, type and out-of-range number.
#include "io/schema.h"

#include "io/key_table.h"

#include <cfloat>
#include <set>

namespace lanterne {

namespace {

using key_table::Key;
using key_table::Shape;
using key_table::Table;
using Json = nlohmann::ordered_json;

Json definition_ref(const Table& table) {
    return Json{{"$ref", "#/$defs/" + table.name}};
}

// A number meeting `check` and `bounds` (Reader::number's rules).
Json number_schema(json_reader::Check check, const json_reader::Bounds& bounds) {
    using json_reader::Check;
    Json out = {{"type", "number"}};
    const bool has_max = bounds.max < DBL_MAX;
    const bool has_min = bounds.min > 0.0;
    switch (check) {
    case Check::Positive:
        if (has_min)
            out["minimum"] = bounds.min;
        else
            out["exclusiveMinimum"] = 0;
        if (has_max)
            out["maximum"] = bounds.max;
        break;
    case Check::NonNegative:
        out["minimum"] = 0;
        if (has_max)
            out["maximum"] = bounds.max;
        break;
    case Check::NonZero:
        if (has_min) {
            const double max = has_max ? bounds.max : DBL_MAX;
            out["anyOf"] = Json::array({Json{{"minimum", bounds.min}, {"maximum", max}},
                                        Json{{"minimum", -max}, {"maximum", -bounds.min}}});
        } else {
            out["not"] = Json{{"const", 0}};
            if (has_max) {
                out["minimum"] = -bounds.max;
                out["maximum"] = bounds.max;
            }
        }
        break;
    case Check::Any:
        if (has_max) {
            out["minimum"] = -bounds.max;
            out["maximum"] = bounds.max;
        }
        break;
    }
    return out;
}

Json array_of(const Json& item, int count) {
    return Json{{"type", "array"}, {"items", item}, {"minItems", count}, {"maxItems", count}};
}

Json slot_schema() {
    // A constant color's components are floats, at most 3.4e38.
    json_reader::Bounds single{0.0, FLT_MAX, "", ""};
    const Json component = number_schema(json_reader::Check::NonNegative, single);
    return Json{
        {"anyOf", Json::array({Json{{"type", "null"}}, Json{{"type", "string"}, {"minLength", 1}},
                               component, array_of(component, 3)})}};
}

Json number_key_schema(const Key& key) {
    if (!key.range)
        return number_schema(key.check, key.bounds);
    Json out = {{"type", "number"}};
    out[key.range->open ? "exclusiveMinimum" : "minimum"] = key.range->lo;
    out[key.range->open ? "exclusiveMaximum" : "maximum"] = key.range->hi;
    return out;
}

Json path_keys_schema(const Key& key) {
    const Json value = number_schema(key.check, key.bounds);
    Json entry = {{"type", "array"},
                  {"prefixItems", Json::array({Json{{"type", "number"}}, value, value, value})},
                  {"minItems", key.count},
                  {"maxItems", key.count}};
    return {{"type", "array"}, {"items", entry}, {"minItems", 1}};
}

// The keys whose value is one of another table's objects; the table joins `pending`.
Json table_key_schema(const Key& key, std::vector<const Table*>& pending) {
    pending.push_back(key.table);
    if (key.shape == Shape::Object)
        return definition_ref(*key.table);
    if (key.shape == Shape::MapOf)
        return {{"type", "object"}, {"additionalProperties", definition_ref(*key.table)}};
    Json out = {{"type", "array"}, {"items", definition_ref(*key.table)}};
    if (key.non_empty)
        out["minItems"] = 1;
    return out;
}

Json shape_schema(const Key& key, std::vector<const Table*>& pending) {
    switch (key.shape) {
    case Shape::Number:
        return number_key_schema(key);
    case Shape::Integer:
        return {{"type", "integer"}, {"minimum", key.range->lo}, {"maximum", key.range->hi}};
    case Shape::Size:
        return array_of(
            Json{{"type", "integer"}, {"minimum", key.range->lo}, {"maximum", key.range->hi}},
            key.count);
    case Shape::Boolean:
        return {{"type", "boolean"}};
    case Shape::String:
        return {{"type", "string"}};
    case Shape::NonEmptyString:
        return {{"type", "string"}, {"minLength", 1}};
    case Shape::FileName:
        // capture_script.cpp's safe_name: not only dots, at most 200 characters.
        return {{"type", "string"}, {"pattern", "^(?!\\.+$)[A-Za-z0-9._-]{1,200}$"}};
    case Shape::Choice:
        return {{"enum", key.choices}};
    case Shape::Vector:
        return array_of(number_schema(key.check, key.bounds), key.count);
    case Shape::NumberOrVector: {
        const Json number = number_schema(key.check, key.bounds);
        return {{"anyOf", Json::array({number, array_of(number, key.count)})}};
    }
    case Shape::Direction: {
        Json out = array_of(Json{{"type", "number"}}, 3);
        out["not"] = Json{{"items", Json{{"const", 0}}}};
        return out;
    }
    case Shape::Slot:
        return slot_schema();
    case Shape::PathKeys:
        return path_keys_schema(key);
    case Shape::Object:
    case Shape::ArrayOf:
    case Shape::MapOf:
        return table_key_schema(key, pending);
    }
    return Json();
}

Json key_schema(const Key& key, std::vector<const Table*>& pending) {
    Json described = {{"description", key.description}};
    if (!key.default_json.empty())
        described["default"] = Json::parse(key.default_json);
    described.update(shape_schema(key, pending));
    return described;
}

Json table_schema(const Table& table, std::vector<const Table*>& pending) {
    Json out = {{"type", "object"}, {"description", table.description}};
    Json properties = Json::object();
    Json required = Json::array();
    for (const Key& key : table.keys) {
        properties[key.name] = key_schema(key, pending);
        if (key.required)
            required.push_back(key.name);
    }
    out["properties"] = properties;
    out["additionalProperties"] = false;
    if (!required.empty())
        out["required"] = required;
    if (!table.exclusive.empty()) {
        Json all = Json::array();
        for (const auto& [a, b] : table.exclusive)
            all.push_back(Json{{"not", Json{{"required", Json::array({a, b})}}}});
        out["allOf"] = all;
    }
    return out;
}

std::string schema_text(const Table& root, const std::string& title) {
    std::vector<const Table*> pending;
    Json body = table_schema(root, pending);
    Json definitions = Json::object();
    std::set<const Table*> done = {&root};
    // Breadth first, in the order keys name them: the output is stable.
    for (std::size_t i = 0; i < pending.size(); ++i) {
        const Table* table = pending[i];
        if (!done.insert(table).second)
            continue;
        definitions[table->name] = table_schema(*table, pending);
    }
    Json out = {{"$schema", "https://json-schema.org/draft/2020-12/schema"}, {"title", title}};
    out.update(body);
    out["$defs"] = definitions;
    return out.dump(2) + "\n";
}

} // namespace

std::string scene_schema_text() {
    return schema_text(key_table::scene_table(), "Lanterne scene");
}

std::string capture_schema_text() {
    return schema_text(key_table::capture_table(), "Lanterne capture script");
}

} // namespace lanterne
