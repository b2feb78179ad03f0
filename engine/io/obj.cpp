// OBJ/MTL loading with tinyobjloader (the Debian build uses double reals: its CMake
// target carries TINYOBJLOADER_USE_DOUBLE, which reaches this file through the link).
//
// Policy:
//  - Every problem that makes the mesh unusable is an error: unreadable file, parse
//    error, no faces, a face index out of range or beyond 32 bits (at its line), a
//    coordinate that is not a finite number (`nan`, `inf`, at its line: tinyobj
//    would read `nan` as 0).
//  - What only costs a material is a warning at its line, and the faces get the
//    default material (0.8 gray), so the model still renders: a missing MTL file, a
//    `usemtl` naming a material no MTL file defines (with the closest name), and
//    `usemtl` without any `mtllib` (exporters write `usemtl Default`). A missing
//    image is phase 2's warning (scene_assets.cpp), for the same reason.
//  - A file outside the folder the load is confined to (Confinement) is an error
//    where it is named, an mtllib or a map at its line, even where a missing one is
//    a warning: it is never opened.
//  - Text encodings: UTF-8 with or without a byte-order mark, and UTF-16 with one
//    (some Windows tools write it), decoded to UTF-8 before parsing.
//  - What exporters write and tinyobj refuses is read: lines continued with `\` and
//    face corners with a trailing slash (`f 2/2/`). The text is mended before parsing,
//    line for line, so tinyobj's line numbers stay the file's.
//  - Work is linear in the file (issue 20): lines are joined without copying the line
//    so far, the triangle limit is checked from the scan before tinyobj parses, the
//    ear test looks into a grid (polygon_triangulation.cpp), and the faces at a vertex
//    are summed once for it, not once per corner (GeneratedNormals).
//  - MTL statements are scanned here (tinyobj knows neither their lines nor `map_Kn`,
//    and takes an unknown texture option for the start of the file name): unknown or
//    unsupported texture options are warnings; keys Lanterne does not use are notes.
#include "io/obj.h"
#include "base/files.h"
#include "io/polygon_triangulation.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace lanterne {

namespace fs = std::filesystem;

namespace {

std::string trim(std::string s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
        s.pop_back();
    std::size_t b = 0;
    while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b])))
        ++b;
    return s.substr(b);
}

// tinyobj's messages, one per line, without blank lines.
std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        line = trim(line);
        if (!line.empty())
            out.push_back(line);
    }
    return out;
}

// The text between `open` and `close` in `line` after `prefix`, or "" when absent.
std::string resolve_texture(const fs::path& dir, std::string name) {
    if (name.empty())
        return "";
    std::replace(name.begin(), name.end(), '\\', '/'); // exporters on Windows
    return (dir / fs::path(name)).lexically_normal().string();
}

std::vector<std::string> words_of(const std::string& line) {
    std::vector<std::string> out;
    std::istringstream in(line);
    std::string word;
    while (in >> word)
        out.push_back(word);
    return out;
}

