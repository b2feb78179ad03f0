// The generated scale-benchmark hall (engine/content/content.h): counts, valid
// references, lights inside the hall, unit tangent frames, winding, determinism.
#include "content/content.h"
#include "scene/state.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

using namespace lanterne;
using namespace lanterne::content;

namespace {

HallOptions options(int objects, int lights, int triangles) {
    HallOptions o;
    o.objects = objects;
    o.lights = lights;
    o.big_mesh_triangles = triangles;
    o.content_dir = LANTERNE_SOURCE_DIR "/content";
    return o;
}

// The full-size hall, built once for the tests that read it.
const Scene& full_hall() {
    static const Scene scene = [] {
        Diagnostics diag;
        auto start = std::chrono::steady_clock::now();
        Scene s = make_hall(options(1000, 256, 1000000), diag);
        double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        std::size_t triangles = 0;
        for (const Object& o : s.objects)
            triangles += s.meshes[static_cast<std::size_t>(o.mesh)].triangle_count();
        std::printf("make_hall(K=1000, L=256, 1M): %.0f ms, %zu objects, %zu lights, %zu "
                    "triangles drawn\n",
                    ms, s.objects.size(), s.lights.size(), triangles);
        EXPECT_TRUE(diag.empty()) << diag.to_string();
        return s;
    }();
    return scene;
}

const Mesh& mesh_named(const Scene& scene, const std::string& object) {
    for (const Object& o : scene.objects)
        if (o.name == object)
            return scene.meshes[static_cast<std::size_t>(o.mesh)];
    ADD_FAILURE() << "no object " << object;
    static const Mesh empty;
    return empty;
}

void expect_valid_references(const Scene& scene) {
    ASSERT_EQ(scene.meshes.size(), scene.mesh_paths.size());
    std::set<std::string> names;
    for (const Object& o : scene.objects) {
        EXPECT_TRUE(names.insert(o.name).second) << "duplicate object name " << o.name;
        ASSERT_GE(o.mesh, 0) << o.name;
        ASSERT_LT(static_cast<std::size_t>(o.mesh), scene.meshes.size()) << o.name;
        EXPECT_EQ(o.mesh_path, scene.mesh_paths[static_cast<std::size_t>(o.mesh)]);
        ASSERT_GE(o.material, 0) << o.name;
        ASSERT_LT(static_cast<std::size_t>(o.material), scene.materials.size()) << o.name;
        const Mesh& m = scene.meshes[static_cast<std::size_t>(o.mesh)];
        ASSERT_EQ(o.submesh_materials.size(), m.submeshes.size()) << o.name;
        for (int material : o.submesh_materials)
            EXPECT_EQ(material, o.material) << o.name;
        EXPECT_NE(o.scale.x * o.scale.y * o.scale.z, 0.0) << o.name;
    }
    for (const Material& m : scene.materials)
        for (const Slot* slot : {&m.diffuse, &m.normal, &m.height, &m.gloss, &m.emissive})
            if (slot->is_texture()) {
                ASSERT_GE(slot->texture, 0) << m.name;
                ASSERT_LT(static_cast<std::size_t>(slot->texture), scene.textures.size()) << m.name;
            }
    for (const Mesh& m : scene.meshes) {
        ASSERT_EQ(m.submeshes.size(), 1u);
        EXPECT_EQ(m.submeshes[0].first_index, 0u);
        EXPECT_EQ(m.submeshes[0].index_count, m.indices.size());
        EXPECT_EQ(m.indices.size() % 3, 0u);
        for (std::uint32_t i : m.indices)
            ASSERT_LT(i, m.vertices.size());
    }
    names.clear();
    for (const Light& l : scene.lights)
        EXPECT_TRUE(names.insert(l.name).second) << "duplicate light name " << l.name;
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void expect_unit_frames(const Scene& scene) {
    for (std::size_t k = 0; k < scene.meshes.size(); ++k) {
        const Mesh& m = scene.meshes[k];
        int bad = 0;
        for (const Vertex& v : m.vertices) {
            glm::vec3 t(v.tangent);
            bool ok = finite(v.position) && finite(v.normal) && finite(t) &&
                      std::abs(glm::length(v.normal) - 1.0f) < 1e-4f &&
                      std::abs(glm::length(t) - 1.0f) < 1e-4f &&
                      std::abs(glm::dot(v.normal, t)) < 1e-3f &&
                      (v.tangent.w == 1.0f || v.tangent.w == -1.0f);
            if (!ok && bad++ < 3)
                ADD_FAILURE() << scene.mesh_paths[k] << ": bad frame at position " << v.position.x
                              << ", " << v.position.y << ", " << v.position.z;
        }
        EXPECT_EQ(bad, 0) << scene.mesh_paths[k];
        // Bounds hold every vertex.
        for (const Vertex& v : m.vertices)
            ASSERT_TRUE(glm::all(glm::greaterThanEqual(v.position, m.bounds_min)) &&
                        glm::all(glm::lessThanEqual(v.position, m.bounds_max)));
    }
}

// Every triangle winds counter-clockwise seen from the side its vertex normals
// point to (the renderer culls back faces).
void expect_winding(const Scene& scene) {
    for (std::size_t k = 0; k < scene.meshes.size(); ++k) {
        const Mesh& m = scene.meshes[k];
        int bad = 0;
        for (std::size_t t = 0; t < m.triangle_count(); ++t) {
            const Vertex& a = m.vertices[m.indices[3 * t]];
            const Vertex& b = m.vertices[m.indices[3 * t + 1]];
            const Vertex& c = m.vertices[m.indices[3 * t + 2]];
            glm::vec3 face = glm::cross(b.position - a.position, c.position - a.position);
            if (glm::dot(face, a.normal + b.normal + c.normal) <= 0.0f)
                ++bad;
        }
        EXPECT_EQ(bad, 0) << scene.mesh_paths[k] << ": triangles wound against their normals";
    }
}

// Each light's whole sphere within the walls and under their tops, its center
// above the floor and outside every object's box, at several times.
void expect_lights_inside(const Scene& scene) {
    struct Box {
        glm::dvec3 lo, hi;
        std::string name;
    };
    std::vector<Box> solids;
    int fixed = 0;
    const Mesh* relief = nullptr;
    for (const Object& o : scene.objects) {
        if (o.name == "floor" || o.name.rfind("wall_", 0) == 0) {
            ++fixed;
            continue;
        }
        if (o.name == "relief") {
            EXPECT_EQ(o.position, glm::dvec3(0.0));
            EXPECT_EQ(o.scale, glm::dvec3(1.0));
            relief = &scene.meshes[static_cast<std::size_t>(o.mesh)];
            continue;
        }
        const Mesh& m = scene.meshes[static_cast<std::size_t>(o.mesh)];
        glm::dmat4 x = object_transform(o);
        Box box{glm::dvec3(1e30), glm::dvec3(-1e30), o.name};
        for (int c = 0; c < 8; ++c) {
            glm::dvec3 p((c & 1) ? m.bounds_max.x : m.bounds_min.x,
                         (c & 2) ? m.bounds_max.y : m.bounds_min.y,
                         (c & 4) ? m.bounds_max.z : m.bounds_min.z);
            glm::dvec3 w(x * glm::dvec4(p, 1.0));
            box.lo = glm::min(box.lo, w);
            box.hi = glm::max(box.hi, w);
        }
        solids.push_back(box);
    }
    EXPECT_EQ(fixed, 5);
    // The relief's highest point per 0.25 m square, over the triangles touching it.
    const double lo = relief ? relief->bounds_min.x : 0.0, hi = relief ? relief->bounds_max.x : 0.0;
    const double bin = 0.25;
    const int bins = relief ? static_cast<int>(std::ceil((hi - lo) / bin)) + 1 : 0;
    std::vector<double> top(static_cast<std::size_t>(bins * bins), -1e30);
    auto bin_of = [&](double v) {
        return std::clamp(static_cast<int>((v - lo) / bin), 0, bins - 1);
    };
    if (relief) {
        EXPECT_EQ(relief->bounds_min.z, relief->bounds_min.x);
        EXPECT_EQ(relief->bounds_max.z, relief->bounds_max.x);
        for (std::size_t t = 0; t < relief->triangle_count(); ++t) {
            glm::vec3 a = relief->vertices[relief->indices[3 * t]].position;
            glm::vec3 b = relief->vertices[relief->indices[3 * t + 1]].position;
            glm::vec3 c = relief->vertices[relief->indices[3 * t + 2]].position;
            glm::vec3 mn = glm::min(a, glm::min(b, c)), mx = glm::max(a, glm::max(b, c));
            for (int j = bin_of(mn.z); j <= bin_of(mx.z); ++j)
                for (int i = bin_of(mn.x); i <= bin_of(mx.x); ++i)
                    top[static_cast<std::size_t>(j * bins + i)] =
                        std::max(top[static_cast<std::size_t>(j * bins + i)], double(mx.y));
        }
    }
    const double s = hall_half_size;
    for (const Light& light : scene.lights) {
        ASSERT_TRUE(light.motion.orbit.has_value()) << light.name;
        const Orbit& orbit = *light.motion.orbit;
        EXPECT_GE(orbit.radius, 0.5) << light.name;
        EXPECT_LE(orbit.radius, 1.0) << light.name;
        EXPECT_GE(orbit.period_s, 5.0) << light.name;
        EXPECT_LE(orbit.period_s, 15.0) << light.name;
        for (double time : {0.0, 1.3, 2.5, 3.7, 5.0, 7.1, 9.9, 12.4, 60.0}) {
            LightState state = light_at(light, time);
            const glm::dvec3& p = state.position;
            double r = state.radius;
            EXPECT_GE(r, 2.0) << light.name;
            EXPECT_LE(r, 3.0) << light.name;
            EXPECT_TRUE(p.x - r > -s && p.x + r < s && p.z - r > -s && p.z + r < s)
                << light.name << " at t = " << time << " reaches through a wall";
            EXPECT_LT(p.y + r, hall_wall_height) << light.name << " at t = " << time;
            EXPECT_GT(p.y, 0.0) << light.name << " at t = " << time;
            if (relief && p.x > lo && p.x < hi && p.z > lo && p.z < hi) {
                EXPECT_GT(p.y,
                          top[static_cast<std::size_t>(bin_of(p.z) * bins + bin_of(p.x))] + 0.3)
                    << light.name << " at t = " << time << " is under the relief's surface";
            }
            for (const Box& b : solids)
                if (glm::all(glm::greaterThan(p, b.lo)) && glm::all(glm::lessThan(p, b.hi)))
                    ADD_FAILURE() << light.name << " at t = " << time << " is inside " << b.name;
        }
    }
}

// Each light reaches some object's box or the floor, and only a few objects.
void expect_lights_local(const Scene& scene) {
    int max_touched = 0;
    for (const Light& light : scene.lights) {
        LightState state = light_at(light, 0.0);
        bool over_relief = std::abs(state.position.x) < 9.0 && std::abs(state.position.z) < 9.0;
        if (!over_relief) {
            EXPECT_LT(state.position.y, state.radius) << light.name << " does not reach the floor";
        }
        int touched = 0;
        for (const Object& o : scene.objects) {
            if (o.name == "floor" || o.name.rfind("wall_", 0) == 0 || o.name == "relief")
                continue;
            double d = glm::length(
                glm::dvec2(o.position.x - state.position.x, o.position.z - state.position.z));
            if (d < state.radius + 0.9)
                ++touched;
        }
        max_touched = std::max(max_touched, touched);
    }
    EXPECT_LE(max_touched, 12);
}

} // namespace

TEST(Hall, FullSizeCounts) {
    const Scene& scene = full_hall();
    HallOptions o = options(1000, 256, 1000000);
    EXPECT_EQ(hall_fixed_object_count(o), 6); // floor, four walls, relief
    EXPECT_EQ(scene.objects.size(), 1000u + 6u);
    EXPECT_EQ(scene.lights.size(), 256u);
    EXPECT_EQ(scene.file, "<generated hall K=1000, L=256>");
    // floor, wall, relief, cube, sphere, pillar: each shared
    EXPECT_EQ(scene.meshes.size(), 6u);
    const Mesh& relief = mesh_named(scene, "relief");
    EXPECT_NEAR(static_cast<double>(relief.triangle_count()), 1e6, 0.02 * 1e6);
    int cubes = 0, spheres = 0, pillars = 0;
    std::set<int> materials_by_kind[3];
    for (const Object& obj : scene.objects) {
        int kind = obj.name.rfind("cube_", 0) == 0     ? 0
                   : obj.name.rfind("sphere_", 0) == 0 ? 1
                   : obj.name.rfind("pillar_", 0) == 0 ? 2
                                                       : -1;
        if (kind < 0)
            continue;
        (kind == 0 ? cubes : kind == 1 ? spheres : pillars)++;
        materials_by_kind[kind].insert(obj.material);
    }
    EXPECT_EQ(cubes + spheres + pillars, 1000);
    EXPECT_GT(cubes, 300);
    EXPECT_GT(spheres, 300);
    EXPECT_GT(pillars, 300);
    for (const auto& m : materials_by_kind)
        EXPECT_EQ(m.size(), 3u); // stone, gold and red of each kind
}

TEST(Hall, FullSizeReferencesAreValid) {
    expect_valid_references(full_hall());
}

TEST(Hall, FullSizeFramesAreUnit) {
    expect_unit_frames(full_hall());
}

TEST(Hall, FullSizeWindingAgreesWithNormals) {
    expect_winding(full_hall());
}

TEST(Hall, FullSizeLightsStayInside) {
    expect_lights_inside(full_hall());
    expect_lights_local(full_hall());
}

TEST(Hall, FloorAndWallsFaceIntoTheHall) {
    const Scene& scene = full_hall();
    for (const Object& o : scene.objects) {
        if (o.name != "floor" && o.name.rfind("wall_", 0) != 0)
            continue;
        const Mesh& m = scene.meshes[static_cast<std::size_t>(o.mesh)];
        glm::dmat4 x = object_transform(o);
        glm::dmat3 nx = glm::transpose(glm::inverse(glm::dmat3(x)));
        for (std::size_t i = 0; i < m.vertices.size(); i += 97) {
            glm::dvec3 p(x * glm::dvec4(glm::dvec3(m.vertices[i].position), 1.0));
            glm::dvec3 n = glm::normalize(nx * glm::dvec3(m.vertices[i].normal));
            glm::dvec3 inward = glm::dvec3(0.0, 4.0, 0.0) - p;
            EXPECT_GT(glm::dot(n, inward), 0.0) << o.name;
            // On the hall's boundary.
            EXPECT_LE(std::abs(p.x), hall_half_size + 1e-3) << o.name;
            EXPECT_LE(std::abs(p.z), hall_half_size + 1e-3) << o.name;
            EXPECT_GE(p.y, -1e-3) << o.name;
            EXPECT_LE(p.y, hall_wall_height + 1e-3) << o.name;
        }
    }
}

TEST(Hall, TexturesLoaded) {
    const Scene& scene = full_hall();
    ASSERT_EQ(scene.textures.size(), 4u);
    for (const Texture& t : scene.textures) {
        EXPECT_FALSE(t.image.empty()) << t.path;
        EXPECT_EQ(t.image.rgba.size(),
                  static_cast<std::size_t>(t.image.width) * t.image.height * 4);
    }
    const Material& stone = scene.materials.at(0);
    EXPECT_EQ(stone.name, "stone");
    EXPECT_TRUE(stone.diffuse.is_texture());
    EXPECT_TRUE(stone.normal.is_texture());
    EXPECT_TRUE(stone.height.is_texture());
    EXPECT_TRUE(stone.gloss.is_texture());
    const Material& gold = scene.materials.at(1);
    EXPECT_EQ(gold.name, "gold");
    EXPECT_EQ(gold.diffuse.kind, Slot::Kind::Constant);
    EXPECT_EQ(gold.diffuse.constant, glm::vec3(0.3f, 0.25f, 0.05f));
    EXPECT_EQ(gold.gloss.constant, glm::vec3(1.0f, 0.8f, 0.2f));
    EXPECT_EQ(gold.specular_power, 32.0f);
}

TEST(Hall, MissingTexturesAreReported) {
    Diagnostics diag;
    HallOptions o = options(3, 1, 200);
    o.content_dir = "/nonexistent/content";
    Scene scene = make_hall(o, diag);
    EXPECT_EQ(diag.size(), 4u) << diag.to_string();
    EXPECT_TRUE(diag.contains("stone_diffuse.png")) << diag.to_string();
    EXPECT_EQ(scene.textures.size(), 4u);
    EXPECT_EQ(scene.objects.size(), 3u + 6u); // the geometry is still built
}

TEST(Hall, Deterministic) {
    Diagnostics d1, d2;
    Scene a = make_hall(options(200, 64, 100000), d1);
    Scene b = make_hall(options(200, 64, 100000), d2);
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (std::size_t k = 0; k < a.meshes.size(); ++k) {
        const Mesh& ma = a.meshes[k];
        const Mesh& mb = b.meshes[k];
        ASSERT_EQ(ma.vertices.size(), mb.vertices.size());
        for (std::size_t i = 0; i < ma.vertices.size(); ++i) {
            const Vertex& va = ma.vertices[i];
            const Vertex& vb = mb.vertices[i];
            ASSERT_TRUE(va.position == vb.position && va.normal == vb.normal && va.uv == vb.uv &&
                        va.tangent == vb.tangent)
                << a.mesh_paths[k] << " vertex " << i;
        }
        EXPECT_EQ(ma.indices, mb.indices);
    }
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (std::size_t i = 0; i < a.objects.size(); ++i) {
        EXPECT_EQ(a.objects[i].name, b.objects[i].name);
        EXPECT_EQ(a.objects[i].position, b.objects[i].position);
        EXPECT_EQ(a.objects[i].rotation_deg, b.objects[i].rotation_deg);
        EXPECT_EQ(a.objects[i].scale, b.objects[i].scale);
        EXPECT_EQ(a.objects[i].material, b.objects[i].material);
    }
    ASSERT_EQ(a.lights.size(), b.lights.size());
    for (std::size_t i = 0; i < a.lights.size(); ++i) {
        EXPECT_EQ(a.lights[i].color, b.lights[i].color);
        EXPECT_EQ(a.lights[i].radius, b.lights[i].radius);
        EXPECT_EQ(a.lights[i].motion.orbit->center, b.lights[i].motion.orbit->center);
        EXPECT_EQ(a.lights[i].motion.orbit->phase_deg, b.lights[i].motion.orbit->phase_deg);
    }
}

TEST(Hall, SmallOptions) {
    Diagnostics diag;
    Scene scene = make_hall(options(10, 4, 1000), diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    EXPECT_EQ(scene.objects.size(), 10u + 6u);
    EXPECT_EQ(scene.lights.size(), 4u);
    EXPECT_EQ(scene.file, "<generated hall K=10, L=4>");
    EXPECT_NEAR(static_cast<double>(mesh_named(scene, "relief").triangle_count()), 1000.0, 20.0);
    expect_valid_references(scene);
    expect_unit_frames(scene);
    expect_winding(scene);
    expect_lights_inside(scene);
}

TEST(Hall, ReliefTriangleCountTracksTheRequest) {
    for (int n : {1250, 2000, 5000, 12345, 99999, 250000}) {
        Diagnostics diag;
        Scene scene = make_hall(options(0, 0, n), diag);
        EXPECT_TRUE(diag.empty()) << diag.to_string();
        EXPECT_NEAR(static_cast<double>(mesh_named(scene, "relief").triangle_count()), n, 0.02 * n)
            << n;
    }
}

TEST(Hall, NoReliefNoObjectsNoLights) {
    Diagnostics diag;
    Scene scene = make_hall(options(0, 0, 0), diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    HallOptions o = options(0, 0, 0);
    EXPECT_EQ(hall_fixed_object_count(o), 5);
    EXPECT_EQ(scene.objects.size(), 5u);
    EXPECT_EQ(scene.meshes.size(), 2u); // floor and wall: unused meshes are not built
    EXPECT_TRUE(scene.lights.empty());
    expect_valid_references(scene);
    // Lights with no relief and no objects still stay inside.
    Scene lit = make_hall(options(0, 16, 0), diag);
    EXPECT_EQ(lit.lights.size(), 16u);
    expect_lights_inside(lit);
}

TEST(Hall, OutOfRangeOptionsAreReportedAndClamped) {
    Diagnostics diag;
    Scene scene = make_hall(options(1200, 300, -5), diag);
    EXPECT_EQ(diag.size(), 3u) << diag.to_string();
    EXPECT_TRUE(diag.contains("objects must be 0 to 1000, got 1200")) << diag.to_string();
    EXPECT_EQ(scene.objects.size(), 1000u + 5u);
    EXPECT_EQ(scene.lights.size(), 256u);
}
