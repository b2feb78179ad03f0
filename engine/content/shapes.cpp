// The mesh generators of engine/content, shared by make_content (OBJ files) and
// the generated hall (in memory).
#include "content/content.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace lanterne::content {

namespace {

constexpr double kPi = 3.14159265358979323846;

} // namespace

int PolyMesh::vertex(const glm::dvec3& position, const glm::dvec2& uv, const glm::dvec3& normal) {
    positions.push_back(position);
    uvs.push_back(uv);
    normals.push_back(glm::normalize(normal));
    return static_cast<int>(positions.size()) - 1;
}

void PolyMesh::polygon(std::initializer_list<int> vertices) {
    Polygon p;
    p.corners.reserve(vertices.size());
    for (int i : vertices)
        p.corners.push_back({i, i, i});
    p.group = group;
    p.material = material;
    polygons.push_back(std::move(p));
}

void add_grid(PolyMesh& mesh, const glm::dvec3& origin, const glm::dvec3& a, const glm::dvec3& b,
              int na, int nb, const glm::dvec2& uv0, const glm::dvec2& ua, const glm::dvec2& ub) {
    const glm::dvec3 n = glm::normalize(glm::cross(a, b));
    const int first = static_cast<int>(mesh.positions.size());
    for (int j = 0; j <= nb; ++j)
        for (int i = 0; i <= na; ++i) {
            double s = static_cast<double>(i) / na, t = static_cast<double>(j) / nb;
            mesh.vertex(origin + a * s + b * t, uv0 + ua * s + ub * t, n);
        }
    auto at = [&](int i, int j) { return first + j * (na + 1) + i; };
    for (int j = 0; j < nb; ++j)
        for (int i = 0; i < na; ++i)
            mesh.polygon({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
}

const CubeFace cube_faces[6] = {
    {"px", {1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {"nx", {-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
    {"py", {0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {"ny", {0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
    {"pz", {0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {"nz", {0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
};

PolyMesh room() {
    PolyMesh o;
    const int n = 8;
    using V = glm::dvec3;
    using T = glm::dvec2;
    o.group = "floor"; // normal +y, u = x, v = -z
    add_grid(o, V(-5, 0, 5), V(10, 0, 0), V(0, 0, -10), n, n, T(0, 0), T(5, 0), T(0, 5));
    o.group = "ceiling"; // normal -y
    add_grid(o, V(-5, 4, -5), V(10, 0, 0), V(0, 0, 10), n, n, T(0, 0), T(5, 0), T(0, 5));
    o.group = "wall_back"; // z = -5, normal +z
    add_grid(o, V(-5, 0, -5), V(10, 0, 0), V(0, 4, 0), n, n, T(0, 0), T(5, 0), T(0, 2));
    o.group = "wall_front"; // z = +5, normal -z
    add_grid(o, V(5, 0, 5), V(-10, 0, 0), V(0, 4, 0), n, n, T(0, 0), T(5, 0), T(0, 2));
    o.group = "wall_left"; // x = -5, normal +x
    add_grid(o, V(-5, 0, 5), V(0, 0, -10), V(0, 4, 0), n, n, T(0, 0), T(5, 0), T(0, 2));
    o.group = "wall_right"; // x = +5, normal -x
    add_grid(o, V(5, 0, -5), V(0, 0, 10), V(0, 4, 0), n, n, T(0, 0), T(5, 0), T(0, 2));
    return o;
}

// Faces subdivided so that per-vertex quantities interpolate well when the cube
// is scaled into a wall.
PolyMesh cube(int subdiv, const std::function<std::string(int)>& material_of) {
    PolyMesh o;
    for (int f = 0; f < 6; ++f) {
        const CubeFace& cf = cube_faces[f];
        o.group = cf.name;
        o.material = material_of ? material_of(f) : std::string();
        add_grid(o, cf.n * 0.5 - cf.a * 0.5 - cf.b * 0.5, cf.a, cf.b, subdiv, subdiv, {0, 0},
                 {1, 0}, {0, 1});
    }
    return o;
}

PolyMesh sphere(int seg, int rings) {
    PolyMesh o;
    for (int i = 0; i <= rings; ++i) {
        double v = static_cast<double>(i) / rings;
        double lat = -kPi / 2 + v * kPi;
        for (int j = 0; j <= seg; ++j) {
            double u = static_cast<double>(j) / seg;
            double phi = 2.0 * kPi * u;
            glm::dvec3 n(std::cos(lat) * std::sin(phi), std::sin(lat),
                         std::cos(lat) * std::cos(phi));
            if (i == 0)
                n = {0, -1, 0};
            if (i == rings)
                n = {0, 1, 0};
            double pu = (i == 0 || i == rings) ? (j + 0.5) / seg : u; // pole vertices centered
            o.vertex(n * 0.5, {pu, v}, n);
        }
    }
    auto at = [&](int i, int j) { return i * (seg + 1) + j; };
    o.group = "sphere";
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < seg; ++j) {
            if (i == 0)
                o.polygon({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
            else if (i == rings - 1)
                o.polygon({at(i, j), at(i, j + 1), at(i + 1, j)});
            else
                o.polygon({at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)});
        }
    return o;
}

PolyMesh pillar(int seg, int stacks) {
    PolyMesh o;
    const double r = 0.3, height = 3.0;
    for (int i = 0; i <= stacks; ++i) {
        double y = height * i / stacks;
        for (int j = 0; j <= seg; ++j) {
            double u = static_cast<double>(j) / seg;
            double phi = 2.0 * kPi * u;
            glm::dvec3 n(std::sin(phi), 0, std::cos(phi));
            o.vertex({n.x * r, y, n.z * r}, {u, y / 2.0}, n);
        }
    }
    auto at = [&](int i, int j) { return i * (seg + 1) + j; };
    o.group = "side";
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < seg; ++j)
            o.polygon({at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)});
    for (int cap = 0; cap < 2; ++cap) {
        double y = cap ? height : 0.0;
        glm::dvec3 n(0, cap ? 1 : -1, 0);
        o.group = cap ? "top" : "bottom";
        // Top: u = x, v = -z (as the floor); bottom: u = x, v = z. Meters / 2, centered.
        auto uv = [&](double x, double z) {
            return glm::dvec2(0.5 + x / 2.0, 0.5 + (cap ? -z : z) / 2.0);
        };
        int c = o.vertex({0, y, 0}, uv(0, 0), n);
        const int ring = static_cast<int>(o.positions.size());
        for (int j = 0; j <= seg; ++j) {
            double phi = 2.0 * kPi * j / seg;
            double x = std::sin(phi) * r, z = std::cos(phi) * r;
            o.vertex({x, y, z}, uv(x, z), n);
        }
        for (int j = 0; j < seg; ++j) {
            if (cap)
                o.polygon({c, ring + j, ring + j + 1});
            else
                o.polygon({c, ring + j + 1, ring + j});
        }
    }
    return o;
}

PolyMesh torus(int seg, int sides) {
    PolyMesh o;
    const double R = 0.4, r = 0.15;
    for (int i = 0; i <= sides; ++i) {
        double v = static_cast<double>(i) / sides;
        double th = 2.0 * kPi * v; // around the tube, 0 = outer equator
        for (int j = 0; j <= seg; ++j) {
            double u = static_cast<double>(j) / seg;
            double phi = 2.0 * kPi * u;
            glm::dvec3 radial(std::sin(phi), 0, std::cos(phi));
            glm::dvec3 n = radial * std::cos(th) + glm::dvec3(0, std::sin(th), 0);
            o.vertex(radial * R + n * r, {u * 3.0, v}, n);
        }
    }
    auto at = [&](int i, int j) { return i * (seg + 1) + j; };
    o.group = "torus";
    for (int i = 0; i < sides; ++i)
        for (int j = 0; j < seg; ++j)
            o.polygon({at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)});
    return o;
}

bool winding_agrees(const PolyMesh& mesh,
                    const std::function<glm::dvec3(const glm::dvec3&)>& outward) {
    for (const Polygon& f : mesh.polygons) {
        glm::dvec3 newell(0.0), centroid(0.0), ref(0.0);
        for (std::size_t i = 0; i < f.corners.size(); ++i) {
            const glm::dvec3& p = mesh.positions[f.corners[i].v];
            const glm::dvec3& q = mesh.positions[f.corners[(i + 1) % f.corners.size()].v];
            newell += glm::dvec3((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x),
                                 (p.x - q.x) * (p.y + q.y));
            centroid += p;
            if (f.corners[i].n >= 0)
                ref += mesh.normals[f.corners[i].n];
        }
        centroid /= static_cast<double>(f.corners.size());
        if (f.corners[0].n < 0)
            ref = outward(centroid);
        if (glm::length(newell) < 1e-12)
            continue; // degenerate polygon (none expected)
        if (glm::dot(newell, ref) <= 0.0)
            return false;
    }
    return true;
}

Mesh to_mesh(const PolyMesh& poly) {
    Mesh mesh;
    mesh.vertices.resize(poly.positions.size());
    for (std::size_t i = 0; i < poly.positions.size(); ++i) {
        Vertex& v = mesh.vertices[i];
        v.position = glm::vec3(poly.positions[i]);
        v.normal = glm::vec3(poly.normals.at(i));
        v.uv = glm::vec2(poly.uvs.at(i));
    }
    std::size_t triangles = 0;
    for (const Polygon& p : poly.polygons)
        triangles += p.corners.size() >= 3 ? p.corners.size() - 2 : 0;
    mesh.indices.reserve(3 * triangles);
    for (const Polygon& p : poly.polygons) {
        for (const Corner& c : p.corners)
            if (c.v != c.t || c.v != c.n || c.v < 0 ||
                static_cast<std::size_t>(c.v) >= mesh.vertices.size())
                throw std::invalid_argument(
                    "to_mesh: a corner does not use one vertex index for position, UV and normal");
        for (std::size_t k = 1; k + 1 < p.corners.size(); ++k)
            mesh.indices.insert(mesh.indices.end(),
                                {static_cast<std::uint32_t>(p.corners[0].v),
                                 static_cast<std::uint32_t>(p.corners[k].v),
                                 static_cast<std::uint32_t>(p.corners[k + 1].v)});
    }
    Submesh all;
    all.first_index = 0;
    all.index_count = static_cast<std::uint32_t>(mesh.indices.size());
    all.mtl_material = -1;
    mesh.submeshes = {all};
    compute_tangents(mesh);
    compute_bounds(mesh);
    return mesh;
}

} // namespace lanterne::content