void append_utf8(std::string& out, std::uint32_t code) {
    if (code < 0x80) {
        out += char(code);
    } else if (code < 0x800) {
        out += char(0xC0 | (code >> 6));
        out += char(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
        out += char(0xE0 | (code >> 12));
        out += char(0x80 | ((code >> 6) & 0x3F));
        out += char(0x80 | (code & 0x3F));
    } else {
        out += char(0xF0 | (code >> 18));
        out += char(0x80 | ((code >> 12) & 0x3F));
        out += char(0x80 | ((code >> 6) & 0x3F));
        out += char(0x80 | (code & 0x3F));
    }
}

// The text as UTF-8: a UTF-8 byte-order mark dropped, UTF-16 with its mark (either
// byte order) re-encoded; an unpaired surrogate becomes U+FFFD. Anything else is
// taken as it is (moved, not copied: an OBJ may be 256 MiB).
std::string utf8_text(std::string raw) {
    auto byte = [&](std::size_t i) { return static_cast<unsigned char>(raw[i]); };
    if (raw.size() >= 3 && byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF)
        return raw.erase(0, 3);
    const bool big = raw.size() >= 2 && byte(0) == 0xFE && byte(1) == 0xFF;
    const bool little = raw.size() >= 2 && byte(0) == 0xFF && byte(1) == 0xFE;
    if (!big && !little)
        return raw;
    auto unit = [&](std::size_t i) {
        return big ? std::uint32_t(byte(i) << 8 | byte(i + 1))
                   : std::uint32_t(byte(i + 1) << 8 | byte(i));
    };
    std::string out;
    out.reserve(raw.size() / 2);
    for (std::size_t i = 2; i + 1 < raw.size(); i += 2) {
        std::uint32_t code = unit(i);
        if (code >= 0xD800 && code < 0xDC00 && i + 3 < raw.size() && unit(i + 2) >= 0xDC00 &&
            unit(i + 2) < 0xE000) {
            code = 0x10000 + ((code - 0xD800) << 10) + (unit(i + 2) - 0xDC00);
            i += 2;
        } else if (code >= 0xD800 && code < 0xE000) {
            code = 0xFFFD;
        }
        append_utf8(out, code);
    }
    return out;
}

// The file's text, as UTF-8 (utf8_text); on failure `reason` says why.
bool read_file(const std::string& path, const Confinement& confinement, std::string& text,
               std::string* reason = nullptr) {
    std::string raw;
    if (!read_regular_file(path, kMaxMeshBytes, &raw, reason, confinement))
        return false;
    text = utf8_text(std::move(raw));
    return true;
}

// Calls `visit` with each line of `text` (without its '\n') and its number, as
// std::getline reads them: no empty line after a last '\n'.
template <class Visit> void for_each_line(const std::string& text, const Visit& visit) {
    const std::string_view all(text);
    int number = 1;
    for (std::size_t start = 0; start < all.size(); ++number) {
        std::size_t end = all.find('\n', start);
        if (end == std::string_view::npos)
            end = all.size();
        visit(all.substr(start, end - start), number);
        start = end + 1;
    }
}

bool space(char c) {
    return std::isspace(static_cast<unsigned char>(c)) != 0;
}

// The words of a line, split at white space (as `>>` splits them), into `out`.
void words_in(std::string_view line, std::vector<std::string_view>& out) {
    out.clear();
    for (std::size_t i = 0; i < line.size();) {
        while (i < line.size() && space(line[i]))
            ++i;
        const std::size_t start = i;
        while (i < line.size() && !space(line[i]))
            ++i;
        if (i > start)
            out.push_back(line.substr(start, i - start));
    }
}

// Where a logical line that ends in `\` is cut when a continuation follows: at its
// backslash, white space after it dropped; npos when it does not end in one (or is
// blank). Looks only at the trailing white space and the character before it.
std::size_t continuation_cut(const std::string& line, std::size_t& work) {
    std::size_t end = line.size();
    while (end > 0 && space(line[end - 1])) {
        --end;
        ++work;
    }
    return end > 0 && line[end - 1] == '\\' ? end - 1 : std::string::npos;
}

// A face line without the trailing slashes of its corners (`2/2/` is `2/2`).
void mend_face(std::string& line) {
    bool trailing = false; // a slash at the end of a word: the rest is only for those
    for (std::size_t at = line.find('/'); at != std::string::npos && !trailing;
         at = line.find('/', at + 1))
        trailing = at + 1 == line.size() || space(line[at + 1]);
    if (!trailing)
        return;
    std::vector<std::string> words = words_of(line);
    if (words.empty() || words[0] != "f")
        return;
    bool slashed = false;
    for (std::string& w : words)
        while (w.size() > 1 && w.back() == '/') {
            w.pop_back();
            slashed = true;
        }
    if (!slashed)
        return;
    line.clear();
    for (const std::string& w : words)
        line += (line.empty() ? "" : " ") + w;
}

// The OBJ text as tinyobj can read it, with as many lines as the file: a line
// continued with `\` is joined (trimmed, its backslash replaced by a space) and
// followed by blank lines in place of its continuations; `f` corners lose a trailing
// slash (`2/2/` is `2/2`). Work linear in the text: a continuation is appended to the
// line so far, never the line copied (400,000 continued lines took 21 s, issue 20);
// `work` counts the bytes appended and scanned.
std::string mended_obj_text(const std::string& raw, std::size_t& work) {
    std::string out;
    out.reserve(raw.size() + 16);
    std::string logical;
    std::size_t continuations = 0, cut = std::string::npos;
    bool open = false; // `logical` holds a line not yet written
    auto finish = [&]() {
        mend_face(logical);
        out += logical;
        out += '\n';
        out.append(continuations, '\n');
    };
    for_each_line(raw, [&](std::string_view line, int) {
        work += line.size();
        if (open && cut != std::string::npos) {
            // trim() of the line so far: its front is trimmed once, on its first join.
            std::size_t front = 0;
            while (front < cut && space(logical[front]))
                ++front;
            work += front;
            logical.resize(cut);
            logical.erase(0, front);
            logical += ' ';
            logical += line;
            ++continuations;
        } else {
            if (open)
                finish();
            logical.assign(line);
            continuations = 0;
            open = true;
        }
        cut = continuation_cut(logical, work);
    });
    if (open)
        finish();
    return out;
}

struct Statement {
    std::string value;
    int line = 0;
};

// Vertex colours, read here rather than by tinyobj (which keeps none once one vertex
// lacks them, and cannot say where one is broken): `v x y z r g b` (6 numbers) or
// `v x y z r g b a` (7, the alpha ignored) carry a colour; `v x y z w` (4) is a
// rational weight, no colour. `colors` has one per `v` line when any has one, white
// where one has none.
struct VertexColors {
    std::vector<glm::vec3> colors;
    std::size_t vertices = 0, colored = 0;
    int first_uncolored_line = 0, first_uncolored_vertex = 0;
    // Beyond 0..1 by more than kColorTolerance: clamped, warned with the first.
    std::size_t out_of_range = 0;
    int first_out_of_range_line = 0, first_out_of_range_vertex = 0;
    float largest = 0.0f;
    // Not a finite number: an error, as a position's is (the first).
    Statement non_finite;
    int non_finite_vertex = 0;
};

// What rounding in a writer gives (1.0000001, -1e-9, an 8-bit 255/255 printed
// short); beyond it a colour is out of range. Half an 8-bit step.
constexpr float kColorTolerance = 0.5f / 255.0f;

// What load_obj needs from the OBJ text beyond tinyobj's result.
struct ObjStatements {
    std::vector<Statement> libraries; // mtllib, one per named file
    std::vector<Statement> uses;      // usemtl
    // Per `f` line, in order: its corner count (a line is shorter than kMaxMeshBytes).
    std::vector<std::uint32_t> face_corners;
    std::size_t most_triangles = 0; // n - 2 per face of n corners: what they can make
    // Numbers tinyobj would take silently for others: `v nan` reads as 0 and an index
    // beyond 32 bits wraps to another, valid one. The first such line and its word.
    Statement non_finite, huge_index;
    // A relative index (-k) reaching before the file's first v, vt or vn: tinyobj reads
    // one that resolves to -1 as "none given" and draws the face without it.
    bool relative_out_of_range = false;
    VertexColors colors;
};

// Whether a relative index of `corner` reaches before the first of its kind, given the
// v, vt and vn counts so far.
bool relative_out_of_range(std::string_view corner, const std::size_t seen[3]) {
    std::size_t start = 0;
    for (int part = 0; part < 3 && start <= corner.size(); ++part) {
        std::size_t end = corner.find('/', start);
        end = end == std::string::npos ? corner.size() : end;
        if (start < end && corner[start] == '-') {
            const long index =
                std::strtol(std::string(corner.substr(start, end - start)).c_str(), nullptr, 10);
            if (long(seen[part]) + index < 0)
                return true;
        }
        start = end + 1;
    }
    return false;
}

// A coordinate word that is not a finite number: strtod reads it whole as NaN or
// Inf. (A word it cannot read at all is tinyobj's to report.)
bool non_finite_number(const std::string& word) {
    char* end = nullptr;
    const double value = std::strtod(word.c_str(), &end);
    return end != word.c_str() && *end == '\0' && !std::isfinite(value);
}

// A face corner (`v`, `v/t`, `v//n`, `v/t/n`) with an index beyond 32 bits.
bool huge_index(std::string_view corner) {
    std::size_t start = 0;
    while (start <= corner.size()) {
        std::size_t end = corner.find('/', start);
        if (end == std::string::npos)
            end = corner.size();
        std::size_t digits =
            start + (start < end && (corner[start] == '-' || corner[start] == '+'));
        while (digits < end && corner[digits] == '0')
            ++digits; // leading zeros do not make a number larger
        if (end - digits > 10 ||
            (end - digits == 10 && corner.compare(digits, 10, "2147483647") > 0))
            return true;
        start = end + 1;
    }
    return false;
}

// A `v` line: its position words checked as before, its colour (6 or 7 numbers) read.
void scan_vertex(const std::vector<std::string_view>& words, int number, ObjStatements& out) {
    VertexColors& vc = out.colors;
    const int vertex = int(++vc.vertices);
    const bool colored = words.size() == 7 || words.size() == 8;
    const std::size_t position_end = colored ? 4 : words.size();
    for (std::size_t k = 1; k < position_end && out.non_finite.line == 0; ++k)
        if (non_finite_number(std::string(words[k])))
            out.non_finite = {std::string(words[k]), number};
    if (!colored) {
        if (vc.first_uncolored_line == 0) {
            vc.first_uncolored_line = number;
            vc.first_uncolored_vertex = vertex;
        }
        if (!vc.colors.empty())
            vc.colors.emplace_back(1.0f);
        return;
    }
    glm::vec3 c(1.0f);
    for (std::size_t k = 4; k < words.size(); ++k) {
        const std::string word(words[k]);
        char* end = nullptr;
        const double value = std::strtod(word.c_str(), &end);
        if (end == word.c_str() || *end != '\0')
            return; // not a number: tinyobj's to report
        if (!std::isfinite(value) && vc.non_finite.line == 0) {
            vc.non_finite = {word, number};
            vc.non_finite_vertex = vertex;
        }
        if (k < 7)
            c[int(k - 4)] = float(value);
    }
    if (vc.colors.empty())
        vc.colors.assign(std::size_t(vertex - 1), glm::vec3(1.0f));
    ++vc.colored;
    const float low = std::min({c.r, c.g, c.b}), high = std::max({c.r, c.g, c.b});
    if (low < -kColorTolerance || high > 1.0f + kColorTolerance) {
        if (vc.out_of_range++ == 0) {
            vc.first_out_of_range_line = number;
            vc.first_out_of_range_vertex = vertex;
        }
        vc.largest = std::max(vc.largest, high);
    }
    vc.colors.push_back(glm::clamp(c, 0.0f, 1.0f));
}

// The statements of the text, in one pass over its lines; past `max_triangles` the
// face corners are counted but no longer kept (load_obj refuses the file).
ObjStatements scan_obj(const std::string& text, std::size_t max_triangles) {
    ObjStatements out;
    std::vector<std::string_view> words;
    std::size_t seen[3] = {0, 0, 0}; // v, vt, vn so far
    for_each_line(text, [&](std::string_view line, int number) {
        words_in(line, words);
        if (words.size() < 2)
            return;
        seen[0] += words[0] == "v" ? 1 : 0;
        seen[1] += words[0] == "vt" ? 1 : 0;
        seen[2] += words[0] == "vn" ? 1 : 0;
        if (words[0] == "f") {
            out.most_triangles += words.size() > 3 ? words.size() - 3 : 0;
            if (out.most_triangles <= max_triangles)
                out.face_corners.push_back(std::uint32_t(words.size() - 1));
            for (std::size_t k = 1; k < words.size() && out.huge_index.line == 0; ++k)
                if (huge_index(words[k]))
                    out.huge_index = {std::string(words[k]), number};
            for (std::size_t k = 1; k < words.size() && !out.relative_out_of_range; ++k)
                out.relative_out_of_range = words[k].find('-') != std::string_view::npos &&
                                            relative_out_of_range(words[k], seen);
        } else if (words[0] == "v") {
            scan_vertex(words, number, out);
        } else if ((words[0] == "vt" || words[0] == "vn") && out.non_finite.line == 0) {
            for (std::size_t k = 1; k < words.size() && out.non_finite.line == 0; ++k)
                if (non_finite_number(std::string(words[k])))
                    out.non_finite = {std::string(words[k]), number};
        } else if (words[0] == "mtllib") {
            for (std::size_t k = 1; k < words.size(); ++k)
                out.libraries.push_back({std::string(words[k]), number});
        } else if (words[0] == "usemtl") {
            std::string name = trim(std::string(line.substr(line.find("usemtl") + 6)));
            out.uses.push_back({name, number});
        }
    });
    return out;
}

// The first index out of range of the `f` lines (as tinyobj resolves them: relative
// indices against the count so far, absolute ones against the file's), which of the
// face's corners holds it, and how many lines have one.
struct BadIndex {
    int line = 0;           // 0: none found in the text
    int lines = 0;          // lines with an index out of range
    std::size_t corner = 0; // 1-based, in the face
    const char* kind = "v"; // "v", "vt" or "vn"
    std::string index;      // as written
    int available = 0;      // the file's count, or the count so far for a relative index
};

// "v index 9 is out of range (the file has 8 vertices)".
std::string describe_bad_index(const BadIndex& bad) {
    const std::string kind = bad.kind;
    const bool one = bad.available == 1;
    const char* what = kind == "v"    ? (one ? "vertex" : "vertices")
                       : kind == "vt" ? (one ? "texture coordinate" : "texture coordinates")
                                      : (one ? "normal" : "normals");
    const int index = std::atoi(bad.index.c_str());
    std::string out = "face corner " + std::to_string(bad.corner) + ": " + kind + " index " +
                      bad.index + " is out of range (";
    if (index == 0)
        out += "indices start at 1";
    else if (index < 0)
        out +=
            std::to_string(bad.available) + " " + what + (one ? " comes" : " come") + " before it";
    else
        out += "the file has " + std::to_string(bad.available) + " " + what;
    out += ")";
    if (bad.lines > 1)
        out += "; " + std::to_string(bad.lines - 1) +
               (bad.lines == 2 ? " more line has" : " more lines have") + " an index out of range";
    return out;
}

BadIndex faces_out_of_range(const std::string& text, int nv, int nt, int nn) {
    BadIndex bad;
    int seen[3] = {0, 0, 0}; // v, vt, vn so far
    const int total[3] = {nv, nt, nn};
    const char* kinds[3] = {"v", "vt", "vn"};
    std::istringstream in(text);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        std::vector<std::string> words = words_of(line);
        if (words.empty())
            continue;
        for (int k = 0; k < 3; ++k)
            seen[k] += words[0] == kinds[k] ? 1 : 0;
        if (words[0] != "f")
            continue;
        bool found = false;
        for (std::size_t k = 1; k < words.size() && !found; ++k) {
            std::string parts[3];
            std::istringstream corner(words[k]);
            for (std::string& part : parts)
                if (!std::getline(corner, part, '/'))
                    break;
            for (int p = 0; p < 3 && !found; ++p) {
                if (parts[p].empty() && p > 0)
                    continue; // vt and vn are optional
                const int index = std::atoi(parts[p].c_str());
                const int resolved = index > 0 ? index - 1 : seen[p] + index;
                if (index != 0 && resolved >= 0 && resolved < total[p])
                    continue;
                found = true;
                if (bad.lines == 0)
                    bad = {number, 0, k, kinds[p], parts[p], index < 0 ? seen[p] : total[p]};
            }
        }
        bad.lines += found ? 1 : 0;
    }
    return bad;
}

