// Errors for the person who wrote the input: every message names the file and,
// where there is one, the JSON pointer of the offending value. Loaders collect
// every error of a file and the caller fails once, at one boundary.
#pragma once

#include <string>
#include <vector>

namespace lanterne {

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

    FileLocation location() const { return {file, line, column}; }
    // "scene.json: /lights/1/radius: must be a positive number, got -2",
    // "scene.json:3:18: invalid JSON: ..."
    std::string to_string() const;
};

class Diagnostics {
  public:
    void error(std::string file, std::string path, std::string message);
    // An error at a line and column of a text file (malformed JSON, an ARB program).
    void error(const FileLocation& where, std::string message);
    bool empty() const { return items_.empty(); }
    std::size_t size() const { return items_.size(); }
    const std::vector<Diagnostic>& items() const { return items_; }
    // One line per error, in the order they were found.
    std::string to_string() const;
    // True when some message contains `text` (tests and callers that branch on a cause).
    bool contains(const std::string& text) const;

    // Something the input asked for that was adapted rather than refused (a
    // texture larger than the GPU allows, downscaled). Warnings never fail a load.
    void warning(std::string file, std::string path, std::string message);
    // A warning at a line of a text file (an OBJ or MTL statement).
    void warning(const FileLocation& where, std::string message);
    const std::vector<Diagnostic>& warnings() const { return warnings_; }
    // "warning: " and one line per warning.
    std::string warnings_to_string() const;

  private:
    std::vector<Diagnostic> items_;
    std::vector<Diagnostic> warnings_;
};

// `text` in double quotes, for naming a file or a value in a message.
std::string quoted(const std::string& text);

// The candidate closest to `word` by edit distance, or "" when none is close enough
// to be a plausible typo (more than a third of the word would have to change).
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

} // namespace lanterne
