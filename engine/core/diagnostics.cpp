#include "core/diagnostics.h"

#include <algorithm>

namespace lanterne {

std::string FileLocation::to_string() const {
    std::string out = file;
    if (line > 0) {
        out += ":" + std::to_string(line);
        if (column > 0)
            out += ":" + std::to_string(column);
    }
    return out;
}

std::string Diagnostic::to_string() const {
    std::string out = location().to_string();
    if (!path.empty())
        out += ": " + path;
    out += ": " + message;
    return out;
}

void Diagnostics::error(std::string file, std::string path, std::string message) {
    items_.push_back({std::move(file), 0, 0, std::move(path), std::move(message)});
}

void Diagnostics::error(const FileLocation& where, std::string message) {
    items_.push_back({where.file, where.line, where.column, "", std::move(message)});
}

std::string Diagnostics::to_string() const {
    std::string out;
    for (const Diagnostic& d : items_)
        out += d.to_string() + "\n";
    return out;
}

void Diagnostics::warning(std::string file, std::string path, std::string message) {
    warnings_.push_back({std::move(file), 0, 0, std::move(path), std::move(message)});
}

void Diagnostics::warning(const FileLocation& where, std::string message) {
    warnings_.push_back({where.file, where.line, where.column, "", std::move(message)});
}

std::string Diagnostics::warnings_to_string() const {
    std::string out;
    for (const Diagnostic& d : warnings_)
        out += "warning: " + d.to_string() + "\n";
    return out;
}

bool Diagnostics::contains(const std::string& text) const {
    return std::any_of(items_.begin(), items_.end(), [&](const Diagnostic& d) {
        return d.to_string().find(text) != std::string::npos;
    });
}

std::string quoted(const std::string& text) {
    return "\"" + text + "\"";
}

// Optimal string alignment distance: insertions, deletions, substitutions and
// swaps of two adjacent characters ("stoen" -> "stone") each cost one, since a
// swap is the commonest typo.
static std::size_t edit_distance(const std::string& a, const std::string& b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i)
        d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j)
        d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t best_distance = word.size() / 3 + 1;
    for (const std::string& candidate : candidates) {
        std::size_t d = edit_distance(word, candidate);
        if (d < best_distance) {
            best_distance = d;
            best = candidate;
        }
    }
    return best;
}

} // namespace lanterne