// ---------------------------------------------------------------- MTL scan

enum class MapSlot { Diffuse, Specular, Emissive, Normal, Bump, Height };

bool map_slot_of(const std::string& key, MapSlot* slot) {
    static const std::map<std::string, MapSlot> slots = {
        {"map_Kd", MapSlot::Diffuse}, {"map_Ks", MapSlot::Specular}, {"map_Ke", MapSlot::Emissive},
        {"norm", MapSlot::Normal},    {"map_Kn", MapSlot::Normal},   {"bump", MapSlot::Bump},
        {"map_bump", MapSlot::Bump},  {"map_Bump", MapSlot::Bump},   {"disp", MapSlot::Height},
    };
    auto it = slots.find(key);
    if (it == slots.end())
        return false;
    *slot = it->second;
    return true;
}

MtlMap& map_in(MtlMaterial& m, MapSlot slot) {
    switch (slot) {
    case MapSlot::Diffuse:
        return m.diffuse_map;
    case MapSlot::Specular:
        return m.specular_map;
    case MapSlot::Emissive:
        return m.emissive_map;
    case MapSlot::Normal:
        return m.normal_map;
    case MapSlot::Bump:
        return m.bump_map;
    case MapSlot::Height:
        break;
    }
    return m.height_map;
}

bool parse_number(const std::string& word, float* value) {
    char* end = nullptr;
    errno = 0;
    double d = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(d))
        return false;
    *value = static_cast<float>(d);
    return true;
}

// A grouped message: the first place something was seen and how often.
struct Seen {
    int first_line = 0;
    int count = 0;
};

struct MtlScan {
    // Per material name, first definition only (as tinyobj's name lookup).
    std::map<std::string, std::set<std::string>> stated;
    std::map<std::string, MtlMaterial> maps; // only the MtlMap fields are filled
    std::vector<Diagnostic> notes;
};

// Texture options: how many arguments each takes (the most; numbers may stop early).
struct OptionShape {
    int words;
    bool numbers;
    bool supported;
};
const std::map<std::string, OptionShape>& texture_options() {
    static const std::map<std::string, OptionShape> options = {
        {"-clamp", {1, false, true}},   {"-bm", {1, true, true}},
        {"-s", {3, true, true}},        {"-o", {3, true, true}},
        {"-blendu", {1, false, false}}, {"-blendv", {1, false, false}},
        {"-cc", {1, false, false}},     {"-boost", {1, true, false}},
        {"-mm", {2, true, false}},      {"-t", {3, true, false}},
        {"-texres", {1, true, false}},  {"-imfchan", {1, false, false}},
        {"-type", {1, false, false}},   {"-colorspace", {1, false, false}},
    };
    return options;
}

// One texture statement: its options, then the file name (the rest of the line, so
// names with spaces work). Warnings are grouped per option by the caller.
MtlMap parse_map_statement(const std::string& key, const std::string& rest, const fs::path& dir,
                           const std::string& mtl_file, int line, const Confinement& confinement,
                           std::map<std::string, Seen>& unsupported,
                           std::map<std::string, Seen>& unknown, Diagnostics& diag) {
    MtlMap map;
    map.key = key;
    map.mtl_file = mtl_file;
    map.line = line;
    std::vector<std::string> words = words_of(rest);
    std::size_t k = 0;
    auto note = [&](std::map<std::string, Seen>& where, const std::string& option) {
        Seen& seen = where[option];
        if (seen.count++ == 0)
            seen.first_line = line;
    };
    while (k < words.size() && words[k].size() > 1 && words[k][0] == '-') {
        const std::string option = words[k++];
        auto known = texture_options().find(option);
        std::vector<float> numbers;
        std::string word;
        if (known == texture_options().end()) {
            note(unknown, option);
            // Its arguments are unknown too: skip what reads as numbers.
            float ignored;
            while (k + 1 < words.size() && parse_number(words[k], &ignored))
                ++k;
            continue;
        }
        const OptionShape& shape = known->second;
        for (int a = 0; a < shape.words && k + 1 < words.size(); ++a) {
            float value;
            if (shape.numbers) {
                if (!parse_number(words[k], &value))
                    break;
                numbers.push_back(value);
            } else {
                word = words[k];
            }
            ++k;
        }
        if (!shape.supported) {
            note(unsupported, option);
            continue;
        }
        if (option == "-clamp") {
            map.clamp = word == "on";
            if (word != "on" && word != "off")
                diag.warning({mtl_file, line, 0}, "-clamp takes on or off, got " +
                                                      lanterne::quoted(word) + "; read as off");
        } else if (numbers.empty()) {
            diag.warning({mtl_file, line, 0}, option + " needs a number; ignored");
        } else if (option == "-bm") {
            map.bump_multiplier = numbers[0];
        } else if (option == "-s") {
            map.uv_scale = glm::vec2(numbers[0], numbers.size() > 1 ? numbers[1] : 1.0f);
        } else if (option == "-o") {
            map.uv_offset = glm::vec2(numbers[0], numbers.size() > 1 ? numbers[1] : 0.0f);
        }
    }
    std::string name;
    for (; k < words.size(); ++k)
        name += (name.empty() ? "" : " ") + words[k];
    map.name = name;
    map.path = resolve_texture(dir, name);
    std::string outside;
    if (name.empty()) {
        diag.warning({mtl_file, line, 0}, key + " names no file; ignored");
    } else if (!confinement.admits(map.path, &outside)) {
        // An error, where a missing image is a warning: the load is refused, not drawn
        // without the map, so that whoever confined it learns what the MTL reached for.
        diag.error({mtl_file, line, 0}, key + " " + lanterne::quoted(name) + " " + outside);
        map.path.clear();
    }
    return map;
}

