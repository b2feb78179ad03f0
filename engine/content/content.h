// Procedural content: the meshes and textures make_content writes into content/,
// and the generated hall of the scale benchmark, built in memory from the same
// generators. Context-free and deterministic: plain arithmetic and a fixed
// integer hash, so the same arguments give the same result, bit for bit, on
// every machine.
#pragma once

#include "base/diagnostics.h"
#include "geometry/mesh.h"
#include "scene/image.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

namespace lanterne::content {

// ---- polygon meshes ----

// A polygon corner: indices into PolyMesh's arrays, as an OBJ face gives them
// (0-based; n == -1: no normal, generated at load).
struct Corner {
    int v = 0, t = 0, n = -1;
};

struct Polygon {
    std::vector<Corner> corners; // counter-clockwise seen from the front
    std::string group, material; // empty: none
};

// Polygons with OBJ's separate position, UV and normal arrays, so that one
// generator serves both the OBJ files (quads, groups, materials kept) and the
// in-memory meshes (triangulated by to_mesh).
struct PolyMesh {
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec2> uvs;
    std::vector<glm::dvec3> normals;
    std::vector<Polygon> polygons;
    std::string group, material; // given to the polygons added next

    // One vertex with its own position, UV and (normalized) normal, at the same
    // index in each array.
    int vertex(const glm::dvec3& position, const glm::dvec2& uv, const glm::dvec3& normal);
    // A polygon of vertices made by vertex(), in the current group and material.
    void polygon(std::initializer_list<int> vertices);
};

// A grid of na x nb quads: position = origin + a * s + b * t for s, t in [0, 1],
// UV = uv0 + ua * s + ub * t, facing cross(a, b).
void add_grid(PolyMesh& mesh, const glm::dvec3& origin, const glm::dvec3& a, const glm::dvec3& b,
              int na, int nb, const glm::dvec2& uv0, const glm::dvec2& ua, const glm::dvec2& ub);

// Faces of the unit cube: name, outward normal, and the face's u and v directions.
struct CubeFace {
    const char* name;
    glm::dvec3 n, a, b;
};
extern const CubeFace cube_faces[6]; // px, nx, py, ny, pz, nz

// The room seen from inside: 10 x 10 m, 4 m high, floor at y = 0, 8 x 8 quads per
// side, UV = meters / 2; groups floor, ceiling, wall_back/front/left/right.
PolyMesh room();
// Unit cube centered at the origin, `subdiv` x `subdiv` quads per face, 0..1 UVs
// per face; groups px..nz, materials from `material_of(face index)` when given.
// 12 * subdiv^2 triangles.
PolyMesh cube(int subdiv, const std::function<std::string(int)>& material_of = {});
// UV sphere, radius 0.5: u around (seam duplicated), v from the south pole up;
// 2 * seg * (rings - 1) triangles.
PolyMesh sphere(int seg, int rings);
// Column of radius 0.3 and height 3 from y = 0, with caps; u once around, v = y / 2;
// groups side, bottom, top. 2 * seg * (stacks + 1) triangles.
PolyMesh pillar(int seg, int stacks);
// Torus around Y: major radius 0.4, minor 0.15; 2 * seg * sides triangles.
PolyMesh torus(int seg, int sides);

// Whether every polygon's winding agrees with its normals (or, for corners without
// one, with `outward(centroid)`): catches mistakes in a generator.
bool winding_agrees(const PolyMesh& mesh,
                    const std::function<glm::dvec3(const glm::dvec3&)>& outward);

// ---- the files of content/ ----

// An 8-bit RGB image, rows top to bottom, for content/textures/<file>.
struct TextureFile {
    std::string file;
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
};

// The procedural textures, in the order make_content writes them: a stone wall
// (diffuse, normal, height, gloss, and the normal map in DirectX's convention),
// an emissive panel (diffuse, emissive, gloss, height), floor tiles' height and a
// spot light's window gobo. All tile seamlessly.
std::vector<TextureFile> textures();

// A text file for content/models/<file>: an OBJ model or its MTL library.
struct ModelFile {
    std::string file;
    std::string text;
};

// The models, in the order make_content writes them: room, cube, sphere, pillar,
// torus, quad, the crate with its MTL, and a blob without normals. False, with
// `error` naming the model, when a model's winding disagrees with its normals.
bool model_files(std::vector<ModelFile>* files, std::string* error);

// The engine mesh of a polygon mesh whose corners use one index for position,
// UV and normal (what vertex() and polygon() make): vertices in the same order,
// polygons split into fans as the OBJ loader splits quads, one submesh without
// an MTL material, tangent frames and bounds computed (what load_obj gives).
Mesh to_mesh(const PolyMesh& mesh);

// ---- the generated hall ----
//
// A large stone hall with K objects on a grid, a height-field relief of about N
// triangles in the middle and L small orbiting lights, built through
// SceneBuilder, so the renderer and the CPU reference take it as a loaded scene
// (textures loaded, meshes with tangent frames and bounds, submesh materials
// resolved). The same options give the same scene, bit for bit.
//
// Objects, in order: "floor", the four walls "wall_north", "wall_south",
// "wall_west", "wall_east", "relief" (only when big_mesh_triangles > 0), then the
// K grid objects "cube_<i>", "sphere_<i>", "pillar_<i>", nearest the center
// first, leaving the relief's footprint empty; materials "stone", "gold", "red",
// so that each kind gets each material. Lights "light_<j>" orbit grid corners
// next to the objects (or over the raised relief), spread over the part of the
// hall the objects use; each light's sphere stays within the walls and below
// their tops, its center above the floor, which it lights. hall.cpp holds the
// dimensions.

struct HallOptions {
    int objects = 1000;               // K, 0 to 1000
    int lights = 256;                 // L, 0 to 256
    int big_mesh_triangles = 1000000; // about (within 2% from 1250 up); 0 for none
    std::string content_dir;          // the content directory: textures/stone_*.png are loaded
                                      // from content_dir/textures ("" = the working directory)
};

inline constexpr double hall_half_size = 40.0;  // interior: x, z in [-40, 40]
inline constexpr double hall_wall_height = 8.0; // floor at y = 0
inline constexpr int hall_max_objects = 1000;
inline constexpr int hall_max_lights = 256;
inline constexpr int hall_max_big_mesh_triangles = 8000000;

// The hall's meshes (UVs in meters / 2): the 80 x 80 m floor at y = 0 facing up;
// a wall 80 m wide and 8 m high in the plane z = 0 facing +z; the relief of about
// `triangles` triangles.
PolyMesh hall_floor();
PolyMesh hall_wall();
PolyMesh relief(int triangles);

// The objects that are not on the grid: floor, four walls, and the relief when
// `options.big_mesh_triangles > 0`. The scene has K plus this many objects.
int hall_fixed_object_count(const HallOptions& options);

// Options out of range are reported to `diag` and clamped; a stone texture that
// does not load is reported to `diag` (its image stays empty), as load_scene does.
Scene make_hall(const HallOptions& options, Diagnostics& diag);

} // namespace lanterne::content
