// The generated hall of the scale benchmark (content.h says what it holds).
//
// Everything here is plain arithmetic on the options: the pseudo-random variation
// comes from a fixed integer hash (no <random> distributions, whose output differs
// between standard libraries), so the scene is the same on every machine.
#include "base/hash.h"
#include "content/content.h"
#include "io/image_file.h"
#include "scene/builder.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace lanterne::content {

namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

// The object grid: kGridCells x kGridCells cells of kCell meters, centered.
constexpr int kGridCells = 34;
constexpr double kCell = 2.2;
// Cells whose center is within this distance (per axis) of the center stay empty:
// the relief's footprint plus a margin (the 8 x 8 central cells).
constexpr double kReliefHalf = 8.0;
constexpr double kReliefClear = 8.8;
// Light orbit centers lie on grid corners, at most this many corners from the center
// (35.2 m), so that center + orbit radius + light radius stays inside the walls.
constexpr int kLightCornerLimit = 16;

// Light parameters.
constexpr double kLightRadiusMin = 2.3, kLightRadiusMax = 2.7;
constexpr double kOrbitRadiusMin = 0.5, kOrbitRadiusMax = 1.0;
constexpr double kPeriodMin = 5.0, kPeriodMax = 15.0;
constexpr double kMaxTiltDeg = 12.0;
constexpr double kLightHeightMin = 1.5, kLightHeightMax = 2.0; // above the 1.2 m objects
constexpr double kAboveRelief = 0.6;  // light centers this far above the relief under them
constexpr double kRaisedRelief = 0.3; // corners where the relief is this high take lights

// Mesh resolutions.
constexpr int kFloorCells = 80; // 1 m cells
constexpr int kWallCellsX = 80, kWallCellsY = 8;
constexpr int kCubeSubdiv = 4;                    // per face edge: 6 * 4 * 4 * 2 = 192 triangles
constexpr int kSphereSeg = 24, kSphereRings = 12; // 528 triangles
constexpr int kPillarSeg = 16, kPillarStacks = 6; // 224 triangles
constexpr double kPillarRadius = 0.3;             // content::pillar's

// A number in [0, 1) for item `index`, independent for each `salt`.
double unit(std::uint64_t index, std::uint64_t salt) {
    std::uint64_t h = hash64(hash64(index) ^ (salt * 0xD6E8FEB86659FD93ull));
    return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); // 2^-53
}

double lerp(double a, double b, double t) {
    return a + (b - a) * t;
}

// ---- meshes ----

// The relief's height over the floor at (x, z), |x|, |z| <= kReliefHalf: a dome
// with ripples, positive inside, sinking 5 cm under the floor at the border so
// that the floor hides the seam.
double relief_height(double x, double z) {
    auto window = [](double t) {
        double c = std::cos(kPi * t / (2.0 * kReliefHalf));
        return c * c;
    };
    double w = window(x) * window(z);
    double r = std::sqrt(x * x + z * z);
    double shape = 1.6 + 0.4 * std::sin(1.3 * x) * std::cos(1.1 * z) +
                   0.25 * std::sin(2.7 * x + 1.9 * z) + 0.15 * std::cos(3.0 * r);
    return w * shape - 0.05;
}

// Grid cells (nx, nz) with 2 * nx * nz as close to `triangles` as a near-square
// grid allows: within 0.5% at the square's size, else the closest over a range of
// aspect ratios (within 2% from 1250 triangles up).
void relief_grid(int triangles, int* nx, int* nz) {
    const double half = triangles / 2.0;
    auto error = [&](long long a, long long b) { return std::llabs(2 * a * b - triangles); };
    long long z0 = std::max(1LL, std::llround(std::sqrt(half)));
    long long x0 = std::max(1LL, std::llround(half / static_cast<double>(z0)));
    long long best_x = x0, best_z = z0;
    if (error(x0, z0) > 0.005 * triangles) {
        long long lo = std::max(1LL, z0 * 4 / 5), hi = z0 * 5 / 4 + 1;
        for (long long z = lo; z <= hi; ++z) {
            long long x = std::max(1LL, std::llround(half / static_cast<double>(z)));
            if (error(x, z) < error(best_x, best_z) ||
                (error(x, z) == error(best_x, best_z) &&
                 std::llabs(x - z) < std::llabs(best_x - best_z))) {
                best_x = x;
                best_z = z;
            }
        }
    }
    *nx = static_cast<int>(best_x);
    *nz = static_cast<int>(best_z);
}