// Keys that only name, or that feed what Lanterne reads.
bool read_key(const std::string& key) {
    return key == "newmtl" || key == "Kd" || key == "Ks" || key == "Ke" || key == "Ns";
}

void scan_mtl(const std::string& text, const std::string& mtl_file, const fs::path& dir,
              const Confinement& confinement, MtlScan& scan, Diagnostics& diag) {
    std::map<std::string, Seen> ignored, unsupported, unknown;
    std::set<std::string>* stated = nullptr;
    MtlMaterial* maps = nullptr;
    std::istringstream in(text);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        std::istringstream words(line);
        std::string key;
        if (!(words >> key) || key[0] == '#')
            continue;
        std::string rest;
        std::getline(words, rest);
        if (key == "newmtl") {
            std::string name = trim(rest);
            const bool first_definition = scan.stated.count(name) == 0;
            stated = first_definition ? &scan.stated[name] : nullptr;
            maps = first_definition ? &scan.maps[name] : nullptr;
            continue;
        }
        MapSlot slot;
        if (map_slot_of(key, &slot)) {
            MtlMap map = parse_map_statement(key, rest, dir, mtl_file, number, confinement,
                                             unsupported, unknown, diag);
            if (maps && !map.empty())
                map_in(*maps, slot) = map;
        } else if (read_key(key)) {
            if (stated)
                stated->insert(key);
        } else {
            Seen& seen = ignored[key];
            if (seen.count++ == 0)
                seen.first_line = number;
        }
    }
    auto times = [](int count) {
        return count == 1 ? std::string() : " (" + std::to_string(count) + " times)";
    };
    for (const auto& [option, seen] : unsupported)
        diag.warning({mtl_file, seen.first_line, 0},
                     "texture option " + option + " is not supported; ignored" + times(seen.count));
    for (const auto& [option, seen] : unknown)
        diag.warning({mtl_file, seen.first_line, 0},
                     "unknown texture option " + option + "; ignored" + times(seen.count));
    for (const auto& [key, seen] : ignored)
        scan.notes.push_back({mtl_file, seen.first_line, 0, "",
                              key + " is not used by Lanterne; ignored" + times(seen.count)});
}

// The material's one UV transform: its diffuse map's, else its first map's that sets
// one. A map that disagrees is warned about: the mesh has one set of UVs.
void choose_uv_transform(MtlMaterial& m, Diagnostics& diag) {
    std::vector<const MtlMap*> maps;
    for (const MtlMap* map : {&m.diffuse_map, &m.specular_map, &m.emissive_map, &m.normal_map,
                              &m.bump_map, &m.height_map})
        if (!map->empty())
            maps.push_back(map);
    if (maps.empty())
        return;
    const MtlMap* chosen = maps.front();
    if (m.diffuse_map.empty())
        for (const MtlMap* map : maps)
            if (map->uv_scale != glm::vec2(1.0f) || map->uv_offset != glm::vec2(0.0f)) {
                chosen = map;
                break;
            }
    m.uv_scale = chosen->uv_scale;
    m.uv_offset = chosen->uv_offset;
    for (const MtlMap* map : maps)
        if (map->uv_scale != chosen->uv_scale || map->uv_offset != chosen->uv_offset)
            diag.warning({map->mtl_file, map->line, 0},
                         "the -s/-o of " + map->key + " differ from those of " + chosen->key +
                             " (line " + std::to_string(chosen->line) +
                             "): a material has one UV transform, so " + chosen->key +
                             "'s is used");
}

MtlMaterial convert_material(const tinyobj::material_t& m, const MtlScan& scan, Diagnostics& diag) {
    MtlMaterial out;
    auto found_maps = scan.maps.find(m.name);
    if (found_maps != scan.maps.end())
        out = found_maps->second;
    out.name = m.name;
    auto found_stated = scan.stated.find(m.name);
    const std::set<std::string> none;
    const std::set<std::string>& stated =
        found_stated != scan.stated.end() ? found_stated->second : none;
    // tinyobj fills absent values with 0 (and Ns with 1), where MtlMaterial has defaults.
    if (stated.count("Kd"))
        out.diffuse = glm::vec3(m.diffuse[0], m.diffuse[1], m.diffuse[2]);
    if (stated.count("Ks"))
        out.specular = glm::vec3(m.specular[0], m.specular[1], m.specular[2]);
    if (stated.count("Ke"))
        out.emissive = glm::vec3(m.emission[0], m.emission[1], m.emission[2]);
    if (stated.count("Ns"))
        out.shininess = static_cast<float>(m.shininess);
    choose_uv_transform(out, diag);
    return out;
}

bool finite3(const tinyobj::real_t* p) {
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

// tinyobj's MTL reader, over the MTL texts load_obj has already read (and decoded
// from UTF-16) for its own scan: each file is read once. A name the scan did not
// read is read here, the same way.
class Utf8MaterialReader : public tinyobj::MaterialReader {
  public:
    Utf8MaterialReader(fs::path dir, const std::map<std::string, std::string>& texts,
                       const Confinement& confinement)
        : dir_(std::move(dir)), texts_(texts), confinement_(confinement) {}
    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* names, std::string* warn,
                    std::string* /*err*/) override {
        const std::string path = (dir_ / name).lexically_normal().string();
        std::string read;
        auto found = texts_.find(path);
        const std::string* text = found != texts_.end() ? &found->second : nullptr;
        if (!text && read_file(path, confinement_, read))
            text = &read;
        if (!text) {
            // load_obj has reported it at its mtllib line.
            if (warn)
                *warn += "Material file [ " + name + " ] not found.\n";
            return false;
        }
        std::istringstream in(*text);
        std::string problems;
        tinyobj::LoadMtl(names, materials, &in, warn, &problems);
        if (warn)
            *warn += problems;
        return true;
    }

  private:
    fs::path dir_;
    const std::map<std::string, std::string>& texts_;
    const Confinement& confinement_;
};

// Faces that meet at a sharper angle than this keep their own normals where the
// file gives none and no smoothing groups: between three.js's 30 and assimp's 175,
// so that boxes are flat and coarse round shapes (a 6-sided cylinder) smooth.
constexpr double kCreaseDegrees = 60.0;

struct Corner {
    int v, vt, vn;
    bool operator<(const Corner& o) const {
        return std::tie(v, vt, vn) < std::tie(o.v, o.vt, o.vn);
    }
};

// ---------------------------------------------------------------- material libraries

// The MTL files an OBJ's mtllib lines name, scanned for what tinyobj does not keep
// (lines, map_Kn, options), and their texts, by resolved path, for tinyobj too.
struct MaterialLibraries {
    MtlScan scan;
    bool missing = false; // some library was refused or unreadable
    std::map<std::string, std::string> texts;
};

