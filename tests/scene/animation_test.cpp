#include "scene/animation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace lanterne;

namespace {

constexpr double kEps = 1e-9;

void expect_near(const glm::dvec3& actual, const glm::dvec3& expected, double eps = kEps) {
    EXPECT_NEAR(actual.x, expected.x, eps);
    EXPECT_NEAR(actual.y, expected.y, eps);
    EXPECT_NEAR(actual.z, expected.z, eps);
}

bool finite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Path make_path(Interpolation interpolation, bool loop = false) {
    Path p;
    p.interpolation = interpolation;
    p.loop = loop;
    p.keys = {{0.0, {0, 0, 0}}, {1.0, {1, 0, 0}}, {3.0, {1, 2, 0}}, {4.0, {0, 2, 4}}};
    return p;
}

} // namespace

TEST(AnimationOrbit, StartsAlongXAtTimeZero) {
    Orbit o;
    o.center = {1, 2, 3};
    o.radius = 2.0;
    expect_near(orbit_position(o, 0.0), {3, 2, 3});
}

TEST(AnimationOrbit, QuarterPeriodIsRightHandedAboutAxis) {
    Orbit o; // axis +Y: X turns towards -Z (right-handed about Y)
    o.period_s = 8.0;
    expect_near(orbit_position(o, 2.0), {0, 0, -1});
    expect_near(orbit_position(o, 4.0), {-1, 0, 0});
    expect_near(orbit_position(o, 8.0), {1, 0, 0});

    o.axis = {0, 0, 5}; // about +Z (not normalized): X turns towards +Y
    expect_near(orbit_position(o, 2.0), {0, 1, 0});
}

TEST(AnimationOrbit, AxisNearXUsesZReference) {
    Orbit o;
    o.axis = {1, 0, 0};
    o.period_s = 4.0;
    expect_near(orbit_position(o, 0.0), {0, 0, 1});
    // Right-handed about +X: Z turns towards -Y.
    expect_near(orbit_position(o, 1.0), {0, -1, 0});
}

TEST(AnimationOrbit, TiltedAxisStaysOnCircle) {
    Orbit o;
    o.axis = {0.3, 1.0, -0.2};
    o.radius = 3.0;
    o.center = {1, 1, 1};
    glm::dvec3 a = glm::normalize(o.axis);
    glm::dvec3 p0 = orbit_position(o, 0.0) - o.center;
    EXPECT_GT(p0.x, 0.0); // the projection of +X
    for (double t = 0; t < 10; t += 0.37) {
        glm::dvec3 d = orbit_position(o, t) - o.center;
        EXPECT_NEAR(glm::length(d), 3.0, 1e-9);
        EXPECT_NEAR(glm::dot(d, a), 0.0, 1e-9);
    }
    // Positive turn about the axis: cross(p(0), p(small t)) points along the axis.
    glm::dvec3 p1 = orbit_position(o, 0.1) - o.center;
    EXPECT_GT(glm::dot(glm::cross(p0, p1), a), 0.0);
}

TEST(AnimationOrbit, PhaseShiftsTheAngle) {
    Orbit o;
    o.phase_deg = 90.0;
    expect_near(orbit_position(o, 0.0), {0, 0, -1});
}

TEST(AnimationOrbit, HugeTimeIsAccurate) {
    Orbit o;
    o.period_s = 10.0;
    // 1e9 is a whole number of periods: back at the start.
    expect_near(orbit_position(o, 1e9), {1, 0, 0}, 1e-9);
    expect_near(orbit_position(o, 1e9 + 2.5), {0, 0, -1}, 1e-6);
    o.period_s = 7.0; // 1e9 = 142857142 * 7 + 6
    glm::dvec3 expected = orbit_position(o, 6.0);
    expect_near(orbit_position(o, 1e9), expected, 1e-6);
    EXPECT_TRUE(finite(orbit_position(o, 1e300)));
}

TEST(AnimationOrbit, NegativeTimeRunsBackwards) {
    Orbit o;
    o.period_s = 8.0;
    expect_near(orbit_position(o, -2.0), {0, 0, 1});
}