// The highest point of the relief mesh over squares of the floor: per 0.5 m bin,
// the highest vertex of every triangle whose footprint touches the bin.
class ReliefTop {
  public:
    explicit ReliefTop(const Mesh* mesh) {
        if (!mesh)
            return;
        top_.assign(kBins * kBins, kNone);
        for (std::size_t t = 0; t < mesh->triangle_count(); ++t) {
            const glm::vec3& a = mesh->vertices[mesh->indices[3 * t]].position;
            const glm::vec3& b = mesh->vertices[mesh->indices[3 * t + 1]].position;
            const glm::vec3& c = mesh->vertices[mesh->indices[3 * t + 2]].position;
            double y = std::max({a.y, b.y, c.y});
            int i0 = bin(std::min({a.x, b.x, c.x})), i1 = bin(std::max({a.x, b.x, c.x}));
            int j0 = bin(std::min({a.z, b.z, c.z})), j1 = bin(std::max({a.z, b.z, c.z}));
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i) {
                    double& slot = top_[static_cast<std::size_t>(j * kBins + i)];
                    slot = std::max(slot, y);
                }
        }
    }

    // The highest point over the square of half-size `reach` around (x, z); below
    // the floor when the square misses the relief.
    double highest(double x, double z, double reach) const {
        if (top_.empty() || std::abs(x) - reach >= kReliefHalf ||
            std::abs(z) - reach >= kReliefHalf)
            return kNone;
        double y = kNone;
        for (int j = bin(z - reach); j <= bin(z + reach); ++j)
            for (int i = bin(x - reach); i <= bin(x + reach); ++i)
                y = std::max(y, top_[static_cast<std::size_t>(j * kBins + i)]);
        return y;
    }

  private:
    static constexpr int kBins = static_cast<int>(2 * kReliefHalf / 0.5);
    static constexpr double kNone = -1.0;
    static int bin(double v) {
        int b = static_cast<int>(std::floor((v + kReliefHalf) / 0.5));
        return std::clamp(b, 0, kBins - 1);
    }
    std::vector<double> top_;
};

// ---- materials ----

Slot constant(const glm::vec3& color) {
    Slot slot;
    slot.kind = Slot::Kind::Constant;
    slot.constant = color;
    return slot;
}

Slot texture(int index) {
    Slot slot;
    slot.kind = Slot::Kind::Texture;
    slot.texture = index;
    return slot;
}

// Fully saturated hue h in [0, 1), mixed toward white by 1 - saturation.
glm::dvec3 hue_color(double h, double saturation) {
    glm::dvec3 rgb(std::abs(h * 6.0 - 3.0) - 1.0, 2.0 - std::abs(h * 6.0 - 2.0),
                   2.0 - std::abs(h * 6.0 - 4.0));
    rgb = glm::clamp(rgb, 0.0, 1.0);
    return glm::mix(glm::dvec3(1.0), rgb, saturation);
}

int clamped(int value, int lo, int hi, const char* what, const std::string& file,
            Diagnostics& diag) {
    if (value >= lo && value <= hi)
        return value;
    int result = std::clamp(value, lo, hi);
    diag.error(file, "",
               std::string(what) + " must be " + std::to_string(lo) + " to " + std::to_string(hi) +
                   ", got " + std::to_string(value) + "; using " + std::to_string(result));
    return result;
}

} // namespace

PolyMesh hall_floor() {
    PolyMesh mesh;
    const double s = hall_half_size;
    add_grid(mesh, {-s, 0, s}, {2 * s, 0, 0}, {0, 0, -2 * s}, kFloorCells, kFloorCells, {0, 0},
             {s, 0}, {0, s});
    return mesh;
}

// Placed by rotation about Y so that it faces the hall.
PolyMesh hall_wall() {
    PolyMesh mesh;
    const double s = hall_half_size, h = hall_wall_height;
    add_grid(mesh, {-s, 0, 0}, {2 * s, 0, 0}, {0, h, 0}, kWallCellsX, kWallCellsY, {0, 0}, {s, 0},
             {0, h / 2});
    return mesh;
}

