// OBJ/MTL loading with tinyobjloader (the Debian build uses double reals: its CMake
// target carries TINYOBJLOADER_USE_DOUBLE, which reaches this file through the link).
//
// Policy:
//  - Every problem that makes the mesh unusable is an error: unreadable file, parse
//    error, no faces, a face index out of range, a non-finite coordinate.
//  - tinyobj's warnings are not errors, with two exceptions: the warnings that say a
//    face referenced a missing vertex (tinyobj then drops the face silently), and
//    `usemtl` naming a material that no loaded MTL defines. A missing MTL file alone
//    (mtllib names it but no face uses its materials) is tolerated: nothing in the
//    mesh depends on it. When faces do use its materials, the error names the missing
//    library: `cannot read material library "dir/x.mtl" of OBJ "x.obj"`.
#include "assets/assets.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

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
std::string between(const std::string& line, const std::string& prefix, const std::string& open,
                    const std::string& close) {
    if (line.compare(0, prefix.size(), prefix) != 0)
        return "";
    std::size_t b = line.find(open, prefix.size());
    if (b == std::string::npos)
        return "";
    b += open.size();
    std::size_t e = line.find(close, b);
    if (e == std::string::npos)
        return "";
    return line.substr(b, e - b);
}

std::string resolve_texture(const fs::path& dir, std::string name) {
    if (name.empty())
        return "";
    std::replace(name.begin(), name.end(), '\\', '/'); // exporters on Windows
    return (dir / fs::path(name)).lexically_normal().string();
}

// `stated`: the keys the MTL gives for this material; the others keep MtlMaterial's
// defaults.
MtlMaterial convert_material(const tinyobj::material_t& m, const fs::path& dir,
                             const std::set<std::string>& stated) {
    MtlMaterial out;
    out.name = m.name;
    if (stated.count("Kd"))
        out.diffuse = glm::vec3(m.diffuse[0], m.diffuse[1], m.diffuse[2]);
    if (stated.count("Ks"))
        out.specular = glm::vec3(m.specular[0], m.specular[1], m.specular[2]);
    if (stated.count("Ke"))
        out.emissive = glm::vec3(m.emission[0], m.emission[1], m.emission[2]);
    if (stated.count("Ns"))
        out.shininess = static_cast<float>(m.shininess);
    out.diffuse_map = resolve_texture(dir, m.diffuse_texname);
    out.normal_map =
        resolve_texture(dir, !m.normal_texname.empty() ? m.normal_texname : m.bump_texname);
    out.specular_map = resolve_texture(dir, m.specular_texname);
    out.emissive_map = resolve_texture(dir, m.emissive_texname);
    out.height_map = resolve_texture(dir, m.displacement_texname);
    return out;
}

// Which of Kd / Ks / Ke / Ns each material of the OBJ's MTL files states, by name:
// tinyobj fills absent ones with 0 (and Ns with 1), where MtlMaterial has defaults.
using StatedKeys = std::map<std::string, std::set<std::string>>;

StatedKeys stated_material_keys(const std::string& obj_path, const fs::path& dir) {
    StatedKeys stated;
    std::ifstream obj(obj_path);
    std::string line;
    std::vector<std::string> libraries;
    while (std::getline(obj, line)) {
        std::istringstream words(line);
        std::string word;
        if (words >> word && word == "mtllib")
            while (words >> word)
                libraries.push_back(word);
    }
    for (const std::string& lib : libraries) {
        std::ifstream mtl(dir.empty() ? fs::path(lib) : dir / lib);
        std::set<std::string>* current = nullptr;
        bool first_definition = false;
        while (std::getline(mtl, line)) {
            std::istringstream words(line);
            std::string key;
            if (!(words >> key))
                continue;
            if (key == "newmtl") {
                std::string name;
                std::getline(words >> std::ws, name);
                name = trim(name);
                first_definition = stated.count(name) == 0;
                current = &stated[name];
            } else if (current && first_definition &&
                       (key == "Kd" || key == "Ks" || key == "Ke" || key == "Ns")) {
                current->insert(key);
            }
        }
    }
    return stated;
}

