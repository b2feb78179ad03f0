// A generated scene family for the scale benchmark: a large stone hall with K
// objects on a grid, a height-field relief of about N triangles in the middle and
// L small orbiting lights. Built in code as the plain structs `load_scene` produces
// (textures loaded, meshes with tangent frames and bounds, submesh materials
// resolved), so the renderer and the CPU reference take it as is. Deterministic:
// the same options give the same scene, bit for bit.
//
// Layout (right-handed, Y up, meters):
//   - the hall: x and z in [-40, 40], floor at y = 0, walls 8 m high, no ceiling;
//   - objects, in order: "floor", "wall_north" (z = -40), "wall_south" (z = +40),
//     "wall_west" (x = -40), "wall_east" (x = +40), "relief" (only when
//     big_mesh_triangles > 0), then the K grid objects "cube_<i>", "sphere_<i>",
//     "pillar_<i>" (i = 0..K-1; kinds cycle cube, sphere, pillar; materials cycle
//     stone, gold, red so that each kind gets each material);
//   - the grid: 34 x 34 cells of 2.2 m; the 8 x 8 cells under the relief
//     (x, z in [-8.8, 8.8]) stay empty; the K cells nearest the center are used.
//     Cubes 0.7 to 1.2 m and spheres 0.6 to 1.2 m across stand on the floor,
//     pillars (radius 0.3 m) are 2.1 to 3 m high; yaw varies;
//   - the relief: a regular grid height field over x, z in [-8, 8], up to about
//     2 m high, sinking 5 cm under the floor at its border;
//   - meshes, shared, in order of first use: floor (80 x 80 cells, 12800
//     triangles), wall (80 x 8 cells, 1280), relief (2 * nx * nz, within 2% of the
//     request from 1250 triangles up), cube (192), sphere (528), pillar (224);
//     stone UVs repeat every 2 m (UVs in meters / 2, or through uv_scale);
//   - materials: "stone" (the four stone maps), "gold", "red" (constants);
//   - lights "light_<j>": radius 2.3 to 2.7 m, orbiting (0.5 to 1 m, 5 to 15 s,
//     axis tilted up to 12 degrees) about centers on grid corners (so at least
//     1.55 m from every object's center), spread as a near-square lattice over
//     the part of the hall the objects use, each on the nearest free corner next
//     to an object or over the raised part of the relief; 1.5 to 2 m high (above
//     the cubes and spheres), and 0.6 m above the relief wherever the orbit
//     passes over it. Each light's sphere stays within the walls and below their
//     tops at all times; its center stays above the floor, which it lights;
//   - the camera: at (0, 18, 38) looking toward (0, 1, -12), fov 60, near 0.1,
//     far 200.
#pragma once

#include "core/diagnostics.h"
#include "scene/scene.h"

#include <string>

namespace lanterne::app {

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

// The objects that are not on the grid: floor, four walls, and the relief when
// `options.big_mesh_triangles > 0`. The scene has K plus this many objects.
int hall_fixed_object_count(const HallOptions& options);

// Options out of range are reported to `diag` and clamped; a stone texture that
// does not load is reported to `diag` (its image stays empty), as load_scene does.
Scene make_hall(const HallOptions& options, Diagnostics& diag);

} // namespace lanterne::app
