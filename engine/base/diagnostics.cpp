#include "base/diagnostics.h"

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

// Keeps `d` unless its file already has kMaxErrorsPerFile entries.
void Diagnostics::add(Listing& listing, Diagnostic d) {
    d.file = excerpt(d.file, kMaxFileNameBytes);
    std::size_t& count = listing.per_file[d.file];
    if (++count > kMaxErrorsPerFile) {
        if (count == kMaxErrorsPerFile + 1)
            listing.files_over_the_limit.push_back(d.file);
        return;
    }
    d.path = excerpt(d.path, kMaxPointerBytes);
    d.message = excerpt(d.message, kMaxMessageBytes);
    listing.kept.push_back(std::move(d));
}

std::string Diagnostics::omitted_lines(const Listing& listing, const char* prefix,
                                       const char* what) {
    std::string out;
    for (const std::string& file : listing.files_over_the_limit) {
        const std::size_t more = listing.per_file.at(file) - kMaxErrorsPerFile;
        out += std::string(prefix) + "... and " + std::to_string(more) + " more " + what +
               (more == 1 ? "" : "s") + " in " + file + "\n";
    }
    return out;
}

void Diagnostics::error(std::string file, std::string path, std::string message) {
    ++error_count_;
    add(errors_, {std::move(file), 0, 0, std::move(path), std::move(message)});
}

void Diagnostics::error(const FileLocation& where, std::string message) {
    ++error_count_;
    add(errors_, {where.file, where.line, where.column, "", std::move(message)});
}

bool Diagnostics::limit_reached(const Listing& listing, const std::string& file) {
    auto found = listing.per_file.find(excerpt(file, kMaxFileNameBytes));
    return found != listing.per_file.end() && found->second >= kMaxErrorsPerFile;
}

bool Diagnostics::error_limit_reached(const std::string& file) const {
    return limit_reached(errors_, file);
}

bool Diagnostics::warning_limit_reached(const std::string& file) const {
    return limit_reached(warnings_, file);
}

std::string Diagnostics::to_string() const {
    std::string out;
    for (const Diagnostic& d : errors_.kept)
        out += d.to_string() + "\n";
    return out + omitted_lines(errors_, "", "error");
}

void Diagnostics::warning(std::string file, std::string path, std::string message) {
    add(warnings_, {std::move(file), 0, 0, std::move(path), std::move(message)});
}

void Diagnostics::warning(const FileLocation& where, std::string message) {
    add(warnings_, {where.file, where.line, where.column, "", std::move(message)});
}

std::string Diagnostics::warnings_to_string() const {
    std::string out;
    for (const Diagnostic& d : warnings_.kept)
        out += "warning: " + d.to_string() + "\n";
    return out + omitted_lines(warnings_, "warning: ", "warning");
}

bool Diagnostics::contains(const std::string& text) const {
    return std::any_of(errors_.kept.begin(), errors_.kept.end(), [&](const Diagnostic& d) {
        return d.to_string().find(text) != std::string::npos;
    });
}

std::string quoted(const std::string& text) {
    return "\"" + excerpt(text, kMaxFileNameBytes) + "\"";
}

std::size_t utf8_prefix_length(const std::string& text, std::size_t limit) {
    if (text.size() <= limit)
        return text.size();
    std::size_t cut = limit;
    // Back over continuation bytes (10xxxxxx) to the start of the cut sequence.
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80)
        --cut;
    return cut;
}

std::string excerpt(const std::string& text, std::size_t limit) {
    if (text.size() <= limit)
        return text;
    return text.substr(0, utf8_prefix_length(text, limit)) + "... (" + std::to_string(text.size()) +
           " bytes)";
}

// Optimal string alignment distance: insertions, deletions, substitutions and
// swaps of two adjacent characters ("stoen" -> "stone") each cost one, since a
// swap is the commonest typo.
static std::size_t edit_distance(const std::string& a, const std::string& b) {
    const std::size_t m = b.size();
    // Rows i - 2, i - 1 and i of the table: memory in the shorter length's order.
    std::vector<std::size_t> before(m + 1), previous(m + 1), current(m + 1);
    for (std::size_t j = 0; j <= m; ++j)
        previous[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        current[0] = i;
        for (std::size_t j = 1; j <= m; ++j) {
            std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                current[j] = std::min(current[j], before[j - 2] + 1);
        }
        std::swap(before, previous);
        std::swap(previous, current);
    }
    return previous[m];
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best;
    if (word.size() > kMaxSuggestedBytes)
        return best;
    std::size_t best_distance = word.size() / 3 + 1;
    for (const std::string& candidate : candidates) {
        // The distance is at least the difference of the lengths.
        const std::size_t length_difference = candidate.size() > word.size()
                                                  ? candidate.size() - word.size()
                                                  : word.size() - candidate.size();
        if (length_difference >= best_distance)
            continue;
        std::size_t d = edit_distance(word, candidate);
        if (d < best_distance) {
            best_distance = d;
            best = candidate;
        }
    }
    return best;
}

} // namespace lanterne