// Facing up, smooth normals from the heights, UV = meters / 2 (u = x, v = -z, as
// the floor).
PolyMesh relief(int triangles) {
    int nx = 1, nz = 1;
    relief_grid(triangles, &nx, &nz);
    const double R = kReliefHalf;
    const std::size_t row = static_cast<std::size_t>(nx) + 1;
    std::vector<double> xs(row), zs(static_cast<std::size_t>(nz) + 1);
    for (int i = 0; i <= nx; ++i)
        xs[static_cast<std::size_t>(i)] = -R + 2.0 * R * i / nx;
    for (int j = 0; j <= nz; ++j)
        zs[static_cast<std::size_t>(j)] = R - 2.0 * R * j / nz;
    std::vector<double> h(row * zs.size());
    for (std::size_t j = 0; j < zs.size(); ++j)
        for (std::size_t i = 0; i < row; ++i)
            h[j * row + i] = relief_height(xs[i], zs[j]);

    PolyMesh mesh;
    mesh.positions.reserve(h.size());
    mesh.uvs.reserve(h.size());
    mesh.normals.reserve(h.size());
    for (std::size_t j = 0; j < zs.size(); ++j) {
        std::size_t j0 = j > 0 ? j - 1 : j, j1 = j + 1 < zs.size() ? j + 1 : j;
        for (std::size_t i = 0; i < row; ++i) {
            std::size_t i0 = i > 0 ? i - 1 : i, i1 = i + 1 < row ? i + 1 : i;
            double dhdx = (h[j * row + i1] - h[j * row + i0]) / (xs[i1] - xs[i0]);
            double dhdz = (h[j1 * row + i] - h[j0 * row + i]) / (zs[j1] - zs[j0]);
            mesh.vertex({xs[i], h[j * row + i], zs[j]}, {(xs[i] + R) / 2.0, (R - zs[j]) / 2.0},
                        {-dhdx, 1.0, -dhdz});
        }
    }
    mesh.polygons.reserve(static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz));
    auto at = [&](int i, int j) { return j * static_cast<int>(row) + i; };
    for (int j = 0; j < nz; ++j)
        for (int i = 0; i < nx; ++i)
            mesh.polygon({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    return mesh;
}

int hall_fixed_object_count(const HallOptions& options) {
    return 5 + (options.big_mesh_triangles > 0 ? 1 : 0);
}

namespace {

struct HallMaterials {
    int stone = -1, gold = -1, red = -1;
};

// The four stone maps, in the order a JSON stone material registers them, each
// loaded once, then the materials.
HallMaterials add_materials(SceneBuilder& builder, Scene& scene, const std::string& content_dir,
                            Diagnostics& diag) {
    const char* maps[4] = {"diffuse", "normal", "height", "gloss"};
    int stone_map[4];
    for (int k = 0; k < 4; ++k) {
        std::string path =
            (fs::path(content_dir) / "textures" / (std::string("stone_") + maps[k] + ".png"))
                .lexically_normal()
                .string();
        stone_map[k] = builder.add_texture(path);
        scene.textures[static_cast<std::size_t>(stone_map[k])].image =
            load_image(path, scene.file, std::string("/materials/stone/") + maps[k], diag);
    }
    Material stone;
    stone.name = "stone";
    stone.diffuse = texture(stone_map[0]);
    stone.normal = texture(stone_map[1]);
    stone.height = texture(stone_map[2]);
    stone.gloss = texture(stone_map[3]);
    stone.specular_power = 8.0f;
    Material gold;
    gold.name = "gold";
    gold.diffuse = constant({0.3f, 0.25f, 0.05f});
    gold.gloss = constant({1.0f, 0.8f, 0.2f});
    gold.specular_power = 32.0f;
    Material red;
    red.name = "red";
    red.diffuse = constant({0.55f, 0.06f, 0.05f});
    red.gloss = constant({0.35f, 0.35f, 0.35f});
    red.specular_power = 24.0f;
    HallMaterials ids;
    ids.stone = builder.add_material(std::move(stone));
    ids.gold = builder.add_material(std::move(gold));
    ids.red = builder.add_material(std::move(red));
    return ids;
}

enum MeshId { kFloor, kWall, kRelief, kCube, kSphere, kPillar, kMeshKinds };

// The hall's meshes, each built on first use, in order of first use (as
// load_scene orders them), and its objects.
class HallObjects {
  public:
    HallObjects(SceneBuilder& builder, int relief_triangles)
        : builder_(builder), relief_triangles_(relief_triangles) {
        std::fill(std::begin(mesh_of_), std::end(mesh_of_), -1);
    }

    int mesh(MeshId id) {
        if (mesh_of_[id] < 0)
            mesh_of_[id] = builder_.add_mesh(mesh_name(id), to_mesh(generate(id)));
        return mesh_of_[id];
    }

    void add(const std::string& name, MeshId id, int material, const glm::dvec3& position,
             const glm::dvec3& rotation_deg, const glm::dvec3& scale, const glm::vec2& uv_scale) {
        Object o;
        o.name = name;
        o.mesh = mesh(id);
        o.material = material;
        o.position = position;
        o.rotation_deg = rotation_deg;
        o.scale = scale;
        o.uv_scale = uv_scale;
        builder_.add_object(std::move(o));
    }

  private:
    static const char* mesh_name(MeshId id) {
        static const char* names[kMeshKinds] = {"<generated floor>",  "<generated wall>",
                                                "<generated relief>", "<generated cube>",
                                                "<generated sphere>", "<generated pillar>"};
        return names[id];
    }

    PolyMesh generate(MeshId id) const {
        switch (id) {
        case kFloor:
            return hall_floor();
        case kWall:
            return hall_wall();
        case kRelief:
            return relief(relief_triangles_);
        case kCube:
            return cube(kCubeSubdiv);
        case kSphere:
            return sphere(kSphereSeg, kSphereRings);
        case kPillar:
        case kMeshKinds:
            break;
        }
        return pillar(kPillarSeg, kPillarStacks);
    }

    SceneBuilder& builder_;
    int relief_triangles_;
    int mesh_of_[kMeshKinds];
};

// The floor and the walls (the wall mesh faces +z; rotated about Y it faces +x
// (90), -z (180), -x (-90)), and the relief.
void add_hall_shell(HallObjects& objects, int stone, bool with_relief) {
    const double s = hall_half_size;
    const glm::dvec3 one(1.0);
    const glm::vec2 uv(1.0f);
    objects.add("floor", kFloor, stone, {0, 0, 0}, {0, 0, 0}, one, uv);
    objects.add("wall_north", kWall, stone, {0, 0, -s}, {0, 0, 0}, one, uv);
    objects.add("wall_south", kWall, stone, {0, 0, s}, {0, 180, 0}, one, uv);
    objects.add("wall_west", kWall, stone, {-s, 0, 0}, {0, 90, 0}, one, uv);
    objects.add("wall_east", kWall, stone, {s, 0, 0}, {0, -90, 0}, one, uv);
    if (with_relief)
        objects.add("relief", kRelief, stone, {0, 0, 0}, {0, 0, 0}, one, uv);
}

// A grid cell in odd half-cell units (x = u * kCell / 2).
struct Cell {
    int u, v;
};

// The grid cells outside the relief's footprint, nearest the center first.
std::vector<Cell> grid_cells() {
    std::vector<Cell> cells;
    for (int j = 0; j < kGridCells; ++j)
        for (int i = 0; i < kGridCells; ++i) {
            Cell c{2 * i - (kGridCells - 1), 2 * j - (kGridCells - 1)};
            if (std::abs(c.u) * kCell / 2 < kReliefClear &&
                std::abs(c.v) * kCell / 2 < kReliefClear)
                continue;
            cells.push_back(c);
        }
    std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) {
        int da = a.u * a.u + a.v * a.v, db = b.u * b.u + b.v * b.v;
        if (da != db)
            return da < db;
        return a.v != b.v ? a.v < b.v : a.u < b.u;
    });
    return cells;
}

