// Private to engine/scene: reading a JSON file with errors for the person who wrote
// it, and a small validating reader over the parsed document. Every error names the
// file (as the user gave it) and the JSON pointer of the offending value; nothing
// here throws or stops at the first error.
#pragma once

#include "base/diagnostics.h"
#include "base/files.h"
#include "base/json_locations.h"
#include "base/json_nesting.h"
#include "base/limits.h"
#include "base/text.h"

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

namespace lanterne {
struct Camera;
}

namespace lanterne::json_reader {

// Objects keep the file's key order, so errors come out in a natural order.
using Json = nlohmann::ordered_json;

// A key longer than kMaxEchoBytes is cut (see excerpt): pointers only ever name a
// value in a message, and a 5 MB key must not make every message under it 5 MB. The
// token is the one the location table enters the member by (json_pointer_token).
inline std::string child(const std::string& pointer, const std::string& key) {
    return pointer + "/" + json_pointer_token(key);
}

inline std::string child(const std::string& pointer, std::size_t index) {
    return pointer + "/" + std::to_string(index);
}

// A string as a JSON literal: "stone" -> "\"stone\"" (invalid UTF-8 replaced). One
// longer than `limit` is cut, with its size: "\"aaaa...\" (5242880 bytes)". Paths
// pass kMaxFileNameBytes: a message naming a file should name all of it.
inline std::string quote(const std::string& text, std::size_t limit = kMaxEchoBytes) {
    auto literal = [](const std::string& t) {
        return Json(t).dump(-1, ' ', false, Json::error_handler_t::replace);
    };
    if (text.size() <= limit)
        return literal(text);
    return literal(text.substr(0, utf8_prefix_length(text, limit)) + "...") + " (" +
           std::to_string(text.size()) + " bytes)";
}

namespace detail {

// Compact JSON of `value`, stopping once `out` exceeds `budget` characters (so a huge
// or deeply nested value costs no more than the budget).
inline void dump_limited(const Json& value, std::string& out, std::size_t budget) {
    if (out.size() > budget)
        return;
    if (value.is_array()) {
        out += '[';
        bool first = true;
        for (const Json& element : value) {
            if (out.size() > budget)
                return;
            if (!first)
                out += ',';
            first = false;
            dump_limited(element, out, budget);
        }
        out += ']';
    } else if (value.is_object()) {
        out += '{';
        bool first = true;
        for (auto it = value.begin(); it != value.end(); ++it) {
            if (out.size() > budget)
                return;
            if (!first)
                out += ',';
            first = false;
            out += quote(it.key());
            out += ':';
            dump_limited(it.value(), out, budget);
        }
        out += '}';
    } else if (value.is_string()) {
        std::string text = value.get<std::string>();
        if (text.size() > budget)
            text.resize(budget + 1); // the caller truncates; keep the dump cheap
        out += quote(text);
    } else if (value.is_number_float()) {
        out += format_number(value.get<double>());
    } else {
        out += value.dump(-1, ' ', false, Json::error_handler_t::replace);
    }
}

} // namespace detail

// The offending value as the message shows it: compact JSON, at most ~40 characters.
inline std::string describe(const Json& value, std::size_t limit = 40) {
    std::string out;
    detail::dump_limited(value, out, limit);
    if (out.size() > limit) {
        out.resize(utf8_prefix_length(out, limit - 3));
        out += "...";
    }
    return out;
}

namespace detail {

// 1-based line and column of the byte at 1-based offset `byte` of `text`.
inline void line_column(const std::string& text, std::size_t byte, std::size_t& line,
                        std::size_t& column) {
    if (byte == 0)
        byte = 1;
    if (byte > text.size() + 1)
        byte = text.size() + 1;
    line = 1;
    std::size_t line_start = 0; // 0-based offset of the first byte of the line
    for (std::size_t i = 0; i + 1 < byte; ++i) {
        if (text[i] == '\n') {
            ++line;
            line_start = i + 1;
        }
    }
    column = byte - line_start;
}

// Builds the document through nlohmann's public SAX interface (sax_parse), and
// in addition reports duplicate object keys (with their JSON pointer) and
// remembers where a syntax error happened. A repeated key keeps its first place
// and its last value, as nlohmann's own parser does. Linear in the text: a new key
// is appended without the linear search of ordered_json's operator[] (the frame's
// key index already says whether it is new), and only the first kMaxErrorsPerFile
// duplicates get a pointer built (Diagnostics only counts the others).
class Sax {
  public:
    using number_integer_t = Json::number_integer_t;
    using number_unsigned_t = Json::number_unsigned_t;
    using number_float_t = Json::number_float_t;
    using string_t = Json::string_t;
    using binary_t = Json::binary_t;