TEST(AnimationOrbit, DirectionOfAnyNonZeroScale) {
    // |v|^2 underflows to 0 for these, or overflows: the direction must not.
    for (const glm::dvec3& v : {glm::dvec3(1e-200, 0, 0), glm::dvec3(5e-324, 0, 0),
                                glm::dvec3(1e200, 0, 0), glm::dvec3(1.7e308, 0, 0)}) {
        glm::dvec3 unit(7.0);
        ASSERT_TRUE(normalize_direction(v, unit)) << v.x;
        EXPECT_EQ(unit, glm::dvec3(1, 0, 0)) << v.x;
    }
    glm::dvec3 unit;
    ASSERT_TRUE(normalize_direction({3e-200, -4e-200, 0}, unit));
    expect_near(unit, {0.6, -0.8, 0}, 1e-15);
    ASSERT_TRUE(normalize_direction({1e300, 1e300, 1e300}, unit));
    expect_near(unit, glm::dvec3(1.0 / std::sqrt(3.0)), 1e-15);

    // No direction: unchanged and false.
    const double inf = std::numeric_limits<double>::infinity();
    for (const glm::dvec3& v : {glm::dvec3(0.0), glm::dvec3(-0.0, 0.0, -0.0), glm::dvec3(inf, 0, 0),
                                glm::dvec3(std::nan(""), 1, 0)}) {
        glm::dvec3 kept(7.0);
        EXPECT_FALSE(normalize_direction(v, kept));
        EXPECT_EQ(kept, glm::dvec3(7.0));
    }
}

TEST(AnimationOrbit, BasisIsScaleInvariant) {
    glm::dvec3 a1, u1, v1;
    ASSERT_TRUE(orbit_basis({1, 0, 0}, a1, u1, v1));
    EXPECT_EQ(a1, glm::dvec3(1, 0, 0));
    EXPECT_EQ(u1, glm::dvec3(0, 0, 1)); // +Z reference near X
    EXPECT_EQ(v1, glm::dvec3(0, -1, 0));
    for (double scale : {1e-200, 5e-324, 1e-310, 1e200}) {
        glm::dvec3 a, u, v;
        ASSERT_TRUE(orbit_basis({scale, 0, 0}, a, u, v)) << scale;
        EXPECT_EQ(a, a1) << scale;
        EXPECT_EQ(u, u1) << scale;
        EXPECT_EQ(v, v1) << scale;
    }
    // A zero axis has no frame: false, and the frame of +Y.
    glm::dvec3 a, u, v;
    EXPECT_FALSE(orbit_basis({0, 0, 0}, a, u, v));
    EXPECT_EQ(a, glm::dvec3(0, 1, 0));
    EXPECT_EQ(u, glm::dvec3(1, 0, 0));
    EXPECT_EQ(v, glm::dvec3(0, 0, -1));
}

TEST(AnimationOrbit, TinyAxisMovesLikeAUnitAxis) {
    Orbit unit, tiny, tilted_unit, tilted_tiny;
    unit.axis = {1, 0, 0};
    tiny.axis = {1e-200, 0, 0};
    tilted_unit.axis = {0.3, 1, -0.2};
    tilted_tiny.axis = {0.3e-250, 1e-250, -0.2e-250};
    for (Orbit* o : {&unit, &tiny, &tilted_unit, &tilted_tiny}) {
        o->center = {1, 2, 3};
        o->radius = 2.5;
        o->period_s = 6.0;
        o->phase_deg = 20.0;
    }
    for (double t : {0.0, 0.4, 1.5, 3.0, 5.99, -2.0, 1e6}) {
        EXPECT_EQ(orbit_position(tiny, t), orbit_position(unit, t)) << t;
        EXPECT_EQ(orbit_position(tiny, t).x, 1.0) << "about X, in the plane x = 1: " << t;
        expect_near(orbit_position(tilted_tiny, t), orbit_position(tilted_unit, t), 1e-12);
    }
}

TEST(AnimationPath, EmptyAndSingleKey) {
    Path p;
    expect_near(path_value(p, 1.0), {0, 0, 0});
    p.keys = {{2.0, {1, 2, 3}}};
    for (Interpolation i :
         {Interpolation::Step, Interpolation::Linear, Interpolation::CatmullRom}) {
        p.interpolation = i;
        for (bool loop : {false, true}) {
            p.loop = loop;
            expect_near(path_value(p, -5.0), {1, 2, 3});
            expect_near(path_value(p, 2.0), {1, 2, 3});
            expect_near(path_value(p, 9.0), {1, 2, 3});
        }
    }
}

TEST(AnimationPath, ClampsOutsideKeys) {
    for (Interpolation i :
         {Interpolation::Step, Interpolation::Linear, Interpolation::CatmullRom}) {
        Path p = make_path(i);
        expect_near(path_value(p, -1.0), {0, 0, 0});
        expect_near(path_value(p, 10.0), {0, 2, 4});
    }
}

TEST(AnimationPath, ExactAtKeys) {
    for (Interpolation i :
         {Interpolation::Step, Interpolation::Linear, Interpolation::CatmullRom}) {
        Path p = make_path(i);
        for (const PathKey& k : p.keys) {
            glm::dvec3 v = path_value(p, k.time);
            EXPECT_EQ(v.x, k.value.x);
            EXPECT_EQ(v.y, k.value.y);
            EXPECT_EQ(v.z, k.value.z);
        }
    }
}