bool finite3(const tinyobj::real_t* p) {
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

struct Corner {
    int v, vt, vn;
    bool operator<(const Corner& o) const {
        return std::tie(v, vt, vn) < std::tie(o.v, o.vt, o.vn);
    }
};

} // namespace

bool load_obj(const std::string& path, const std::string& file, const std::string& json_path,
              ObjModel& out, Diagnostics& diag) {
    out = ObjModel{};
    const std::string obj = "OBJ " + quoted(path);
    auto error = [&](const std::string& message) { diag.error(file, json_path, message); };

    std::string reason = unreadable_reason(path);
    if (!reason.empty()) {
        error("cannot read " + obj + ": " + reason);
        return false;
    }

    const fs::path dir = fs::path(path).parent_path();
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    config.mtl_search_path = dir.empty() ? std::string(".") : dir.string();

    tinyobj::ObjReader reader;
    bool parsed = reader.ParseFromFile(path, config);
    std::string err = trim(reader.Error());
    if (!parsed || !err.empty()) {
        std::vector<std::string> lines = lines_of(err);
        std::string text;
        for (const std::string& l : lines)
            text += (text.empty() ? "" : "; ") + l;
        error("cannot parse " + obj + (text.empty() ? std::string() : ": " + text));
        return false;
    }

    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const std::vector<tinyobj::shape_t>& shapes = reader.GetShapes();
    const std::vector<tinyobj::material_t>& materials = reader.GetMaterials();

    // Warnings that are errors here (see the policy at the top).
    bool ok = true;
    std::vector<std::string> missing_libraries;
    std::vector<std::string> missing_materials;
    bool dropped_faces = false;
    for (const std::string& line : lines_of(reader.Warning())) {
        std::string lib = between(line, "Material file", "[ ", " ]");
        if (!lib.empty())
            missing_libraries.push_back(lib);
        std::string name = between(line, "material [", "'", "' ]");
        if (!name.empty() && line.find("not found") != std::string::npos)
            missing_materials.push_back(name);
        if (line.find("out of bounds") != std::string::npos ||
            line.find("invalid vertex index") != std::string::npos)
            dropped_faces = true;
    }
    if (!missing_materials.empty()) {
        std::set<std::string> seen;
        if (!missing_libraries.empty()) {
            for (const std::string& lib : missing_libraries)
                if (seen.insert(lib).second)
                    error("cannot read material library " +
                          quoted((dir / lib).lexically_normal().string()) + " of " + obj);
        } else {
            for (const std::string& name : missing_materials)
                if (seen.insert(name).second)
                    error(obj + " uses material " + quoted(name) +
                          ", which its material library does not define");
        }
        ok = false;
    }
    if (dropped_faces) {
        error(obj + " has a face index out of range");
        ok = false;
    }

    const int nv = static_cast<int>(attrib.vertices.size() / 3);
    const int nn = static_cast<int>(attrib.normals.size() / 3);
    const int nt = static_cast<int>(attrib.texcoords.size() / 2);

    // Collect triangles (corner triples + material), verifying every index.
    struct Triangle {
        Corner c[3];
        int material;
    };
    std::vector<Triangle> triangles;
    bool bad_index = false, bad_value = false;
    for (const tinyobj::shape_t& shape : shapes) {
        const tinyobj::mesh_t& m = shape.mesh;
        std::size_t offset = 0;
        for (std::size_t f = 0; f < m.num_face_vertices.size(); ++f) {
            const std::size_t count = m.num_face_vertices[f];
            if (offset + count > m.indices.size()) {
                bad_index = true;
                break;
            }
            int material = f < m.material_ids.size() ? m.material_ids[f] : -1;
            if (material < 0 || material >= static_cast<int>(materials.size()))
                material = -1;
            std::vector<Corner> poly;
            for (std::size_t k = 0; k < count; ++k) {
                const tinyobj::index_t& ix = m.indices[offset + k];
                Corner c{ix.vertex_index, ix.texcoord_index, ix.normal_index};
                if (c.v < 0 || c.v >= nv || c.vt < -1 || c.vt >= nt || c.vn < -1 || c.vn >= nn) {
                    bad_index = true;
                    continue;
                }
                if (!finite3(&attrib.vertices[3 * c.v]) ||
                    (c.vn >= 0 && !finite3(&attrib.normals[3 * c.vn])) ||
                    (c.vt >= 0 && !(std::isfinite(attrib.texcoords[2 * c.vt]) &&
                                    std::isfinite(attrib.texcoords[2 * c.vt + 1]))))
                    bad_value = true;
                poly.push_back(c);
            }
            offset += count;
            if (poly.size() != count)
                continue;
            // Already triangles (triangulate = true); a fan covers anything else.
            for (std::size_t k = 1; k + 1 < poly.size(); ++k)
                triangles.push_back({{poly[0], poly[k], poly[k + 1]}, material});
        }
    }
    if (bad_index && !dropped_faces) {
        error(obj + " has a face index out of range");
        ok = false;
    }
    if (bad_value) {
        error(obj + " has a coordinate that is not a finite number");
        ok = false;
    }
    if (triangles.empty() && !bad_index && !dropped_faces) {
        error(obj + " has no faces");
        ok = false;
    }
    if (!ok)
        return false;

    // Smooth, area-weighted normals per OBJ position, for corners without a normal:
    // vertices that share a position share the normal even when their UVs differ.
    // Computed for every position (cheap); used for corners without a usable normal.
    auto position = [&](int v) {
        return glm::dvec3(attrib.vertices[3 * v], attrib.vertices[3 * v + 1],
                          attrib.vertices[3 * v + 2]);
    };
    std::vector<glm::dvec3> position_normals(static_cast<std::size_t>(nv), glm::dvec3(0.0));
    for (const Triangle& t : triangles) {
        glm::dvec3 p0 = position(t.c[0].v);
        glm::dvec3 c = glm::cross(position(t.c[1].v) - p0, position(t.c[2].v) - p0);
        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
            continue;
        for (const Corner& k : t.c)
            position_normals[static_cast<std::size_t>(k.v)] += c;
    }

    // Deduplicated vertices.
    Mesh& mesh = out.mesh;
    std::map<Corner, std::uint32_t> vertex_of;
    std::vector<std::uint32_t> corner_vertex(triangles.size() * 3);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const Corner& c = triangles[t].c[k];
            auto [it, inserted] =
                vertex_of.emplace(c, static_cast<std::uint32_t>(mesh.vertices.size()));
            if (inserted) {
                Vertex v;
                v.position = glm::vec3(position(c.v));
                if (c.vt >= 0)
                    v.uv = glm::vec2(attrib.texcoords[2 * c.vt], attrib.texcoords[2 * c.vt + 1]);
                glm::dvec3 n(0.0);
                if (c.vn >= 0)
                    n = glm::dvec3(attrib.normals[3 * c.vn], attrib.normals[3 * c.vn + 1],
                                   attrib.normals[3 * c.vn + 2]);
                double len = glm::length(n);
                if (!(len > 0.0)) { // none, or a zero normal in the file
                    n = position_normals[static_cast<std::size_t>(c.v)];
                    len = glm::length(n);
                }
                // Still zero (only in zero-area triangles): compute_tangents picks the
                // face normal or +Z.
                v.normal = (len > 0.0 && std::isfinite(len)) ? glm::vec3(n / len) : glm::vec3(0.0f);
                mesh.vertices.push_back(v);
            }
            corner_vertex[3 * t + k] = it->second;
        }
    }

    // One contiguous run per material, in order of first use.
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

    if (!materials.empty()) {
        StatedKeys stated = stated_material_keys(path, dir);
        for (const tinyobj::material_t& m : materials)
            out.materials.push_back(convert_material(m, dir, stated[m.name]));
    }

    compute_tangents(mesh);
    compute_bounds(mesh);
    return true;
}

} // namespace lanterne
