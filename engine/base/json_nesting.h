// How deep a JSON text nests, found before it is parsed: each level costs a parser
// memory and a recursive copy or dump stack, so a file of 64 MiB of "[" would cost
// gigabytes, or overflow the stack, before any error. Scenes, capture scripts and the
// reports merge-reports reads are all held to kMaxJsonDepth.
#pragma once

#include "base/limits.h"

#include <cstddef>
#include <string>

namespace lanterne {

// The 1-based byte of the first bracket nested deeper than `max_depth`, or 0. Strings
// and comments (// and /* */) are skipped as the parser skips them.
inline std::size_t json_too_deep_at(const std::string& text,
                                    std::size_t max_depth = kMaxJsonDepth) {
    std::size_t depth = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '"') {
            for (++i; i < text.size() && text[i] != '"'; ++i)
                if (text[i] == '\\')
                    ++i;
        } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
            while (i < text.size() && text[i] != '\n')
                ++i;
        } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
            const std::size_t end = text.find("*/", i + 2);
            i = end == std::string::npos ? text.size() : end + 1;
        } else if (c == '[' || c == '{') {
            if (++depth > max_depth)
                return i + 1;
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return 0;
}

} // namespace lanterne