// A missing library is a warning, one outside the confinement an error (see the
// policy at the top); `found` receives every library admitted, read or not.
MaterialLibraries read_material_libraries(const ObjStatements& statements, const std::string& path,
                                          const fs::path& dir, const Confinement& confinement,
                                          std::vector<std::string>& found, Diagnostics& diag) {
    MaterialLibraries out;
    std::set<std::string> seen;
    for (const Statement& lib : statements.libraries) {
        if (!seen.insert(lib.value).second)
            continue;
        const std::string mtl_path = (dir / lib.value).lexically_normal().string();
        std::string mtl_text, mtl_reason;
        if (!confinement.admits(mtl_path, &mtl_reason)) {
            // An error, where a missing library is a warning (see the policy at the top).
            diag.error({path, lib.line, 0},
                       "mtllib " + lanterne::quoted(lib.value) + " " + mtl_reason);
            out.missing = true;
            continue;
        }
        found.push_back(mtl_path);
        if (!read_file(mtl_path, confinement, mtl_text, &mtl_reason)) {
            out.missing = true;
            diag.warning({path, lib.line, 0},
                         "cannot read material library " + lanterne::quoted(mtl_path) + " (" +
                             mtl_reason +
                             "): the faces that use its materials get the default material");
            continue;
        }
        scan_mtl(mtl_text, mtl_path, dir, confinement, out.scan, diag);
        out.texts.emplace(mtl_path, std::move(mtl_text));
    }
    return out;
}

// Warnings that are errors here (see the policy at the top): a usemtl no library
// defines, or one without any library.
void warn_of_unknown_materials(const ObjStatements& statements, bool library_missing,
                               const std::vector<tinyobj::material_t>& materials,
                               const std::string& path, Diagnostics& diag) {
    if (statements.libraries.empty()) {
        // Exporters write `usemtl Default` without any library: nothing to misspell.
        if (!statements.uses.empty())
            diag.warning({path, statements.uses.front().line, 0},
                         "usemtl without any mtllib: the faces get the default material");
        return;
    }
    if (library_missing)
        return;
    std::vector<std::string> defined;
    for (const tinyobj::material_t& m : materials)
        defined.push_back(m.name);
    // Hashed, and no suggestion once the warnings are only counted: 100k unknown
    // names against 100k materials would otherwise take minutes.
    const std::unordered_set<std::string> known(defined.begin(), defined.end());
    std::unordered_set<std::string> reported;
    for (const Statement& use : statements.uses)
        if (!known.count(use.value) && reported.insert(use.value).second) {
            const std::string near = diag.warning_limit_reached(path)
                                         ? std::string()
                                         : closest_match(use.value, defined);
            diag.warning(
                {path, use.line, 0},
                "usemtl " + lanterne::quoted(use.value) +
                    ": no material library of this OBJ defines it" +
                    (near.empty() ? "" : " (did you mean " + lanterne::quoted(near) + "?)") +
                    "; its faces get the default material");
        }
}

// ---------------------------------------------------------------- tinyobj

struct ParsedObj {
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    int vertex_count() const { return static_cast<int>(attrib.vertices.size() / 3); }
    int normal_count() const { return static_cast<int>(attrib.normals.size() / 3); }
    int texcoord_count() const { return static_cast<int>(attrib.texcoords.size() / 2); }
    glm::dvec3 position(int v) const {
        return glm::dvec3(attrib.vertices[3 * v], attrib.vertices[3 * v + 1],
                          attrib.vertices[3 * v + 2]);
    }
};

// tinyobj over the mended text; false with tinyobj's errors, joined, in `message`.
bool parse_with_tinyobj(const std::string& text, const fs::path& dir,
                        const MaterialLibraries& libraries, const Confinement& confinement,
                        ParsedObj& parsed, std::string& message) {
    std::string warn, err;
    Utf8MaterialReader mtl_reader(dir, libraries.texts, confinement);
    std::istringstream stream(text);
    // Not tinyobj's triangulation: it loses triangles of concave polygons (see
    // triangulate_polygon).
    bool ok = tinyobj::LoadObj(&parsed.attrib, &parsed.shapes, &parsed.materials, &warn, &err,
                               &stream, &mtl_reader,
                               /*triangulate=*/false,
                               /*default_vcols_fallback=*/false);
    err = trim(err);
    if (ok && err.empty())
        return true;
    for (const std::string& l : lines_of(err))
        message += (message.empty() ? "" : "; ") + l;
    return false;
}

// ---------------------------------------------------------------- faces

struct Triangle {
    Corner c[3];
    int material;
    unsigned smoothing; // the face's `s` group, 0: off (or none given)
};

// The triangles of every face, each index verified, and what was wrong.
struct Faces {
    std::vector<Triangle> triangles;
    bool bad_index = false, bad_value = false, too_many_triangles = false;
};

// Each face's corner count. tinyobj keeps it in a byte, so a polygon of 256 corners
// or more wraps around: the text's counts, where they agree with tinyobj's modulo 256.
std::vector<std::size_t> face_corner_counts(const ParsedObj& parsed,
                                            const ObjStatements& statements) {
    std::vector<std::size_t> counts;
    for (const tinyobj::shape_t& shape : parsed.shapes)
        counts.insert(counts.end(), shape.mesh.num_face_vertices.begin(),
                      shape.mesh.num_face_vertices.end());
    if (statements.face_corners.size() == counts.size() &&
        std::equal(counts.begin(), counts.end(), statements.face_corners.begin(),
                   [](std::size_t stored, std::size_t text) { return stored == text % 256; }))
        counts.assign(statements.face_corners.begin(), statements.face_corners.end());
    return counts;
}

// The corners of the face of `count` corners at `offset`, those with a valid index;
// flags an invalid index or a value that is not finite in `faces`.
std::vector<Corner> face_corners(const ParsedObj& parsed, const tinyobj::mesh_t& m,
                                 std::size_t offset, std::size_t count, Faces& faces) {
    const int nv = parsed.vertex_count(), nn = parsed.normal_count(), nt = parsed.texcoord_count();
    const tinyobj::attrib_t& attrib = parsed.attrib;
    std::vector<Corner> poly;
    for (std::size_t k = 0; k < count; ++k) {
        const tinyobj::index_t& ix = m.indices[offset + k];
        Corner c{ix.vertex_index, ix.texcoord_index, ix.normal_index};
        if (c.v < 0 || c.v >= nv || c.vt < -1 || c.vt >= nt || c.vn < -1 || c.vn >= nn) {
            faces.bad_index = true;
            continue;
        }
        if (!finite3(&attrib.vertices[3 * c.v]) ||
            (c.vn >= 0 && !finite3(&attrib.normals[3 * c.vn])) ||
            (c.vt >= 0 && !(std::isfinite(attrib.texcoords[2 * c.vt]) &&
                            std::isfinite(attrib.texcoords[2 * c.vt + 1]))))
            faces.bad_value = true;
        poly.push_back(c);
    }
    return poly;
}

// One shape's faces, triangulated, into `faces`; `face` counts faces across shapes.
void shape_triangles(const ParsedObj& parsed, const tinyobj::mesh_t& m,
                     const std::vector<std::size_t>& corner_counts, std::size_t& face,
                     std::size_t max_triangles, Faces& faces, std::size_t& work) {
    std::size_t offset = 0;
    for (std::size_t f = 0; f < m.num_face_vertices.size() && !faces.too_many_triangles; ++f) {
        const std::size_t count = corner_counts[face++];
        if (count < 3) { // no triangle; and count - 2 below must not wrap
            offset += count;
            continue;
        }
        if (offset + count > m.indices.size()) {
            faces.bad_index = true;
            break;
        }
        int material = f < m.material_ids.size() ? m.material_ids[f] : -1;
        const unsigned smoothing = f < m.smoothing_group_ids.size() ? m.smoothing_group_ids[f] : 0u;
        if (material < 0 || material >= static_cast<int>(parsed.materials.size()))
            material = -1;
        std::vector<Corner> poly = face_corners(parsed, m, offset, count, faces);
        offset += count;
        if (poly.size() != count || faces.bad_value)
            continue;
        // Before the triangulation's own cost; it gives at most count - 2 triangles,
        // so no check is needed after it.
        if (faces.triangles.size() + count - 2 > max_triangles) {
            faces.too_many_triangles = true;
            break;
        }
        std::vector<glm::dvec3> points;
        for (const Corner& c : poly)
            points.push_back(parsed.position(c.v));
        for (const Triangle3& t : triangulate_polygon(points, &work))
            faces.triangles.push_back({{poly[t[0]], poly[t[1]], poly[t[2]]}, material, smoothing});
    }
}

