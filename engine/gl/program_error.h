// Where an ARB program the driver rejected is wrong, from the driver's answer and the
// program's text. No GL call here: the text is the scene author's (a custom program),
// so this is fuzzed and tested without a context.
#pragma once

#include <string>
#include <vector>

namespace lanterne::gl {

// Why an ARB program did not load: where (from GL_PROGRAM_ERROR_POSITION_ARB),
// the driver's message and the offending line.
struct ProgramError {
    std::string file;
    int line = 0;   // 1-based
    int column = 0; // 1-based
    std::string driver_message;
    std::string source_line;
    std::string location() const; // "my.fp:12:5"
    // The offending line and a caret under its column; none when the line is unknown.
    std::vector<std::string> listing() const;
    std::string detail() const; // "<driver message>\n    <line>\n    ^"
    std::string to_string() const { return location() + ": " + detail(); }
};

// Fills `error`'s line, column and source line for a program `source` the driver
// rejected with `error->driver_message` (trailing blanks trimmed here; a stock message
// when it is empty) and GL_PROGRAM_ERROR_POSITION_ARB `error_position` (-1 when the
// driver gives none).
void locate_program_error(const std::string& source, int error_position, ProgramError* error);

} // namespace lanterne::gl
