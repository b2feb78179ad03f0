// Closed-form animation: every value is a pure function of scene time (double
// seconds). Nothing integrates, so any frame time gives the same state.
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <optional>
#include <vector>

namespace lanterne {

// Circular motion around `center`, turning positively (right-handed) about `axis`.
// At angle 0 the point lies along the reference direction: +X projected onto the
// orbit plane, or +Z when the axis is within ~25 degrees of X.
struct Orbit {
    glm::dvec3 center{0.0};
    glm::dvec3 axis{0.0, 1.0, 0.0}; // need not be normalized; never zero (validated)
    double radius = 1.0;
    double period_s = 10.0; // > 0
    double phase_deg = 0.0;
};

enum class Interpolation { Step, Linear, CatmullRom };

struct PathKey {
    double time = 0.0;
    glm::dvec3 value{0.0};
};

// Keys sorted by strictly increasing time (validated). Before the first key the
// first value holds, after the last the last value, unless `loop`: then time
// wraps over [first.time, last.time) so the path repeats with that period.
struct Path {
    std::vector<PathKey> keys;
    Interpolation interpolation = Interpolation::Linear;
    bool loop = false;
};

// Multiplies intensity by 1 + amplitude * sin(2*pi*t/period + phase), never below 0.
struct Pulse {
    double amplitude = 0.0;
    double period_s = 1.0; // > 0
    double phase_deg = 0.0;
};

// What moves a point (a light, a camera): at most one of orbit and path.
struct Motion {
    std::optional<Orbit> orbit;
    std::optional<Path> path;
};

// `unit` = v / |v|, computed without squaring v's components, so that any non-zero
// finite vector has a direction (|v|^2 underflows to 0 for [1e-200, 0, 0] and
// overflows for [1e200, 0, 0]). False, and `unit` unchanged, when v is zero or not
// finite.
bool normalize_direction(const glm::dvec3& v, glm::dvec3& unit);

// The frame of an orbit about `axis` (see Orbit): `a` the unit axis, `u` the direction
// at angle 0, v = a x u. False when the axis has no direction (zero or not finite);
// the frame is then the one of +Y, which the parser never lets through.
bool orbit_basis(const glm::dvec3& axis, glm::dvec3& a, glm::dvec3& u, glm::dvec3& v);

glm::dvec3 orbit_position(const Orbit& orbit, double time);
glm::dvec3 path_value(const Path& path, double time);
// Segment `i` (from keys[i] to keys[i + 1], i + 1 < keys.size()) of the path at
// s in [0, 1] of it; path_value is this at the segment and fraction its time falls in.
glm::dvec3 path_segment_value(const Path& path, std::size_t i, double s);
double pulse_factor(const Pulse& pulse, double time);
// `rest` when nothing moves it, else the orbit or path position.
glm::dvec3 motion_position(const Motion& motion, const glm::dvec3& rest, double time);

// Light falloff of a spherical point light: clamp(1 - (d/r)^2, 0, 1). Zero at and
// beyond the radius; the 3D attenuation texture stores exactly this.
double attenuation(double distance, double radius);

} // namespace lanterne