Faces collect_triangles(const ParsedObj& parsed, const ObjStatements& statements,
                        std::size_t max_triangles, std::size_t& work) {
    Faces faces;
    const std::vector<std::size_t> corner_counts = face_corner_counts(parsed, statements);
    std::size_t face = 0;
    for (const tinyobj::shape_t& shape : parsed.shapes)
        shape_triangles(parsed, shape.mesh, corner_counts, face, max_triangles, faces, work);
    return faces;
}

// Every problem of the faces and coordinates, reported at its line of the OBJ file
// (0: the whole file); false when there was one.
using ObjError = std::function<void(int line, const std::string&)>;
bool faces_usable(const Faces& faces, const ObjStatements& statements, const std::string& text,
                  const ParsedObj& parsed, const ObjError& error) {
    bool ok = true;
    if (faces.bad_index || statements.relative_out_of_range) {
        const BadIndex bad = faces_out_of_range(text, parsed.vertex_count(),
                                                parsed.texcoord_count(), parsed.normal_count());
        error(bad.line, bad.line > 0 ? describe_bad_index(bad) : "a face index is out of range");
        ok = false;
    }
    if (statements.non_finite.line > 0) {
        error(statements.non_finite.line,
              "a coordinate is not a finite number (" + statements.non_finite.value + ")");
        ok = false;
    } else if (faces.bad_value) {
        error(0, "a coordinate is not a finite number");
        ok = false;
    }
    // As a position's: a colour that is not a number has no value to clamp to.
    const VertexColors& colors = statements.colors;
    if (colors.non_finite.line > 0) {
        error(colors.non_finite.line, "vertex " + std::to_string(colors.non_finite_vertex) +
                                          " has a colour that is not a finite number (" +
                                          colors.non_finite.value + ")");
        ok = false;
    }
    if (statements.huge_index.line > 0) {
        error(statements.huge_index.line,
              "a face index is beyond 32 bits (" + statements.huge_index.value + ")");
        ok = false;
    }
    if (faces.triangles.empty() && !faces.bad_index && !statements.relative_out_of_range) {
        error(0, "the file has no faces");
        ok = false;
    }
    return ok;
}

// ---------------------------------------------------------------- mesh assembly

// The direction of a face normal, or zero where it has none (a zero-area face);
// scaled first, so that a normal too long to square still has one.
glm::dvec3 direction_of(const glm::dvec3& n) {
    const double big = std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)});
    if (!(big > 0.0) || !std::isfinite(big))
        return glm::dvec3(0.0);
    const glm::dvec3 scaled = n / big;
    return scaled / glm::length(scaled);
}

// The cell of a unit direction on a cube map of `side` x `side` cells per face.
std::uint32_t cube_cell(const glm::dvec3& d, std::uint32_t side) {
    const glm::dvec3 a = glm::abs(d);
    const int axis = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
    const double major = a[axis];
    auto cell = [&](double minor) {
        return std::min(side - 1, std::uint32_t((minor / major + 1.0) * 0.5 * side));
    };
    const std::uint32_t face = std::uint32_t(axis * 2 + (d[axis] < 0.0 ? 1 : 0));
    return (face * side + cell(d[(axis + 1) % 3])) * side + cell(d[(axis + 2) % 3]);
}

// Normals for corners without a usable one, area-weighted over the faces that
// share the corner's position (whatever their UVs) and are smooth with the
// corner's face. Which faces are smooth together: with `s` groups in the file,
// as the OBJ specification says (the faces of one group; group 0 or `s off` is
// flat); without, those within kCreaseDegrees of the face, so that a cube
// exported without normals has flat sides and a sphere stays round.
//
// Work linear in the corners (a disc fan of 65,536 faces took 15.5 s when every
// corner summed every face at its vertex, issue 20): at a vertex of at most
// kFewFaces faces each corner still sums them face by face, as the rule reads; at a
// vertex of more, the sums are made once for the vertex (Crowded).
class GeneratedNormals {
  public:
    GeneratedNormals(const std::vector<Triangle>& triangles, const ParsedObj& parsed)
        : triangles_(triangles),
          grouped_(std::any_of(triangles.begin(), triangles.end(),
                               [](const Triangle& t) { return t.smoothing != 0; })),
          face_normal_(triangles.size(), glm::dvec3(0.0)) {
        list_faces(parsed);
        const std::size_t vertices = first_.size() - 1;
        for (std::size_t v = 0; v < vertices; ++v)
            if (first_[v + 1] - first_[v] > kFewFaces)
                crowded_.emplace(v, crowd(v));
    }

    // Not normalized; zero only around zero-area triangles.
    glm::dvec3 at(std::size_t t, int v) const {
        if (grouped_ && triangles_[t].smoothing == 0)
            return face_normal_[t];
        const auto found = crowded_.find(static_cast<std::size_t>(v));
        if (found == crowded_.end())
            return face_by_face(t, static_cast<std::size_t>(v));
        ++work_;
        const Crowded& c = found->second;
        if (grouped_) {
            const unsigned group = triangles_[t].smoothing;
            auto it = std::lower_bound(
                c.groups.begin(), c.groups.end(), group,
                [](const std::pair<unsigned, glm::dvec3>& g, unsigned s) { return g.first < s; });
            return it != c.groups.end() && it->first == group ? it->second : glm::dvec3(0.0);
        }
        if (!(glm::length(face_normal_[t]) > 0.0))
            return c.sums[0]; // no direction of its own: every neighbor
        const std::uint32_t* begin = faces_.data() + first_[static_cast<std::size_t>(v)];
        const std::uint32_t* end = faces_.data() + first_[static_cast<std::size_t>(v) + 1];
        const std::uint32_t* it = std::lower_bound(begin, end, static_cast<std::uint32_t>(t));
        return c.sums[c.sum_of[static_cast<std::size_t>(it - begin)]];
    }

    std::size_t work() const { return work_; }

  private:
    // A vertex of more faces than this gets its sums made once (Crowded).
    static constexpr std::uint32_t kFewFaces = 64;
    // Faces all within this of one face are all within the crease of one another.
    static constexpr double kConeDegrees = kCreaseDegrees / 2.0 - 1.0;

    // The sums of a vertex of more than kFewFaces faces, each added in the order the
    // rule adds them (the file's), so that they are the rule's own floats:
    //  - with groups: one sum per smoothing group;
    //  - without, every face within kConeDegrees of the first (a disc's center, a
    //    sphere's pole): every pair is within the crease, one sum of all;
    //  - without, spread wider (a cone's apex): the faces filed by direction in the
    //    cells of a cube map (32 x 32 per side, coarser where the cells would be
    //    many), a face given the sum of the cells whose mean directions lie within
    //    the crease of its own cell's. A pair of faces within a cell's width of the
    //    crease angle may fall on the other side of it than face by face.
    struct Crowded {
        std::vector<std::pair<unsigned, glm::dvec3>> groups; // by smoothing group, sorted
        std::vector<glm::dvec3> sums;                        // without groups; [0]: every face's
        std::vector<std::uint32_t> sum_of; // per face at the vertex, in order: its sum
    };

    // Each triangle's normal, and the triangles at each vertex in the file's order
    // (first_[v] to first_[v + 1] in faces_); a triangle whose normal is not finite
    // is at none.
    void list_faces(const ParsedObj& parsed) {
        const std::size_t vertices = static_cast<std::size_t>(parsed.vertex_count());
        std::vector<bool> listed(triangles_.size(), false);
        first_.assign(vertices + 1, 0);
        for (std::size_t t = 0; t < triangles_.size(); ++t) {
            const Triangle& tri = triangles_[t];
            glm::dvec3 p0 = parsed.position(tri.c[0].v);
            glm::dvec3 c =
                glm::cross(parsed.position(tri.c[1].v) - p0, parsed.position(tri.c[2].v) - p0);
            if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
                continue;
            face_normal_[t] = c;
            listed[t] = true;
            for (const Corner& k : tri.c)
                ++first_[static_cast<std::size_t>(k.v) + 1];
        }
        for (std::size_t v = 0; v < vertices; ++v)
            first_[v + 1] += first_[v];
        faces_.resize(first_[vertices]);
        std::vector<std::uint32_t> next(first_.begin(), first_.end() - 1);
        for (std::size_t t = 0; t < triangles_.size(); ++t)
            if (listed[t])
                for (const Corner& k : triangles_[t].c)
                    faces_[next[static_cast<std::size_t>(k.v)]++] = static_cast<std::uint32_t>(t);
        work_ += faces_.size();
    }