    // `duplicates`: (pointer, key) of the first kMaxErrorsPerFile repeated keys.
    Sax(Json& root, std::vector<std::pair<std::string, std::string>>& duplicates)
        : root_(root), duplicates_(duplicates) {}

    bool null() { return value(nullptr); }
    bool boolean(bool v) { return value(v); }
    bool number_integer(number_integer_t v) { return value(v); }
    bool number_unsigned(number_unsigned_t v) { return value(v); }
    bool number_float(number_float_t v, const string_t&) { return value(v); }
    bool string(string_t& v) { return value(std::move(v)); }
    bool binary(binary_t& v) { return value(Json::binary(std::move(v))); } // never in JSON text
    bool start_object(std::size_t) {
        before_value();
        open_.push_back(place(Json::object()));
        frames_.emplace_back();
        frames_.back().object = true;
        return true;
    }
    bool key(string_t& k) {
        Frame& frame = frames_.back();
        const std::size_t next = frame.keys.size();
        auto [it, inserted] = frame.keys.emplace(k, next);
        frame.member = it->second;
        frame.new_key = inserted;
        if (inserted)
            frame.key = std::move(k);
        else if (duplicates_.size() < kMaxErrorsPerFile)
            duplicates_.push_back({pointer(), k});
        else
            ++more_duplicates; // counted, not kept: ten million of them cost nothing
        return true;
    }
    bool end_object() { return close(); }
    bool start_array(std::size_t) {
        before_value();
        open_.push_back(place(Json::array()));
        frames_.emplace_back();
        return true;
    }
    bool end_array() { return close(); }
    bool parse_error(std::size_t position, const std::string& last_token,
                     const Json::exception& ex) {
        failed = true;
        error_byte = position;
        error_message = ex.what();
        // A number too large is reported after its last character: point at its first.
        if (ex.id == 406 && !last_token.empty() && error_byte >= last_token.size())
            error_byte -= last_token.size() - 1;
        return false;
    }

    bool failed = false;
    std::size_t error_byte = 0;
    std::string error_message;
    std::size_t more_duplicates = 0; // past the first kMaxErrorsPerFile

  private:
    struct Frame {
        bool object = false;
        std::size_t index = 0; // arrays: the element being read
        std::size_t count = 0; // arrays: the elements so far
        // Objects: each key's index among the object's members, the member being
        // read, and its key while it is new (moved into the object with its value).
        std::unordered_map<std::string, std::size_t> keys;
        std::size_t member = 0;
        bool new_key = false;
        std::string key;
    };

    // The members of an open object, in the file's order.
    static Json::object_t& members(Json& object) { return object.get_ref<Json::object_t&>(); }

    bool before_value() {
        if (!frames_.empty() && !frames_.back().object)
            frames_.back().index = frames_.back().count++;
        return true;
    }

    std::string pointer() const {
        std::string out;
        for (std::size_t i = 0; i < frames_.size(); ++i) {
            const Frame& frame = frames_[i];
            out = frame.object ? child(out, (members(*open_[i]).begin() + frame.member)->first)
                               : child(out, frame.index);
        }
        return out;
    }

