// Errors for the person who wrote the input: every message names the file and,
// where there is one, the JSON pointer of the offending value. Loaders collect
// every error of a file and the caller fails once, at one boundary.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace lanterne {

class JsonLocations;

// Messages stay bounded whatever the input: a file of a million bad keys must not
// print a million lines, and a 5 MB key must not be echoed whole. After this many
// errors (or warnings) of one file the rest are only counted, and the listing ends
// with "... and K more errors in FILE".
inline constexpr std::size_t kMaxErrorsPerFile = 100;
// The most of a key, name or value a message echoes (see excerpt).
inline constexpr std::size_t kMaxEchoBytes = 80;
// The most of each field of a Diagnostic that is kept, whoever built it: a file name
// (PATH_MAX is 4096), a JSON pointer, a message.
inline constexpr std::size_t kMaxFileNameBytes = 4096;
inline constexpr std::size_t kMaxPointerBytes = 400;
inline constexpr std::size_t kMaxMessageBytes = 8192;

// Where in a file, as pbrt-v4's FileLoc: kept as fields, so a caller can sort,
// group or point an editor at it without parsing a message.
struct FileLocation {
    std::string file; // as the user named it (scene path, asset path)
    int line = 0;     // 1-based; 0 when the error is about the whole file or a value
    int column = 0;   // 1-based; 0 when unknown

    // "scene.json", "broken.fp:5", "scene.json:3:18"
    std::string to_string() const;
};

struct Diagnostic {
    std::string file;    // as the user named it (scene path, asset path)
    int line = 0;        // 1-based, 0: none (see FileLocation)
    int column = 0;      // 1-based, 0: none
    std::string path;    // JSON pointer ("/lights/1/radius"), empty for whole-file errors
    std::string message; // "must be a positive number, got -2"
    // Lines shown under the message, indented: the offending line of a text file and a
    // caret under its column. Kept apart from `message` so that every newline a
    // message holds came from the input and is escaped.
    std::vector<std::string> listing = {};

    FileLocation location() const { return {file, line, column}; }
    // "scene.json: /lights/1/radius: must be a positive number, got -2",
    // "scene.json:3:18: invalid JSON: ...", every field made printable().
    std::string to_string() const;
};

class Diagnostics {
  public:
    // An error at JSON pointer `path` of `file` (empty: the whole file). Where `file`
    // has a location table (locate), the error gets the line and column where the value
    // starts, so every message about a JSON value reads "file:line:column: /path: ...".
    void error(std::string file, std::string path, std::string message);
    // As error, at the line and column of the key that names the member at `path` (an
    // unknown or repeated key) rather than of its value.
    void key_error(std::string file, std::string path, std::string message);
    // An error given whole, where it already knows its place.
    void error(Diagnostic d);
    // An error at a line and column of a text file (malformed JSON, an ARB program),
    // with the lines to show under it (see Diagnostic::listing).
    void error(const FileLocation& where, std::string message,
               std::vector<std::string> listing = {});
    bool empty() const { return error_count_ == 0; }
    // Every error reported, those only counted (past kMaxErrorsPerFile) included.
    std::size_t size() const { return error_count_; }
    // The errors kept: at most kMaxErrorsPerFile of each file.
    const std::vector<Diagnostic>& items() const { return errors_.kept; }
    // Whether a further error of `file` would only be counted, so that a caller can
    // skip the work of its message (a suggestion over thousands of names).
    bool error_limit_reached(const std::string& file) const;
    // One line per error kept, in the order they were found, then one line
    // "... and K more errors in FILE" per file that had more.
    std::string to_string() const;
    // True when some message contains `text` (tests and callers that branch on a cause).
    bool contains(const std::string& text) const;

    // Something the input asked for that was adapted rather than refused (a
    // texture larger than the GPU allows, downscaled). Warnings never fail a load.
    void warning(std::string file, std::string path, std::string message);
    // A warning at a line of a text file (an OBJ or MTL statement).
    void warning(const FileLocation& where, std::string message);
    const std::vector<Diagnostic>& warnings() const { return warnings_.kept; }
    // As error_limit_reached, for warnings.
    bool warning_limit_reached(const std::string& file) const;
    // "warning: " and one line per warning kept, then the count of the others as above.
    std::string warnings_to_string() const;

    // Where the values of JSON file `file` start (json_reader registers each file it
    // parses): every later error and warning at a JSON pointer of that file is given
    // its line and column from it, and one at the pointer of a number that was out of
    // range (reported at its place by the reader) is dropped, being about the stand-in
    // the parse read instead. Registering a file again replaces its table.
    void locate(const std::string& file, std::shared_ptr<const JsonLocations> table);
    // "scene.json:7:15: /objects/3/mesh": where the value at `path` of `file` is, as an
    // error there would be placed; for a message about the file that value names.
    std::string where(const std::string& file, const std::string& path) const;

  private:
    // The kept and the counted entries of one kind (errors or warnings).
    struct Listing {
        std::vector<Diagnostic> kept;
        std::map<std::string, std::size_t> per_file;   // every entry, kept or not
        std::vector<std::string> files_over_the_limit; // in the order they overflowed
    };
    static void add(Listing& listing, Diagnostic d);
    static bool limit_reached(const Listing& listing, const std::string& file);
    static std::string omitted_lines(const Listing& listing, const char* prefix, const char* what);
    // Gives `d` its line and column from its file's table, at its key with `key`;
    // false when it is about a stand-in and is dropped.
    bool place(Diagnostic& d, bool key) const;

    Listing errors_;
    Listing warnings_;
    std::size_t error_count_ = 0;
    std::map<std::string, std::shared_ptr<const JsonLocations>> tables_;
};

// `text` in double quotes, for naming a file or a value in a message; a text longer
// than PATH_MAX is cut as excerpt does. Written as a JSON string: quotes, backslashes
// and control characters escaped.
std::string quoted(const std::string& text);

// `text` safe to print on a terminal, whatever bytes the input put in it: control
// characters (C0, DEL, C1) escaped as JSON escapes them ("\n", "\u001b"), bytes
// that are not UTF-8 as "\xff". Newlines are kept only with `keep_newlines`, for a
// text whose lines the program wrote. Every message goes through it before it is
// printed (Diagnostic::to_string, the programs' output).
std::string printable(const std::string& text, bool keep_newlines = false);

// `text` when it has at most `limit` bytes; else its first `limit` bytes (never half a
// UTF-8 sequence), "..." and its full size: "aaaa... (5242880 bytes)".
std::string excerpt(const std::string& text, std::size_t limit = kMaxEchoBytes);
// The longest prefix of `text` of at most `limit` bytes that ends between UTF-8
// sequences: where every cut message is cut.
std::size_t utf8_prefix_length(const std::string& text, std::size_t limit);

// The candidate closest to `word` by edit distance, or "" when none is close enough
// to be a plausible typo (more than a third of the word would have to change). A word
// longer than kMaxSuggestedBytes gets none: nobody typed it, and the distance costs
// the product of the lengths.
inline constexpr std::size_t kMaxSuggestedBytes = 128;
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

} // namespace lanterne