// Grid object i (kinds cycle cube, sphere, pillar) at floor point p.
void add_grid_object(HallObjects& objects, int i, int material, const glm::dvec2& p) {
    const std::uint64_t id = static_cast<std::uint64_t>(i);
    const double yaw = std::floor(unit(id, 1) * 360.0);
    switch (i % 3) {
    case 0: { // cube, on the floor
        double size = lerp(0.7, 1.2, unit(id, 2));
        objects.add("cube_" + std::to_string(i), kCube, material, {p.x, size / 2, p.y}, {0, yaw, 0},
                    glm::dvec3(size), glm::vec2(static_cast<float>(size / 2)));
        break;
    }
    case 1: { // sphere, on the floor
        double size = lerp(0.6, 1.2, unit(id, 2));
        objects.add(
            "sphere_" + std::to_string(i), kSphere, material, {p.x, size / 2, p.y}, {0, yaw, 0},
            glm::dvec3(size),
            glm::vec2(static_cast<float>(kPi * size / 2), static_cast<float>(kPi * size / 4)));
        break;
    }
    default: { // pillar
        double sy = lerp(0.7, 1.0, unit(id, 2));
        objects.add("pillar_" + std::to_string(i), kPillar, material, {p.x, 0, p.y}, {0, yaw, 0},
                    {1.0, sy, 1.0},
                    glm::vec2(static_cast<float>(kPi * kPillarRadius), static_cast<float>(sy)));
        break;
    }
    }
}