    // `v` where the parse stands: the root, the next element of the open array, or
    // the member under the open object's last key. Pointers to the open containers
    // stay valid: only the innermost one grows.
    Json* place(Json&& v) {
        if (open_.empty()) {
            root_ = std::move(v);
            return &root_;
        }
        Json& parent = *open_.back();
        if (parent.is_array()) {
            parent.push_back(std::move(v));
            return &parent.back();
        }
        Frame& frame = frames_.back();
        Json::object_t& object = members(parent);
        if (frame.new_key) {
            frame.new_key = false;
            object.emplace_back(std::move(frame.key), std::move(v));
            return &object.back().second;
        }
        Json& member = (object.begin() + frame.member)->second;
        member = std::move(v);
        return &member;
    }
    bool value(Json&& v) {
        before_value();
        place(std::move(v));
        return true;
    }
    bool close() {
        frames_.pop_back();
        open_.pop_back();
        return true;
    }

    Json& root_;
    std::vector<Json*> open_;
    std::vector<Frame> frames_;
    std::vector<std::pair<std::string, std::string>>& duplicates_;
};

// The 1-based byte of the first bracket nested deeper than kMaxJsonDepth, or 0
// (base/json_nesting.h: the reports merge-reports reads are held to it too).
inline std::size_t too_deep_at(const std::string& text) {
    return json_too_deep_at(text);
}

// "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..."
// -> "syntax error ..."
inline std::string strip_exception_prefix(std::string what) {
    if (!what.empty() && what[0] == '[') {
        std::size_t close = what.find("] ");
        if (close != std::string::npos)
            what.erase(0, close + 2);
    }
    if (what.rfind("parse error", 0) == 0) {
        std::size_t column = what.find("column ");
        std::size_t colon = what.find(": ", column == std::string::npos ? 0 : column);
        if (colon != std::string::npos)
            what.erase(0, colon + 2);
    }
    return what;
}

} // namespace detail

// Reads and parses `path`, comments allowed. A missing or unreadable file is one error naming the
// file; malformed JSON is one error at file "<path>:<line>:<col>" with "invalid JSON: ...";
// a number out of range is an error at its place and the parse goes on; duplicate keys
// are errors at their pointer (the document is still returned). The file's location
// table is registered with `diag` (Diagnostics::locate), so that every later message
// about one of its values names its line and column. A file
// outside `confinement` is never read, so no message quotes it.
// Returns whether `out` holds a document.
inline bool read_json_file(const std::string& path, const std::string& what, Json& out,
                           Diagnostics& diag, const Confinement& confinement = {}) {
    std::string text, reason;
    if (!read_regular_file(path, kMaxJsonBytes, &text, &reason, confinement)) {
        diag.error(path, "", "cannot read " + what + ": " + reason);
        return false;
    }

    if (const std::size_t deep = detail::too_deep_at(text)) {
        std::size_t line = 1, column = 1;
        detail::line_column(text, deep, line, column);
        diag.error(FileLocation{path, int(line), int(column)}, "invalid JSON: nested deeper than " +
                                                                   std::to_string(kMaxJsonDepth) +
                                                                   " arrays and objects");
        return false;
    }
    // Where each value starts, for the messages about it; numbers out of range are
    // replaced by stand-ins so that the parse goes on (base/json_locations.h).
    auto locations = std::make_shared<JsonLocations>(JsonLocations::scan(text));
    Json document;
    std::vector<std::pair<std::string, std::string>> duplicates;
    detail::Sax sax(document, duplicates);
    bool ok = false;
    try {
        // Comments (// and /* */) let a scene say why a value is what it is; they are
        // skipped in place, so error positions stay those of the file's text.
        ok = Json::sax_parse(text, &sax, nlohmann::json::input_format_t::json, true, true);
    } catch (const std::exception& ex) { // e.g. excessive sizes: report, never throw
        if (!sax.failed) {
            sax.failed = true;
            sax.error_byte = text.size() + 1;
            sax.error_message = ex.what();
        }
    }
    std::size_t line = 1, column = 1;
    if (!ok || sax.failed)
        detail::line_column(text, sax.error_byte, line, column);
    // Each number out of range at its place; past a syntax error the scan's pointers
    // mean nothing, so only those before it.
    for (const JsonLocations::OutOfRange& n : locations->out_of_range()) {
        if (!ok || sax.failed) {
            const int l = n.place.line, c = n.place.column;
            if (l > int(line) || (l == int(line) && c >= int(column)))
                break;
        }
        diag.error(
            Diagnostic{path, n.place.line, n.place.column, n.pointer,
                       "number " + n.token + " is out of range (" +
                           (n.token[0] == '-' ? "smallest is -1.8e308)" : "largest is 1.8e308)")});
    }
    for (std::size_t i = 0; i < locations->more_out_of_range(); ++i)
        diag.error(path, "", "number out of range"); // only counted: the cap is reached
    if (!ok || sax.failed) {
        diag.error(FileLocation{path, int(line), int(column)},
                   "invalid JSON: " + detail::strip_exception_prefix(sax.error_message));
        return false;
    }
    diag.locate(path, locations);
    for (const auto& [pointer, key] : duplicates)
        diag.key_error(path, pointer,
                       "duplicate key " + quote(key) + "; a key may appear only once in an object");
    for (std::size_t i = 0; i < sax.more_duplicates; ++i)
        diag.error(path, "", "duplicate key"); // only counted: the cap is reached

    out = std::move(document);
    return true;
}

// What a number must be.
enum class Check { Any, Positive, NonNegative, NonZero };

// Magnitude limits a number must meet besides its sign (`Check`, which alone judges a
// zero). `*_why` says what the limit protects, for the message.
struct Bounds {
    double min = 0.0;     // the smallest magnitude of a non-zero value
    double max = DBL_MAX; // the largest magnitude
    const char* min_why = "";
    const char* max_why = "";
};

// Bounds of the values the GPU squares: positions, targets, centers, path keys.
inline constexpr Bounds kCoordinate{0.0, kMaxCoordinate, "",
                                    "so that its square stays finite in single precision"};
// Bounds of positive lengths and of scale factors.
inline constexpr Bounds kLength{kMinLength, kMaxCoordinate,
                                "so that its square stays a normal single-precision number",
                                "so that its square stays finite in single precision"};
// Bounds of parallax_scale and parallax_bias: (height * scale + bias) * V.xy stays finite.
inline constexpr Bounds kParallax{0.0, kMaxCoordinate, "",
                                  "so that the parallax offset stays finite in single precision"};
// Bounds of a value the GPU uses as given, where 0 is invalid: a subnormal float is
// flushed to 0 by many GPUs (and 1e-50 becomes 0 as a float).
inline constexpr Bounds kNormalFloat{
    FLT_MIN, FLT_MAX, "the smallest normal single-precision number; smaller becomes 0 on the GPU",
    "the largest single-precision number"};

inline const char* requirement(Check check) {
    switch (check) {
    case Check::Positive:
        return "must be a positive number";
    case Check::NonNegative:
        return "must be a non-negative number";
    case Check::NonZero:
        return "must be a non-zero number";
    case Check::Any:
        break;
    }
    return "must be a number";
}

inline bool passes(double value, Check check) {
    if (!std::isfinite(value))
        return false;
    switch (check) {
    case Check::Positive:
        return value > 0.0;
    case Check::NonNegative:
        return value >= 0.0;
    case Check::NonZero:
        return value != 0.0;
    case Check::Any:
        break;
    }
    return true;
}

// Validating access to a parsed document. Each read reports its own errors and
// returns whether the value was valid; on failure the output is left as it was,
// so defaults stay in place and the walk goes on.
class Reader {
  public:
    Reader(std::string file, Diagnostics& diag) : file_(std::move(file)), diag_(diag) {}

