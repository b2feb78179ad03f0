// The models of content/models as OBJ text: engine/content's meshes (which the
// generated hall shares), the crate's MTL, and a lumpy blob without normals that
// only make_content writes.
#include "content/content.h"
#include "content/noise.h"

#include <glm/glm.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace lanterne::content {

namespace {

using namespace noise;

using Outward = std::function<glm::dvec3(const glm::dvec3&)>;

double snap(double x) {
    double r = std::round(x * 1e6) / 1e6;
    return r == 0.0 ? 0.0 : r; // no "-0.000000"
}

void append_faces(std::string& s, const PolyMesh& mesh) {
    char buf[160];
    std::string group = "\x01", material = "\x01";
    for (const Polygon& f : mesh.polygons) {
        if (f.group != group) {
            group = f.group;
            if (!group.empty())
                s += "g " + group + "\n";
        }
        if (f.material != material) {
            material = f.material;
            if (!material.empty())
                s += "usemtl " + material + "\n";
        }
        s += "f";
        for (const Corner& c : f.corners) {
            if (c.n >= 0)
                std::snprintf(buf, sizeof buf, " %d/%d/%d", c.v + 1, c.t + 1, c.n + 1);
            else
                std::snprintf(buf, sizeof buf, " %d/%d", c.v + 1, c.t + 1);
            s += buf;
        }
        s += "\n";
    }
}

std::string obj_text(const std::string& header, const std::string& mtllib, const PolyMesh& mesh) {
    std::string s = header;
    char buf[160];
    if (!mtllib.empty())
        s += "mtllib " + mtllib + "\n";
    for (const auto& p : mesh.positions) {
        std::snprintf(buf, sizeof buf, "v %.6f %.6f %.6f\n", snap(p.x), snap(p.y), snap(p.z));
        s += buf;
    }
    for (const auto& t : mesh.uvs) {
        std::snprintf(buf, sizeof buf, "vt %.6f %.6f\n", snap(t.x), snap(t.y));
        s += buf;
    }
    for (const auto& n : mesh.normals) {
        std::snprintf(buf, sizeof buf, "vn %.6f %.6f %.6f\n", snap(n.x), snap(n.y), snap(n.z));
        s += buf;
    }
    append_faces(s, mesh);
    return s;
}

// ---- the blob ----

constexpr int kBlobCells = 6; // quads per cube face edge

// Smooth 3D value noise from the hash.
double blob_noise(const glm::dvec3& p) {
    double sum = 0, amp = 1, norm = 0;
    glm::dvec3 q = p * 2.0;
    for (int o2 = 0; o2 < 3; ++o2) {
        glm::dvec3 f = glm::floor(q);
        glm::dvec3 t = q - f;
        t = t * t * (3.0 - 2.0 * t);
        auto h = [&](int dx, int dy, int dz) {
            std::uint32_t a = static_cast<std::uint32_t>(static_cast<int>(f.x) + dx + 1000);
            std::uint32_t b = static_cast<std::uint32_t>(static_cast<int>(f.y) + dy + 1000);
            std::uint32_t c = static_cast<std::uint32_t>(static_cast<int>(f.z) + dz + 1000);
            return rnd(a, hash32(b) ^ c, 4001U + static_cast<std::uint32_t>(o2));
        };
        double x00 = mix(h(0, 0, 0), h(1, 0, 0), t.x), x10 = mix(h(0, 1, 0), h(1, 1, 0), t.x);
        double x01 = mix(h(0, 0, 1), h(1, 0, 1), t.x), x11 = mix(h(0, 1, 1), h(1, 1, 1), t.x);
        sum += amp * mix(mix(x00, x10, t.y), mix(x01, x11, t.y), t.z);
        norm += amp;
        amp *= 0.5;
        q *= 2.0;
    }
    return sum / norm;
}

// The blob's positions, one per integer lattice point of the cube surface, so
// that the faces share the vertices along the cube's edges.
class BlobSurface {
  public:
    explicit BlobSurface(PolyMesh& mesh) : mesh_(mesh) {}