    // The rule, face by face.
    glm::dvec3 face_by_face(std::size_t t, std::size_t v) const {
        const double own_length = glm::length(face_normal_[t]);
        glm::dvec3 sum(0.0);
        for (std::uint32_t i = first_[v]; i < first_[v + 1]; ++i) {
            const std::uint32_t u = faces_[i];
            ++work_;
            if (grouped_) {
                if (triangles_[u].smoothing != triangles_[t].smoothing)
                    continue;
            } else if (own_length > 0.0) {
                // A zero-area face has no direction of its own: it takes every neighbor.
                const double length = glm::length(face_normal_[u]);
                if (!(glm::dot(face_normal_[u], face_normal_[t]) >=
                      cos_crease_ * length * own_length))
                    continue;
            }
            sum += face_normal_[u];
        }
        return sum;
    }

    Crowded crowd(std::size_t v) const {
        const std::uint32_t* faces = faces_.data() + first_[v];
        const std::size_t count = first_[v + 1] - first_[v];
        work_ += count;
        Crowded c;
        if (grouped_) {
            std::unordered_map<unsigned, std::size_t> index;
            for (std::size_t i = 0; i < count; ++i) {
                const Triangle& tri = triangles_[faces[i]];
                auto [it, added] = index.emplace(tri.smoothing, c.groups.size());
                if (added)
                    c.groups.push_back({tri.smoothing, glm::dvec3(0.0)});
                c.groups[it->second].second += face_normal_[faces[i]];
            }
            std::sort(c.groups.begin(), c.groups.end(),
                      [](const auto& a, const auto& b) { return a.first < b.first; });
            return c;
        }
        glm::dvec3 all(0.0);
        for (std::size_t i = 0; i < count; ++i)
            all += face_normal_[faces[i]];
        c.sums = {all};
        c.sum_of.assign(count, 0);
        if (!within_cone(faces, count))
            sum_by_direction(faces, count, c);
        return c;
    }

    bool within_cone(const std::uint32_t* faces, std::size_t count) const {
        const double cos_cone = std::cos(glm::radians(kConeDegrees));
        glm::dvec3 axis(0.0);
        for (std::size_t i = 0; i < count; ++i) {
            const glm::dvec3 d = direction_of(face_normal_[faces[i]]);
            if (d == glm::dvec3(0.0))
                continue; // within the crease of every face
            if (axis == glm::dvec3(0.0))
                axis = d;
            else if (!(glm::dot(d, axis) >= cos_cone))
                return false;
        }
        return true;
    }

    void sum_by_direction(const std::uint32_t* faces, std::size_t count, Crowded& c) const;

    const std::vector<Triangle>& triangles_;
    const bool grouped_;
    std::vector<glm::dvec3> face_normal_; // 2 * area
    std::vector<std::uint32_t> first_, faces_;
    std::unordered_map<std::size_t, Crowded> crowded_;
    const double cos_crease_ = std::cos(glm::radians(kCreaseDegrees));
    mutable std::size_t work_ = 0;
};

// The cells of the faces' directions, on the finest cube map whose cells pair up in
// work within 64 per face (the coarsest, 4 x 4 per side, has 96 cells at most);
// each cell's sum is the sum of the cells within the crease of its mean direction.
void GeneratedNormals::sum_by_direction(const std::uint32_t* faces, std::size_t count,
                                        Crowded& c) const {
    struct Cell {
        glm::dvec3 sum{0.0}, direction{0.0};
    };
    std::vector<Cell> cells;
    std::vector<std::uint32_t> cell_of(count, 0);
    for (std::uint32_t side = 32;; side /= 2) {
        cells.clear();
        std::unordered_map<std::uint32_t, std::uint32_t> index;
        for (std::size_t i = 0; i < count; ++i) {
            const glm::dvec3 d = direction_of(face_normal_[faces[i]]);
            if (d == glm::dvec3(0.0))
                continue; // sum_of stays 0: every face's sum
            auto [it, added] =
                index.emplace(cube_cell(d, side), static_cast<std::uint32_t>(cells.size()));
            if (added)
                cells.emplace_back();
            cells[it->second].sum += face_normal_[faces[i]];
            cells[it->second].direction += d;
            cell_of[i] = it->second + 1;
        }
        work_ += count;
        if (side == 4 || cells.size() * cells.size() <= 64 * count)
            break;
    }
    for (Cell& cell : cells)
        cell.direction = glm::normalize(cell.direction); // within a cell: never zero
    for (const Cell& a : cells) {
        glm::dvec3 sum(0.0);
        for (const Cell& b : cells)
            if (glm::dot(a.direction, b.direction) >= cos_crease_)
                sum += b.sum;
        c.sums.push_back(sum);
    }
    work_ += cells.size() * cells.size();
    c.sum_of = std::move(cell_of);
}

// Deduplicated vertices: a corner's OBJ indices and, when generated, its normal
// (one position on a crease is one vertex per side). Returns each corner's vertex.
std::vector<std::uint32_t> build_vertices(const std::vector<Triangle>& triangles,
                                          const ParsedObj& parsed,
                                          const std::vector<glm::vec3>& colors, Mesh& mesh,
                                          std::size_t& normal_work) {
    const tinyobj::attrib_t& attrib = parsed.attrib;
    const GeneratedNormals normals(triangles, parsed);
    std::map<std::pair<Corner, std::array<float, 3>>, std::uint32_t> vertex_of;
    std::vector<std::uint32_t> corner_vertex(triangles.size() * 3);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const Corner& c = triangles[t].c[k];
            glm::dvec3 n(0.0);
            if (c.vn >= 0)
                n = glm::dvec3(attrib.normals[3 * c.vn], attrib.normals[3 * c.vn + 1],
                               attrib.normals[3 * c.vn + 2]);
            double len = glm::length(n);
            std::array<float, 3> generated{0.0f, 0.0f, 0.0f};
            if (!(len > 0.0)) { // none, or a zero normal in the file
                n = normals.at(t, c.v);
                len = glm::length(n);
                // Still zero (only in zero-area triangles): compute_tangents picks the
                // face normal or +Z.
                n = (len > 0.0 && std::isfinite(len)) ? n / len : glm::dvec3(0.0);
                generated = {float(n.x), float(n.y), float(n.z)};
                len = 1.0;
            }
            auto [it, inserted] = vertex_of.emplace(
                std::make_pair(c, generated), static_cast<std::uint32_t>(mesh.vertices.size()));
            if (inserted) {
                Vertex v;
                v.position = glm::vec3(parsed.position(c.v));
                if (c.vt >= 0)
                    v.uv = glm::vec2(attrib.texcoords[2 * c.vt], attrib.texcoords[2 * c.vt + 1]);
                v.normal = (len > 0.0 && std::isfinite(len)) ? glm::vec3(n / len) : glm::vec3(0.0f);
                mesh.vertices.push_back(v);
                if (!colors.empty())
                    mesh.colors.push_back(std::size_t(c.v) < colors.size()
                                              ? colors[std::size_t(c.v)]
                                              : glm::vec3(1.0f));
            }
            corner_vertex[3 * t + k] = it->second;
        }
    }
    normal_work += normals.work();
    return corner_vertex;
}

