#include "core/diagnostics.h"

#include <algorithm>

namespace lanterne {

std::string Diagnostic::to_string() const {
    std::string out = file;
    if (!path.empty())
        out += ": " + path;
    out += ": " + message;
    return out;
}

void Diagnostics::error(std::string file, std::string path, std::string message) {
    items_.push_back({std::move(file), std::move(path), std::move(message)});
}

std::string Diagnostics::to_string() const {
    std::string out;
    for (const Diagnostic& d : items_)
        out += d.to_string() + "\n";
    return out;
}

bool Diagnostics::contains(const std::string& text) const {
    return std::any_of(items_.begin(), items_.end(), [&](const Diagnostic& d) {
        return d.to_string().find(text) != std::string::npos;
    });
}

static std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            std::size_t above = row[j];
            std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
            diagonal = above;
        }
    }
    return row[b.size()];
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