TEST(AnimationPath, LinearBetweenKeys) {
    Path p = make_path(Interpolation::Linear);
    expect_near(path_value(p, 0.25), {0.25, 0, 0});
    expect_near(path_value(p, 2.0), {1, 1, 0});
    expect_near(path_value(p, 3.5), {0.5, 2, 2});
}

TEST(AnimationPath, StepHoldsLastKeyAtOrBefore) {
    Path p = make_path(Interpolation::Step);
    expect_near(path_value(p, 0.999), {0, 0, 0});
    expect_near(path_value(p, 1.0), {1, 0, 0});
    expect_near(path_value(p, 2.9), {1, 0, 0});
    expect_near(path_value(p, 3.99), {1, 2, 0});
}

TEST(AnimationPath, CatmullRomMatchesHermiteWithTimeAwareTangents) {
    Path p = make_path(Interpolation::CatmullRom);
    // Segment [1, 3]: m1 = (p2 - p0) / (3 - 0), m2 = (p3 - p1) / (4 - 1).
    glm::dvec3 p1{1, 0, 0}, p2{1, 2, 0};
    glm::dvec3 m1 = (glm::dvec3{1, 2, 0} - glm::dvec3{0, 0, 0}) / 3.0;
    glm::dvec3 m2 = (glm::dvec3{0, 2, 4} - glm::dvec3{1, 0, 0}) / 3.0;
    double h = 2.0, s = 0.5;
    glm::dvec3 expected = (2 * s * s * s - 3 * s * s + 1) * p1 +
                          (s * s * s - 2 * s * s + s) * h * m1 + (-2 * s * s * s + 3 * s * s) * p2 +
                          (s * s * s - s * s) * h * m2;
    expect_near(path_value(p, 2.0), expected);

    // First segment uses the one-sided end tangent (p1 - p0) / (t1 - t0).
    glm::dvec3 m0{1, 0, 0};
    h = 1.0;
    s = 0.5;
    expected = (2 * s * s * s - 3 * s * s + 1) * glm::dvec3{0, 0, 0} +
               (s * s * s - 2 * s * s + s) * h * m0 + (-2 * s * s * s + 3 * s * s) * p1 +
               (s * s * s - s * s) * h * m1;
    expect_near(path_value(p, 0.5), expected);
}

TEST(AnimationPath, CatmullRomOnCollinearEvenKeysIsLinear) {
    Path p;
    p.interpolation = Interpolation::CatmullRom;
    for (int i = 0; i < 5; ++i)
        p.keys.push_back({double(i), {2.0 * i, 0, 0}});
    for (double t = 0; t <= 4; t += 0.125)
        expect_near(path_value(p, t), {2 * t, 0, 0}, 1e-12);
}

TEST(AnimationPath, LoopWrapsIncludingNegativeTime) {
    Path p;
    p.loop = true;
    p.keys = {{1.0, {0, 0, 0}}, {2.0, {1, 0, 0}}, {3.0, {0, 0, 0}}}; // period 2
    expect_near(path_value(p, 1.5), {0.5, 0, 0});
    expect_near(path_value(p, 3.5), {0.5, 0, 0});
    expect_near(path_value(p, 2.5 + 200.0), {0.5, 0, 0});
    expect_near(path_value(p, -0.5), {0.5, 0, 0}); // -0.5 = 1.5 - 2
    expect_near(path_value(p, 0.0), {1, 0, 0});    // 0 = 2 - 2
    expect_near(path_value(p, -10.0), {1, 0, 0});  // -10 = 2 - 6 * 2
    expect_near(path_value(p, 3.0), {0, 0, 0});
    EXPECT_TRUE(finite(path_value(p, 1e12)));

    p.interpolation = Interpolation::Step;
    expect_near(path_value(p, -0.5), {0, 0, 0});
    expect_near(path_value(p, 0.1), {1, 0, 0}); // 0.1 = 2.1 - 2
}

TEST(AnimationPath, LoopingCatmullRomIsC1AcrossTheWrap) {
    Path p;
    p.loop = true;
    p.interpolation = Interpolation::CatmullRom;
    p.keys = {
        {0.0, {1, 0, 0}}, {1.0, {0, 1, 0}}, {3.0, {-1, 0, 0}}, {4.0, {0, -1, 0}}, {5.0, {1, 0, 0}}};
    for (const PathKey& k : p.keys)
        expect_near(path_value(p, k.time), k.value, 1e-12);
    // Position and velocity match on both sides of t = 5 (== t = 0).
    const double d = 1e-5;
    glm::dvec3 before = path_value(p, 5.0 - d), after = path_value(p, 5.0 + d);
    glm::dvec3 at = path_value(p, 5.0);
    expect_near(before, at, 1e-4);
    expect_near(after, at, 1e-4);
    glm::dvec3 v_before = (at - path_value(p, 5.0 - 2 * d)) / (2 * d);
    glm::dvec3 v_after = (path_value(p, 5.0 + 2 * d) - at) / (2 * d);
    expect_near(v_before, v_after, 1e-3);
    // And the wrap tangent is (p1 - p[n-2]) / (t1 + period - t[n-2]) = ((0,1,0)-(0,-1,0))/2.
    expect_near(v_after, {0, 1, 0}, 1e-3);
}