// One contiguous run of indices per material, in order of first use.
void build_submeshes(const std::vector<Triangle>& triangles,
                     const std::vector<std::uint32_t>& corner_vertex, Mesh& mesh) {
    std::vector<int> order;
    std::map<int, std::vector<std::size_t>> buckets;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        auto& bucket = buckets[triangles[t].material];
        if (bucket.empty())
            order.push_back(triangles[t].material);
        bucket.push_back(t);
    }
    mesh.indices.reserve(triangles.size() * 3);
    for (int material : order) {
        Submesh sub;
        sub.first_index = static_cast<std::uint32_t>(mesh.indices.size());
        sub.mtl_material = material;
        for (std::size_t t : buckets[material])
            for (int k = 0; k < 3; ++k)
                mesh.indices.push_back(corner_vertex[3 * t + k]);
        sub.index_count = static_cast<std::uint32_t>(mesh.indices.size()) - sub.first_index;
        mesh.submeshes.push_back(sub);
    }
}

// Partial colours (missing ones are white) and colours beyond 0..1 (clamped).
void warn_of_colors(const VertexColors& vc, const std::string& path, Diagnostics& diag) {
    if (vc.colored == 0)
        return;
    if (vc.colored < vc.vertices)
        diag.warning(FileLocation{path, vc.first_uncolored_line, 0},
                     std::to_string(vc.vertices - vc.colored) + " of " +
                         std::to_string(vc.vertices) +
                         " vertices have no colour (the first, vertex " +
                         std::to_string(vc.first_uncolored_vertex) +
                         ", here) where the others have one; they are white");
    if (vc.out_of_range > 0) {
        std::string hint;
        if (vc.largest > 1.5f && vc.largest <= 255.0f + kColorTolerance)
            hint = " (written as 0..255? OBJ colours are 0..1)";
        diag.warning(FileLocation{path, vc.first_out_of_range_line, 0},
                     std::to_string(vc.out_of_range) +
                         (vc.out_of_range == 1 ? " vertex has" : " vertices have") +
                         " a colour outside 0..1 (the first, vertex " +
                         std::to_string(vc.first_out_of_range_vertex) + ", here); clamped" + hint);
    }
}

} // namespace

bool load_obj(const std::string& path, const std::string& file, const std::string& json_path,
              ObjModel& out, Diagnostics& diag, const Confinement& confinement,
              std::size_t max_triangles, ObjLoadStats* stats) {
    out = ObjModel{};
    ObjLoadStats counted;
    ObjLoadStats& cost = stats ? *stats : counted;
    cost = ObjLoadStats{};
    const std::string obj = "OBJ " + lanterne::quoted(path);
    // Errors in the file at `path:line: ` (as MTL messages are), with the scene value
    // that names it under them; one about finding the file at that value.
    const std::vector<std::string> named_by =
        json_path.empty() ? std::vector<std::string>{}
                          : std::vector<std::string>{"the mesh of " + diag.where(file, json_path)};
    const ObjError error_in_obj = [&](int line, const std::string& message) {
        diag.error(Diagnostic{path, line, 0, "", message, named_by});
    };
    const std::function<void(const std::string&)> error = [&](const std::string& message) {
        diag.error(file, json_path, message);
    };

    const fs::path dir = fs::path(path).parent_path();
    std::string raw, reason;
    if (!read_file(path, confinement, raw, &reason)) {
        error("cannot read " + obj + ": " + reason);
        return false;
    }
    const std::string text = mended_obj_text(raw, cost.mended_bytes);
    raw = std::string(); // its memory, before the scan and tinyobj take more
    const ObjStatements statements = scan_obj(text, max_triangles);
    // From the scan, before tinyobj parses: a 256 MiB file of faces was refused after
    // 82 s and 6.6 GB (issue 20).
    if (statements.most_triangles > max_triangles) {
        error_in_obj(0, "more than " + std::to_string(max_triangles) +
                            " triangles, the limit of one mesh (its faces make " +
                            std::to_string(statements.most_triangles) + ")");
        return false;
    }
    MaterialLibraries libraries =
        read_material_libraries(statements, path, dir, confinement, out.material_libraries, diag);
    ParsedObj parsed;
    std::string message;
    cost.parsed_bytes = text.size();
    if (!parse_with_tinyobj(text, dir, libraries, confinement, parsed, message)) {
        error_in_obj(0, "cannot parse" + (message.empty() ? std::string() : ": " + message));
        return false;
    }
    warn_of_unknown_materials(statements, libraries.missing, parsed.materials, path, diag);

    const Faces faces = collect_triangles(parsed, statements, max_triangles, cost.ear_work);
    if (faces.too_many_triangles) {
        error_in_obj(0, "more than " + std::to_string(max_triangles) +
                            " triangles, the limit of one mesh");
        return false;
    }
    if (!faces_usable(faces, statements, text, parsed, error_in_obj))
        return false;

    Mesh& mesh = out.mesh;
    build_submeshes(
        faces.triangles,
        build_vertices(faces.triangles, parsed, statements.colors.colors, mesh, cost.normal_work),
        mesh);
    for (const tinyobj::material_t& m : parsed.materials)
        out.materials.push_back(convert_material(m, libraries.scan, diag));
    out.notes = std::move(libraries.scan.notes);
    warn_of_colors(statements.colors, path, diag);

    const TangentStats tangents = compute_tangents(mesh);
    // Faces without `vt` have no UVs to be broken (and no texture to line up).
    const bool uses_uvs = std::any_of(faces.triangles.begin(), faces.triangles.end(),
                                      [](const Triangle& t) { return t.c[0].vt >= 0; });
    if (tangents.from_normals && uses_uvs)
        diag.warning(FileLocation{path, 0, 0},
                     std::to_string(tangents.without_uv_area) + " of " +
                         std::to_string(tangents.triangles) +
                         " triangles have no UV area; tangents derived from normals; a normal "
                         "map on it will not line up");
    compute_bounds(mesh);
    return true;
}

bool apply_mtl_uv_transforms(const std::vector<MtlMaterial>& materials, Mesh& mesh) {
    auto transform_of = [&](const Submesh& sub) {
        if (sub.mtl_material < 0 || static_cast<std::size_t>(sub.mtl_material) >= materials.size())
            return std::make_pair(glm::vec2(1.0f), glm::vec2(0.0f));
        const MtlMaterial& m = materials[static_cast<std::size_t>(sub.mtl_material)];
        return std::make_pair(m.uv_scale, m.uv_offset);
    };
    bool any = false;
    for (const Submesh& sub : mesh.submeshes) {
        auto [scale, offset] = transform_of(sub);
        any = any || scale != glm::vec2(1.0f) || offset != glm::vec2(0.0f);
    }
    if (!any)
        return false;
    const std::size_t original = mesh.vertices.size();
    // The submesh that claimed each original vertex first, and the copies made for others.
    std::vector<int> owner(original, -1);
    std::vector<glm::vec2> original_uv(original);
    for (std::size_t i = 0; i < original; ++i)
        original_uv[i] = mesh.vertices[i].uv;
    std::map<std::pair<std::uint32_t, int>, std::uint32_t> copies;
    for (std::size_t s = 0; s < mesh.submeshes.size(); ++s) {
        const Submesh& sub = mesh.submeshes[s];
        auto [scale, offset] = transform_of(sub);
        auto transformed = [&, scale = scale, offset = offset](std::uint32_t index) {
            Vertex v = mesh.vertices[index];
            v.uv = original_uv[index] * scale + offset;
            return v;
        };
        auto copy = [&](std::uint32_t index) {
            mesh.vertices.push_back(transformed(index));
            if (mesh.has_colors())
                mesh.colors.push_back(mesh.colors[index]);
        };
        for (std::uint32_t k = sub.first_index; k < sub.first_index + sub.index_count; ++k) {
            std::uint32_t& index = mesh.indices[k];
            int& first = owner[index];
            if (first >= 0 &&
                transform_of(mesh.submeshes[std::size_t(first)]) == std::make_pair(scale, offset))
                continue;
            if (first < 0) {
                first = int(s);
                mesh.vertices[index] = transformed(index);
                continue;
            }
            auto [it, inserted] =
                copies.emplace(std::make_pair(index, int(s)), std::uint32_t(mesh.vertices.size()));
            if (inserted)
                copy(index);
            index = it->second;
        }
    }
    // A negative scale turns the tangent frame around.
    compute_tangents(mesh);
    return true;
}

} // namespace lanterne