// The first `count` cells' objects; returns the half-size of the square they use.
double add_grid_objects(HallObjects& objects, const std::vector<Cell>& cells, int count,
                        const HallMaterials& materials) {
    const int grid_material[3] = {materials.stone, materials.gold, materials.red};
    double extent = kReliefClear;
    for (int i = 0; i < count; ++i) {
        const Cell& c = cells[static_cast<std::size_t>(i)];
        const glm::dvec2 p(c.u * kCell / 2, c.v * kCell / 2);
        extent = std::max(extent, std::max(std::abs(p.x), std::abs(p.y)) + kCell / 2);
        add_grid_object(objects, i, grid_material[(i + i / 3) % 3], p);
    }
    return extent;
}

// A grid corner in cell units: corner (a, b) lies at (a * kCell, b * kCell) and
// touches the cells ci = a + kGridCells / 2 - 1 and the one after.
struct GridCorner {
    int a, b;
};

// The corners that may take a light: next to one of the first `used` cells'
// objects, or over the raised part of the relief; every corner when none is.
std::vector<GridCorner> light_corners(const std::vector<Cell>& cells, int used,
                                      bool relief_lights) {
    std::vector<bool> used_cell(static_cast<std::size_t>(kGridCells * kGridCells), false);
    for (int i = 0; i < used; ++i) {
        const Cell& c = cells[static_cast<std::size_t>(i)];
        int ci = (c.u + kGridCells - 1) / 2, cj = (c.v + kGridCells - 1) / 2;
        used_cell[static_cast<std::size_t>(cj * kGridCells + ci)] = true;
    }
    auto cell_used = [&](int ci, int cj) {
        return ci >= 0 && cj >= 0 && ci < kGridCells && cj < kGridCells &&
               used_cell[static_cast<std::size_t>(cj * kGridCells + ci)];
    };
    std::vector<GridCorner> candidates, all;
    for (int b = -kLightCornerLimit; b <= kLightCornerLimit; ++b)
        for (int a = -kLightCornerLimit; a <= kLightCornerLimit; ++a) {
            all.push_back({a, b});
            int ci = a + kGridCells / 2, cj = b + kGridCells / 2;
            bool by_object = cell_used(ci - 1, cj - 1) || cell_used(ci, cj - 1) ||
                             cell_used(ci - 1, cj) || cell_used(ci, cj);
            double x = a * kCell, z = b * kCell;
            bool over_relief = relief_lights && std::abs(x) < kReliefHalf &&
                               std::abs(z) < kReliefHalf && relief_height(x, z) > kRaisedRelief;
            if (by_object || over_relief)
                candidates.push_back({a, b});
        }
    return candidates.empty() ? all : candidates;
}

// The candidate nearest `want`: a free one first, shared only when all are taken.
std::size_t nearest_corner(const std::vector<GridCorner>& candidates,
                           const std::vector<bool>& taken, const glm::dvec2& want) {
    std::size_t best = candidates.size();
    for (int pass = 0; pass < 2 && best == candidates.size(); ++pass) {
        double best_d = 0.0;
        for (std::size_t c = 0; c < candidates.size(); ++c) {
            if (pass == 0 && taken[c])
                continue;
            glm::dvec2 p(candidates[c].a * kCell, candidates[c].b * kCell);
            double d = glm::dot(p - want, p - want);
            if (best == candidates.size() || d < best_d) {
                best = c;
                best_d = d;
            }
        }
    }
    return best;
}

