#include "scene/animation.h"

#include <algorithm>
#include <cmath>

namespace lanterne {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

double radians(double degrees) {
    return degrees * (kPi / 180.0);
}

// Fraction of a period in [0, 1), exact for huge `t` (fmod is exact in double), so a
// light after a billion seconds is where it should be and never NaN. Non-finite time
// or period gives 0 (the state at t = 0).
double period_fraction(double t, double period) {
    if (!std::isfinite(t) || !std::isfinite(period) || period <= 0.0)
        return 0.0;
    double r = std::fmod(t, period);
    if (r < 0.0)
        r += period;
    double f = r / period;
    return f >= 1.0 ? 0.0 : f;
}

} // namespace

bool normalize_direction(const glm::dvec3& v, glm::dvec3& unit) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        return false;
    // Dividing by the largest component first brings it to 1, so the length squared
    // lies in [1, 3] whatever the scale of v.
    const double largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(largest > 0.0))
        return false;
    unit = glm::normalize(v / largest);
    return true;
}

bool orbit_basis(const glm::dvec3& axis, glm::dvec3& a, glm::dvec3& u, glm::dvec3& v) {
    const bool ok = normalize_direction(axis, a);
    if (!ok)
        a = glm::dvec3(0.0, 1.0, 0.0);
    // Reference direction for angle 0: +X projected onto the orbit plane, or +Z when
    // the axis is within ~25 degrees of X (|cos| > 0.9), where +X would project short.
    const glm::dvec3 ref =
        std::abs(a.x) > 0.9 ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(1.0, 0.0, 0.0);
    u = glm::normalize(ref - a * glm::dot(ref, a));
    v = glm::cross(a, u); // right-handed: u -> v turns positively about a
    return ok;
}

glm::dvec3 orbit_position(const Orbit& orbit, double time) {
    glm::dvec3 a, u, v;
    orbit_basis(orbit.axis, a, u, v);
    double theta = kTwoPi * period_fraction(time, orbit.period_s) + radians(orbit.phase_deg);
    return orbit.center + orbit.radius * (std::cos(theta) * u + std::sin(theta) * v);
}

namespace {

// Catmull-Rom tangent at key k (time-aware); for loops the neighbours wrap cyclically
// with the last key coinciding with the first (index -1 -> n-2, index n -> 1).
glm::dvec3 catmull_tangent(const std::vector<PathKey>& keys, std::size_t k, bool loop) {
    const std::size_t n = keys.size();
    glm::dvec3 p_prev, p_next;
    double t_prev, t_next;
    if (loop && n >= 3) {
        const double period = keys[n - 1].time - keys[0].time;
        if (k == 0) {
            p_prev = keys[n - 2].value;
            t_prev = keys[n - 2].time - period;
        } else {
            p_prev = keys[k - 1].value;
            t_prev = keys[k - 1].time;
        }
        if (k == n - 1) {
            p_next = keys[1].value;
            t_next = keys[1].time + period;
        } else {
            p_next = keys[k + 1].value;
            t_next = keys[k + 1].time;
        }
    } else {
        // One-sided differences at the ends.
        std::size_t lo = k == 0 ? 0 : k - 1;
        std::size_t hi = k + 1 >= n ? n - 1 : k + 1;
        p_prev = keys[lo].value;
        t_prev = keys[lo].time;
        p_next = keys[hi].value;
        t_next = keys[hi].time;
    }
    double dt = t_next - t_prev;
    if (!(dt > 0.0))
        return glm::dvec3(0.0); // keys not increasing (invalid input): no NaN
    return (p_next - p_prev) / dt;
}

} // namespace

glm::dvec3 path_value(const Path& path, double time) {
    const std::vector<PathKey>& keys = path.keys;
    const std::size_t n = keys.size();
    if (n == 0)
        return glm::dvec3(0.0);
    if (n == 1)
        return keys[0].value;

    const double first = keys.front().time;
    const double last = keys.back().time;
    double t = time;
    if (std::isnan(t))
        return keys.front().value;

    if (path.loop && last > first) {
        if (!std::isfinite(t))
            return keys.front().value;
        const double period = last - first;
        double r = std::fmod(t - first, period);
        if (r < 0.0)
            r += period;
        if (r >= period)
            r = 0.0;
        t = first + r;
    }
    if (t <= first)
        return keys.front().value;
    if (t >= last)
        return keys.back().value;

    // Segment i: keys[i].time <= t < keys[i+1].time.
    auto it = std::upper_bound(keys.begin(), keys.end(), t,
                               [](double value, const PathKey& key) { return value < key.time; });
    std::size_t i = static_cast<std::size_t>(it - keys.begin());
    i = std::clamp<std::size_t>(i == 0 ? 0 : i - 1, 0, n - 2);

    const double h = keys[i + 1].time - keys[i].time;
    if (!(h > 0.0))
        return keys[i].value;
    return path_segment_value(path, i, (t - keys[i].time) / h);
}

glm::dvec3 path_segment_value(const Path& path, std::size_t i, double s) {
    const std::vector<PathKey>& keys = path.keys;
    if (keys.empty())
        return glm::dvec3(0.0);
    if (i + 1 >= keys.size())
        return keys.back().value;
    const PathKey& k0 = keys[i];
    const PathKey& k1 = keys[i + 1];
    if (path.interpolation == Interpolation::Step)
        return k0.value;

    const double h = k1.time - k0.time;
    if (!(h > 0.0) || std::isnan(s))
        return k0.value;
    s = std::clamp(s, 0.0, 1.0);

    if (path.interpolation == Interpolation::Linear)
        return k0.value + (k1.value - k0.value) * s;

    // Cubic Hermite with Catmull-Rom tangents.
    const glm::dvec3 m0 = catmull_tangent(keys, i, path.loop);
    const glm::dvec3 m1 = catmull_tangent(keys, i + 1, path.loop);
    const double s2 = s * s;
    const double s3 = s2 * s;
    const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    const double h10 = s3 - 2.0 * s2 + s;
    const double h01 = -2.0 * s3 + 3.0 * s2;
    const double h11 = s3 - s2;
    return h00 * k0.value + h10 * h * m0 + h01 * k1.value + h11 * h * m1;
}

double pulse_factor(const Pulse& pulse, double time) {
    double angle = kTwoPi * period_fraction(time, pulse.period_s) + radians(pulse.phase_deg);
    double f = 1.0 + pulse.amplitude * std::sin(angle);
    return std::isfinite(f) ? std::max(0.0, f) : 1.0;
}

glm::dvec3 motion_position(const Motion& motion, const glm::dvec3& rest, double time) {
    if (motion.orbit)
        return orbit_position(*motion.orbit, time);
    if (motion.path)
        return path_value(*motion.path, time);
    return rest;
}

double attenuation(double distance, double radius) {
    if (std::isnan(distance) || !(radius > 0.0))
        return 0.0;
    double x = distance / radius;
    double a = 1.0 - x * x;
    if (std::isnan(a))
        return 0.0;
    return std::clamp(a, 0.0, 1.0);
}

} // namespace lanterne