TEST(AnimationPath, NeverNaN) {
    Path p = make_path(Interpolation::CatmullRom, true);
    EXPECT_TRUE(finite(path_value(p, std::nan(""))));
    EXPECT_TRUE(finite(path_value(p, INFINITY)));
    EXPECT_TRUE(finite(path_value(p, -INFINITY)));
    p.loop = false;
    EXPECT_TRUE(finite(path_value(p, std::nan(""))));
    // Duplicate times (invalid, but must not crash or give NaN).
    p.keys = {{1.0, {0, 0, 0}}, {1.0, {1, 1, 1}}, {1.0, {2, 2, 2}}};
    for (double t : {0.0, 1.0, 2.0})
        EXPECT_TRUE(finite(path_value(p, t)));
}

TEST(AnimationPath, SegmentValueIsPathValueWithinTheSegment) {
    for (Interpolation interpolation :
         {Interpolation::Step, Interpolation::Linear, Interpolation::CatmullRom}) {
        for (bool loop : {false, true}) {
            Path p = make_path(interpolation, loop);
            for (std::size_t i = 0; i + 1 < p.keys.size(); ++i) {
                const double t0 = p.keys[i].time, h = p.keys[i + 1].time - t0;
                for (double s : {0.0, 0.125, 0.5, 0.9}) {
                    SCOPED_TRACE(testing::Message() << static_cast<int>(interpolation) << " loop "
                                                    << loop << " segment " << i << " s " << s);
                    expect_near(path_segment_value(p, i, s), path_value(p, t0 + s * h), 1e-12);
                }
                // The segment's end is the next key.
                if (interpolation != Interpolation::Step)
                    expect_near(path_segment_value(p, i, 1.0), p.keys[i + 1].value, 1e-12);
            }
        }
    }
    // Out of range: clamped, never NaN.
    Path p = make_path(Interpolation::CatmullRom);
    expect_near(path_segment_value(p, 0, -1.0), p.keys[0].value);
    expect_near(path_segment_value(p, 0, 2.0), p.keys[1].value);
    EXPECT_TRUE(finite(path_segment_value(p, 0, std::nan(""))));
    expect_near(path_segment_value(p, 9, 0.5), p.keys.back().value);
}

TEST(AnimationPulse, Values) {
    Pulse p;
    p.amplitude = 0.5;
    p.period_s = 2.0;
    EXPECT_NEAR(pulse_factor(p, 0.0), 1.0, kEps);
    EXPECT_NEAR(pulse_factor(p, 0.5), 1.5, kEps);
    EXPECT_NEAR(pulse_factor(p, 1.5), 0.5, kEps);
    EXPECT_NEAR(pulse_factor(p, 1e9 + 0.5), 1.5, 1e-6);
    p.phase_deg = 90.0;
    EXPECT_NEAR(pulse_factor(p, 0.0), 1.5, kEps);
    p.amplitude = 3.0; // never below zero
    EXPECT_EQ(pulse_factor(p, 1.0), 0.0);
    Pulse none;
    EXPECT_EQ(pulse_factor(none, 123.4), 1.0);
}

TEST(AnimationMotion, PicksOrbitThenPathThenRest) {
    glm::dvec3 rest{5, 6, 7};
    Motion m;
    expect_near(motion_position(m, rest, 3.0), rest);
    m.path = make_path(Interpolation::Linear);
    expect_near(motion_position(m, rest, 2.0), {1, 1, 0});
    m.orbit = Orbit{};
    expect_near(motion_position(m, rest, 0.0), {1, 0, 0});
}

TEST(AnimationAttenuation, Falloff) {
    EXPECT_DOUBLE_EQ(attenuation(0.0, 4.0), 1.0);
    EXPECT_DOUBLE_EQ(attenuation(2.0, 4.0), 0.75);
    EXPECT_DOUBLE_EQ(attenuation(4.0, 4.0), 0.0);
    EXPECT_DOUBLE_EQ(attenuation(8.0, 4.0), 0.0);
    EXPECT_DOUBLE_EQ(attenuation(INFINITY, 4.0), 0.0);
    EXPECT_DOUBLE_EQ(attenuation(1.0, 0.0), 0.0);
    EXPECT_DOUBLE_EQ(attenuation(1.0, -1.0), 0.0);
    EXPECT_DOUBLE_EQ(attenuation(std::nan(""), 4.0), 0.0);
    EXPECT_DOUBLE_EQ(attenuation(1.0, std::nan("")), 0.0);
}