    const std::string& file() const { return file_; }
    std::size_t errors() const { return errors_; }

    void error(const std::string& pointer, const std::string& message) {
        diag_.error(file_, pointer, message);
        ++errors_;
    }

    // As error, at the key naming the member at `pointer` (an unknown key).
    void key_error(const std::string& pointer, const std::string& message) {
        diag_.key_error(file_, pointer, message);
        ++errors_;
    }

    void warning(const std::string& pointer, const std::string& message) {
        diag_.warning(file_, pointer, message);
    }

    // Whether a further error would only be counted (Diagnostics' kMaxErrorsPerFile).
    bool muted() const { return diag_.error_limit_reached(file_); }

    void wrong(const std::string& pointer, const std::string& requirement, const Json& value) {
        error(pointer, requirement + ", got " + describe(value));
    }

    // `value` must be an object whose keys are all in `known`; each unknown key is an
    // error at its own pointer with the closest known key suggested.
    bool object(const Json& value, const std::string& pointer,
                const std::vector<std::string>& known) {
        if (!value.is_object()) {
            wrong(pointer, "must be an object", value);
            return false;
        }
        for (auto it = value.begin(); it != value.end(); ++it) {
            bool found = false;
            for (const std::string& k : known)
                found = found || k == it.key();
            if (found)
                continue;
            if (muted()) {
                error("", ""); // counted, not shown: spare the suggestion
                continue;
            }
            std::string message = "unknown key " + quote(it.key());
            std::string suggestion = closest_match(it.key(), known);
            if (!suggestion.empty())
                message += "; did you mean " + quote(suggestion) + "?";
            key_error(child(pointer, it.key()), message);
        }
        return true;
    }

