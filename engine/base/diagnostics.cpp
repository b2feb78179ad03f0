#include "base/diagnostics.h"

#include "base/json_locations.h"

#include <algorithm>

namespace lanterne {

// Control characters never reach a terminal from the input: a name holding "\n" would
// forge a line of its own ("scene.json: ok"), ESC and OSC sequences would clear the
// screen or set the window's title. They are written as JSON writes them ("\n",
// "\u001b"); bytes that are not UTF-8 as "\xff". C1 controls (U+0080 to U+009F) are
// escaped too: some terminals take them as ESC sequences.
static void append_hex(std::string& out, const char* prefix, unsigned char c) {
    static const char hex[] = "0123456789abcdef";
    out += prefix;
    out += hex[c >> 4];
    out += hex[c & 15];
}

static void append_escaped(std::string& out, unsigned char c) {
    switch (c) {
    case '\n':
        out += "\\n";
        return;
    case '\r':
        out += "\\r";
        return;
    case '\t':
        out += "\\t";
        return;
    case '\b':
        out += "\\b";
        return;
    case '\f':
        out += "\\f";
        return;
    default:
        break;
    }
    append_hex(out, "\\u00", c);
}

// The length of the well-formed UTF-8 sequence at `text[i]`, 0 when it is not one
// (a stray continuation byte, a truncated or overlong sequence, a surrogate).
static std::size_t utf8_sequence_length(const std::string& text, std::size_t i) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    std::size_t length = lead < 0x80                    ? 1
                         : lead >= 0xC2 && lead <= 0xDF ? 2
                         : lead >= 0xE0 && lead <= 0xEF ? 3
                         : lead >= 0xF0 && lead <= 0xF4 ? 4
                                                        : 0;
    if (length == 0 || i + length > text.size())
        return 0;
    for (std::size_t k = 1; k < length; ++k)
        if ((byte(i + k) & 0xC0) != 0x80)
            return 0;
    const unsigned char second = length > 1 ? byte(i + 1) : 0;
    if ((lead == 0xE0 && second < 0xA0) || (lead == 0xED && second > 0x9F) ||
        (lead == 0xF0 && second < 0x90) || (lead == 0xF4 && second > 0x8F))
        return 0;
    return length;
}

std::string printable(const std::string& text, bool keep_newlines) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c < 0x20 || c == 0x7F) {
            if (c == '\n' && keep_newlines)
                out += '\n';
            else
                append_escaped(out, c);
            ++i;
            continue;
        }
        const std::size_t length = utf8_sequence_length(text, i);
        if (length == 0) {
            append_hex(out, "\\x", c);
            ++i;
            continue;
        }
        if (length == 2 && c == 0xC2 && static_cast<unsigned char>(text[i + 1]) <= 0x9F) {
            append_hex(out, "\\u00", static_cast<unsigned char>(text[i + 1]));
        } else {
            out.append(text, i, length);
        }
        i += length;
    }
    return out;
}

std::string FileLocation::to_string() const {
    std::string out = printable(file);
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
        out += ": " + printable(path);
    out += ": " + printable(message);
    for (const std::string& line : listing)
        out += "\n    " + printable(line);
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
    for (std::string& line : d.listing)
        line = excerpt(line, kMaxMessageBytes);
    listing.kept.push_back(std::move(d));
}

std::string Diagnostics::omitted_lines(const Listing& listing, const char* prefix,
                                       const char* what) {
    std::string out;
    for (const std::string& file : listing.files_over_the_limit) {
        const std::size_t more = listing.per_file.at(file) - kMaxErrorsPerFile;
        out += std::string(prefix) + "... and " + std::to_string(more) + " more " + what +
               (more == 1 ? "" : "s") + " in " + printable(file) + "\n";
    }
    return out;
}

void Diagnostics::locate(const std::string& file, std::shared_ptr<const JsonLocations> table) {
    tables_[file] = std::move(table);
}

bool Diagnostics::place(Diagnostic& d, bool key) const {
    if (d.path.empty() || d.line > 0 || tables_.empty())
        return true;
    auto found = tables_.find(d.file);
    if (found == tables_.end())
        return true;
    const JsonLocations& table = *found->second;
    if (table.stand_in(d.path))
        return false;
    TextPlace where;
    if (table.find(d.path, key, where)) {
        d.line = where.line;
        d.column = where.column;
    }
    return true;
}

std::string Diagnostics::where(const std::string& file, const std::string& path) const {
    Diagnostic d{file, 0, 0, path, ""};
    place(d, false);
    return d.location().to_string() + (path.empty() ? "" : ": " + path);
}

void Diagnostics::error(std::string file, std::string path, std::string message) {
    error(Diagnostic{std::move(file), 0, 0, std::move(path), std::move(message)});
}

void Diagnostics::key_error(std::string file, std::string path, std::string message) {
    Diagnostic d{std::move(file), 0, 0, std::move(path), std::move(message)};
    if (!place(d, true))
        return;
    ++error_count_;
    add(errors_, std::move(d));
}

void Diagnostics::error(Diagnostic d) {
    if (!place(d, false))
        return;
    ++error_count_;
    add(errors_, std::move(d));
}

void Diagnostics::error(const FileLocation& where, std::string message,
                        std::vector<std::string> listing) {
    ++error_count_;
    add(errors_,
        {where.file, where.line, where.column, "", std::move(message), std::move(listing)});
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
    Diagnostic d{std::move(file), 0, 0, std::move(path), std::move(message)};
    if (place(d, false))
        add(warnings_, std::move(d));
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
    // As a JSON string: quotes and backslashes of the name escaped first, so that
    // every backslash printable() adds reads as its escape.
    std::string json;
    for (char c : excerpt(text, kMaxFileNameBytes)) {
        if (c == '"' || c == '\\')
            json += '\\';
        json += c;
    }
    return "\"" + printable(json) + "\"";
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