// Light k orbiting a point over floor point `corner`, its parameters from the
// hash of its index.
Light hall_light(int k, const glm::dvec2& corner, const ReliefTop& top) {
    const std::uint64_t id = static_cast<std::uint64_t>(k);
    glm::dvec3 center(corner.x, 0.0, corner.y);
    Orbit orbit;
    orbit.radius = lerp(kOrbitRadiusMin, kOrbitRadiusMax, unit(id, 11));
    orbit.period_s = lerp(kPeriodMin, kPeriodMax, unit(id, 12));
    orbit.phase_deg = std::floor(unit(id, 13) * 360.0);
    double tilt = glm::radians(kMaxTiltDeg * unit(id, 14));
    double toward = 2.0 * kPi * unit(id, 15);
    orbit.axis = {std::sin(tilt) * std::cos(toward), std::cos(tilt),
                  std::sin(tilt) * std::sin(toward)};
    center.y = lerp(kLightHeightMin, kLightHeightMax, unit(id, 16));
    // Over the relief (any part of the orbit): above its highest point there.
    double below = top.highest(center.x, center.z, orbit.radius);
    center.y = std::max(center.y, below + kAboveRelief);
    orbit.center = center;

    Light light;
    light.name = "light_" + std::to_string(k);
    light.position = center;
    light.color = hue_color(unit(id, 17), lerp(0.45, 0.85, unit(id, 18)));
    light.intensity = lerp(0.9, 1.5, unit(id, 19));
    light.radius = lerp(kLightRadiusMin, kLightRadiusMax, unit(id, 20));
    light.motion.orbit = orbit;
    return light;
}

// L lights: a near-square lattice over the square of half-size `extent` the
// objects use, each point moved to the nearest free light corner (at least
// 1.55 m from every object center).
void add_lights(SceneBuilder& builder, int L, double extent, const std::vector<Cell>& cells,
                int used, const Mesh* relief) {
    extent = std::min(extent, kLightCornerLimit * kCell);
    const int mx = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(L))));
    const int mz = (L + mx - 1) / mx;
    // The relief takes lights when the lattice is fine enough to leave the objects
    // some, or when there are no objects.
    const bool relief_lights = relief && (2.0 * extent / mx <= kReliefHalf || used == 0);
    const std::vector<GridCorner> candidates = light_corners(cells, used, relief_lights);
    std::vector<bool> taken(candidates.size(), false);
    const ReliefTop top(relief);
    for (int k = 0; k < L; ++k) {
        const int spot = static_cast<int>(static_cast<long long>(k) * mx * mz / L);
        const int sa = spot % mx, sb = spot / mx;
        const glm::dvec2 want(-extent + (sa + 0.5) * 2.0 * extent / mx,
                              -extent + (sb + 0.5) * 2.0 * extent / mz);
        const std::size_t best = nearest_corner(candidates, taken, want);
        taken[best] = true;
        const glm::dvec2 corner(candidates[best].a * kCell, candidates[best].b * kCell);
        builder.add_light(hall_light(k, corner, top));
    }
}

} // namespace

Scene make_hall(const HallOptions& options, Diagnostics& diag) {
    const std::string generic = "<generated hall>";
    const int K = clamped(options.objects, 0, hall_max_objects, "objects", generic, diag);
    const int L = clamped(options.lights, 0, hall_max_lights, "lights", generic, diag);
    const int N = clamped(options.big_mesh_triangles, 0, hall_max_big_mesh_triangles,
                          "big_mesh_triangles", generic, diag);

    Scene scene;
    scene.file = "<generated hall K=" + std::to_string(K) + ", L=" + std::to_string(L) + ">";
    scene.directory = ".";

    // Camera: at the south end, above the wall tops, looking over the hall.
    scene.camera.position = {0.0, 18.0, 38.0};
    scene.camera.target = {0.0, 1.0, -12.0};
    scene.camera.up = {0.0, 1.0, 0.0};
    scene.camera.fov_y_deg = 60.0;
    scene.camera.near = 0.1;
    scene.camera.far = 200.0;

    SceneBuilder builder(scene);
    const HallMaterials materials = add_materials(builder, scene, options.content_dir, diag);
    HallObjects objects(builder, N);
    add_hall_shell(objects, materials.stone, N > 0);
    const std::vector<Cell> cells = grid_cells();
    const int used = std::min<int>(K, static_cast<int>(cells.size()));
    const double extent = add_grid_objects(objects, cells, used, materials);
    if (L > 0) {
        const Mesh* relief =
            N > 0 ? &scene.meshes[static_cast<std::size_t>(objects.mesh(kRelief))] : nullptr;
        add_lights(builder, L, extent, cells, used, relief);
    }
    builder.finish();
    return scene;
}

} // namespace lanterne::content