    // The member `key` of an object, or nullptr when absent.
    static const Json* find(const Json& object, const std::string& key) {
        if (!object.is_object())
            return nullptr;
        auto it = object.find(key);
        return it == object.end() ? nullptr : &*it;
    }

    const Json* required(const Json& object, const std::string& pointer, const std::string& key) {
        const Json* member = find(object, key);
        if (!member)
            error(pointer, "missing required key " + quote(key));
        return member;
    }

    // A number meeting `check` and `bounds`.
    bool number(const Json& value, const std::string& pointer, double& out,
                Check check = Check::Any, const Bounds& bounds = {}) {
        return number_(value, pointer, out, check, bounds, false);
    }

    // A number that must also fit a float.
    bool number(const Json& value, const std::string& pointer, float& out, Check check = Check::Any,
                const Bounds& bounds = {}) {
        double v = 0.0;
        if (!number_(value, pointer, v, check, bounds, true))
            return false;
        out = static_cast<float>(v);
        return true;
    }

    // An array of N numbers; a component failing `check` is an error at its own pointer.
    template <int N, typename T>
    bool vector(const Json& value, const std::string& pointer, glm::vec<N, T, glm::defaultp>& out,
                Check check = Check::Any, const Bounds& bounds = {}) {
        if (!is_number_array(value, N)) {
            wrong(pointer, "must be an array of " + std::to_string(N) + " numbers", value);
            return false;
        }
        glm::vec<N, T, glm::defaultp> result = out;
        bool ok = true;
        for (int i = 0; i < N; ++i) {
            T component{};
            if (number(value[static_cast<std::size_t>(i)],
                       child(pointer, static_cast<std::size_t>(i)), component, check, bounds))
                result[i] = component;
            else
                ok = false;
        }
        if (ok)
            out = result;
        return ok;
    }

    // A number v meaning [v, v, ...] or an array of N numbers.
    template <int N, typename T>
    bool number_or_vector(const Json& value, const std::string& pointer,
                          glm::vec<N, T, glm::defaultp>& out, Check check = Check::Any,
                          const Bounds& bounds = {}) {
        if (value.is_number()) {
            T v{};
            if (!number(value, pointer, v, check, bounds))
                return false;
            out = glm::vec<N, T, glm::defaultp>(v);
            return true;
        }
        if (!is_number_array(value, N)) {
            std::string what =
                check == Check::Any ? "a number" : std::string(requirement(check)).substr(8);
            wrong(pointer, "must be " + what + " or an array of " + std::to_string(N) + " numbers",
                  value);
            return false;
        }
        return vector(value, pointer, out, check, bounds);
    }