    // The position of corner (i, j) of face `cf`'s quad grid, made on first use.
    int position(const CubeFace& cf, int i, int j) {
        const double n = kBlobCells;
        glm::dvec3 lp = (cf.n * 0.5 - cf.a * 0.5 - cf.b * 0.5 + cf.a * (i / n) + cf.b * (j / n) +
                         glm::dvec3(0.5)) *
                        n;
        auto key = std::make_tuple(static_cast<int>(std::lround(lp.x)),
                                   static_cast<int>(std::lround(lp.y)),
                                   static_cast<int>(std::lround(lp.z)));
        auto it = shared_.find(key);
        if (it != shared_.end())
            return it->second;
        glm::dvec3 c(std::get<0>(key) / n * 2.0 - 1.0, std::get<1>(key) / n * 2.0 - 1.0,
                     std::get<2>(key) / n * 2.0 - 1.0);
        glm::dvec3 d = glm::normalize(c);
        double radius = 0.5 * (0.8 + 0.45 * blob_noise(d));
        glm::dvec3 p = d * radius;
        p.y = std::max(p.y, -0.3); // flattened base
        p.y += 0.3;                // resting on y = 0
        mesh_.positions.push_back(p);
        int id = static_cast<int>(mesh_.positions.size()) - 1;
        shared_[key] = id;
        return id;
    }

    // A corner at lattice point (i, j) of face `cf`, with its own UV.
    Corner corner(const CubeFace& cf, int i, int j) {
        int v = position(cf, i, j);
        mesh_.uvs.push_back({i / double(kBlobCells), j / double(kBlobCells)});
        return {v, static_cast<int>(mesh_.uvs.size()) - 1, -1};
    }

