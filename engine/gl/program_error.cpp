#include "gl/program_error.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>

namespace lanterne::gl {

std::string ProgramError::location() const {
    return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::vector<std::string> ProgramError::listing() const {
    if (source_line.empty())
        return {};
    return {source_line, std::string(static_cast<std::size_t>(std::max(column - 1, 0)), ' ') + "^"};
}

std::string ProgramError::detail() const {
    std::string out = driver_message;
    for (const std::string& line : listing())
        out += "\n    " + line;
    return out;
}

namespace {

// Line, column and text of the line holding byte `position` of `source`.
void locate(const std::string& source, int position, ProgramError* error) {
    std::size_t pos = static_cast<std::size_t>(std::clamp(position, 0, int(source.size())));
    std::size_t line_start = source.rfind('\n', pos == 0 ? 0 : pos - 1);
    line_start = (line_start == std::string::npos || pos == 0) ? 0 : line_start + 1;
    if (pos > 0 && source[pos - 1] == '\n')
        line_start = pos;
    std::size_t line_end = source.find('\n', line_start);
    if (line_end == std::string::npos)
        line_end = source.size();
    error->line =
        1 + static_cast<int>(std::count(source.begin(), source.begin() + line_start, '\n'));
    error->column = 1 + static_cast<int>(pos - line_start);
    error->source_line = source.substr(line_start, line_end - line_start);
    if (!error->source_line.empty() && error->source_line.back() == '\r')
        error->source_line.pop_back();
}

} // namespace

void locate_program_error(const std::string& source, int error_position, ProgramError* error) {
    while (!error->driver_message.empty() && std::strchr("\n\r ", error->driver_message.back()))
        error->driver_message.pop_back();
    if (error->driver_message.empty())
        error->driver_message = "the driver rejected the program";
    // Mesa's GL_PROGRAM_ERROR_POSITION_ARB points into the last good token, but
    // its message says "line N, char M" of the offending one: trust that when
    // it is there. Otherwise the error is at the next token after the position.
    int line = 0, column = 0;
    std::size_t said = error->driver_message.find("line ");
    if (said != std::string::npos &&
        std::sscanf(error->driver_message.c_str() + said, "line %d, char %d", &line, &column) ==
            2 &&
        line >= 1 && column >= 1) {
        std::size_t at = 0;
        for (int l = 1; l < line && at < source.size(); ++l) {
            at = source.find('\n', at);
            at = at == std::string::npos ? source.size() : at + 1;
        }
        locate(source, static_cast<int>(std::min(source.size(), at + std::size_t(column - 1))),
               error);
    } else {
        std::size_t at = static_cast<std::size_t>(std::max(error_position, 0));
        while (at < source.size() && std::isspace(static_cast<unsigned char>(source[at])))
            ++at;
        locate(source, static_cast<int>(at), error);
    }
}

} // namespace lanterne::gl