    bool string(const Json& value, const std::string& pointer, std::string& out,
                const std::string& requirement = "must be a string") {
        if (!value.is_string()) {
            wrong(pointer, requirement, value);
            return false;
        }
        out = value.get<std::string>();
        return true;
    }

    bool non_empty_string(const Json& value, const std::string& pointer, std::string& out,
                          const std::string& requirement = "must be a non-empty string") {
        if (!value.is_string() || value.get_ref<const std::string&>().empty()) {
            wrong(pointer, requirement, value);
            return false;
        }
        out = value.get<std::string>();
        return true;
    }

    bool boolean(const Json& value, const std::string& pointer, bool& out) {
        if (!value.is_boolean()) {
            wrong(pointer, "must be true or false", value);
            return false;
        }
        out = value.get<bool>();
        return true;
    }

    // One of `choices`; a typo gets the closest suggested. Returns the index or -1.
    int choice(const Json& value, const std::string& pointer,
               const std::vector<std::string>& choices) {
        std::string list;
        for (std::size_t i = 0; i < choices.size(); ++i)
            list += (i ? ", " : "") + quote(choices[i]);
        if (value.is_string()) {
            const std::string& text = value.get_ref<const std::string&>();
            for (std::size_t i = 0; i < choices.size(); ++i)
                if (choices[i] == text)
                    return static_cast<int>(i);
            std::string message = "must be one of " + list + ", got " + describe(value);
            std::string suggestion = closest_match(text, choices);
            if (!suggestion.empty())
                message += "; did you mean " + quote(suggestion) + "?";
            error(pointer, message);
            return -1;
        }
        wrong(pointer, "must be one of " + list, value);
        return -1;
    }

    static bool is_number_array(const Json& value, std::size_t n) {
        if (!value.is_array() || value.size() != n)
            return false;
        for (const Json& element : value)
            if (!element.is_number())
                return false;
        return true;
    }

  private:
    static std::string because(const char* why) {
        return why && *why ? std::string(" (") + why + ")" : std::string();
    }

    bool number_(const Json& value, const std::string& pointer, double& out, Check check,
                 const Bounds& bounds, bool float_range) {
        if (!value.is_number()) {
            wrong(pointer, requirement(check), value);
            return false;
        }
        double v = value.get<double>();
        if (!passes(v, check)) {
            wrong(pointer, requirement(check), value);
            return false;
        }
        double magnitude = std::fabs(v);
        if (float_range && magnitude > static_cast<double>(FLT_MAX)) {
            wrong(pointer, "must be a number within single-precision range", value);
            return false;
        }
        // A value that cannot be negative reads better as "at most" than as a magnitude.
        const bool signed_value = check == Check::Any || check == Check::NonZero;
        if (magnitude > bounds.max) {
            wrong(pointer,
                  std::string(signed_value ? "must have a magnitude of at most "
                                           : "must be at most ") +
                      format_number(bounds.max) + because(bounds.max_why),
                  value);
            return false;
        }
        if (v != 0.0 && magnitude < bounds.min) {
            std::string what = signed_value ? "have a magnitude of at least " : "be at least ";
            if (check == Check::Any || check == Check::NonNegative)
                what = "be 0 or " + what;
            wrong(pointer, "must " + what + format_number(bounds.min) + because(bounds.min_why),
                  value);
            return false;
        }
        out = v;
        return true;
    }

    std::string file_;
    Diagnostics& diag_;
    std::size_t errors_ = 0;
};

// The view keys shared by a scene camera and a capture frame's camera: position,
// target, up, fov_y_deg, near, far (the caller checks the object's key set). Returns
// whether `position` and `target` hold valid values (read, or left at their defaults),
// so that checks which depend on them may run.
bool camera_view(Reader& r, const Json& value, const std::string& pointer, Camera& camera);

} // namespace lanterne::json_reader