  private:
    PolyMesh& mesh_;
    std::map<std::tuple<int, int, int>, int> shared_;
};

// The 8-vertex "chip" polygon that replaces the 2 x 2 central quads (i, j in
// {2, 3}) of the +x face, the face's quads being polygons [0, n * n).
void add_chip(PolyMesh& o, BlobSurface& surface) {
    const int n = kBlobCells;
    Polygon chip;
    chip.group = "px_chip";
    const int ring[8][2] = {{2, 2}, {3, 2}, {4, 2}, {4, 3}, {4, 4}, {3, 4}, {2, 4}, {2, 3}};
    for (const auto& c : ring)
        chip.corners.push_back(surface.corner(cube_faces[0], c[0], c[1]));
    std::vector<Polygon> kept;
    for (int k = 0; k < static_cast<int>(o.polygons.size()); ++k) {
        int fi = k / (n * n), rest = k % (n * n);
        int j = rest / n, i = rest % n;
        if (fi == 0 && (i == 2 || i == 3) && (j == 2 || j == 3)) {
            if (i == 2 && j == 2)
                kept.push_back(chip);
            continue;
        }
        kept.push_back(o.polygons[k]);
    }
    o.polygons = kept;
}

// A lumpy rock without normals: a cube-sphere of quads, displaced by noise, its
// bottom flattened, one face an 8-gon. Triangulation is exercised by the
// non-planar quads and by the 8-gon.
PolyMesh blob() {
    PolyMesh o;
    BlobSurface surface(o);
    const int n = kBlobCells;
    for (const CubeFace& cf : cube_faces) {
        o.group = cf.name;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                Polygon face;
                face.group = o.group;
                const int ci[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
                for (const auto& c : ci)
                    face.corners.push_back(surface.corner(cf, c[0], c[1]));
                o.polygons.push_back(face);
            }
    }
    add_chip(o, surface);
    return o;
}

const char* kCrateMtl = "# Lanterne crate materials (paths relative to this file)\n"
                        "newmtl crate_stone\n"
                        "Kd 1 1 1\n"
                        "Ks 1 1 1\n"
                        "Ns 8\n"
                        "map_Kd ../textures/stone_diffuse.png\n"
                        "map_bump ../textures/stone_normal.png\n"
                        "map_Ks ../textures/stone_gloss.png\n"
                        "disp ../textures/stone_height.png\n"
                        "\n"
                        "newmtl crate_lid\n"
                        "Kd 0.55 0.38 0.2\n"
                        "Ks 0.6 0.55 0.45\n"
                        "Ns 32\n"
                        "\n"
                        "newmtl crate_panel\n"
                        "Kd 1 1 1\n"
                        "Ks 1 1 1\n"
                        "Ns 24\n"
                        "map_Kd ../textures/panel_diffuse.png\n"
                        "map_Ks ../textures/panel_gloss.png\n"
                        "map_Ke ../textures/panel_emissive.png\n"
                        "disp ../textures/panel_height.png\n";

// One generated model: its file, header comment, MTL library, mesh, and the
// outward direction its winding is checked against where it has no normals.
struct Model {
    const char* file;
    const char* name; // in the winding error
    const char* header;
    std::string mtllib;
    PolyMesh mesh;
    Outward outward;
};

// The tutorial's own test: one bumpy quad facing the camera (configs/quad.json).
PolyMesh quad() {
    PolyMesh mesh;
    add_grid(mesh, glm::dvec3(-1, -1, 0), glm::dvec3(2, 0, 0), glm::dvec3(0, 2, 0), 1, 1,
             glm::dvec2(0, 0), glm::dvec2(1, 0), glm::dvec2(0, 1));
    return mesh;
}

// Front (+z) is the glowing panel, top the plain lid, the rest stone.
PolyMesh crate() {
    return cube(4, [](int f) {
        return std::string(f == 4 ? "crate_panel" : f == 2 ? "crate_lid" : "crate_stone");
    });
}

glm::dvec3 from_center(const glm::dvec3& c) {
    return c;
}

glm::dvec3 from_torus_core(const glm::dvec3& c) {
    glm::dvec3 radial = glm::normalize(glm::dvec3(c.x, 0, c.z));
    return c - radial * 0.4;
}

std::vector<Model> models() {
    std::vector<Model> m;
    m.push_back({"room.obj", "room",
                 "# Lanterne room: 10 x 10 x 4 m, seen from inside (normals inward), UV = meters "
                 "/ 2\no room\n",
                 "", room(), [](const glm::dvec3& c) { return glm::dvec3(0, 2, 0) - c; }});
    m.push_back({"cube.obj", "cube",
                 "# Lanterne unit cube centered at the origin, 0..1 UVs per face\no cube\n", "",
                 cube(8), from_center});
    m.push_back({"sphere.obj", "sphere", "# Lanterne UV sphere, radius 0.5\no sphere\n", "",
                 sphere(32, 16), from_center});
    m.push_back({"pillar.obj", "pillar",
                 "# Lanterne pillar: cylinder radius 0.3, height 3, base at y = 0\no pillar\n", "",
                 pillar(24, 6),
                 [](const glm::dvec3& c) { return glm::dvec3(c.x, c.y - 1.5, c.z); }});
    m.push_back({"torus.obj", "torus",
                 "# Lanterne torus: major radius 0.4, minor radius 0.15, around Y\no torus\n", "",
                 torus(32, 16), from_torus_core});
    m.push_back({"quad.obj", "quad",
                 "# Lanterne quad: 2 x 2 m in the z = 0 plane, facing +z, 0..1 UVs\no quad\n", "",
                 quad(), [](const glm::dvec3&) { return glm::dvec3(0, 0, 1); }});
    m.push_back({"crate.obj", "cube", "# Lanterne crate: unit cube with three MTL materials\n",
                 "crate.mtl\no crate", crate(), from_center});
    m.push_back({"blob_nonormals.obj", "blob",
                 "# Lanterne blob: no normals (generated at load), quads and one polygon\no blob\n",
                 "", blob(), [](const glm::dvec3& c) { return c - glm::dvec3(0, 0.3, 0); }});
    return m;
}

} // namespace

bool model_files(std::vector<ModelFile>* files, std::string* error) {
    files->clear();
    for (const Model& m : models()) {
        if (!winding_agrees(m.mesh, m.outward)) {
            *error = std::string(m.name) + ": a face is wound against its normal";
            return false;
        }
        if (std::string(m.file) == "crate.obj")
            files->push_back({"crate.mtl", kCrateMtl});
        files->push_back({m.file, obj_text(m.header, m.mtllib, m.mesh)});
    }
    return true;
}

} // namespace lanterne::content
