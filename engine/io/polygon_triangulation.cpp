// Ear clipping for OBJ polygons (see polygon_triangulation.h). The clipper before this
// one walked the whole ring for every ear test, so an 80,000-corner polygon took 21 s
// (issue 20). Now the test looks only into the grid cells the ear covers, and skips
// even that where the ring has no reflex corner. Which ears are cut is still the old
// clipper's on every convex polygon and every polygon of up to kOrderedCorners corners
// (their triangles are as before); on a larger concave one the clipper goes on after
// a cut past the ear's far neighbor, as earcut does, instead of back to its near one:
// going back fans out from one corner into long triangles whose grid boxes cover
// most of the polygon, and the work turns quadratic again.
#include "io/polygon_triangulation.h"

#include <algorithm>
#include <cmath>

namespace lanterne {

namespace {

std::vector<Triangle3> fan_of(const std::vector<std::size_t>& ring,
                              std::vector<Triangle3> out = {}) {
    for (std::size_t k = 1; k + 1 < ring.size(); ++k)
        out.push_back({ring[0], ring[k], ring[k + 1]});
    return out;
}

// A polygon projected onto the plane of its Newell normal, running counter-clockwise
// there; `planar` false when it has no normal (every point on a line, or overflow).
struct PlanarPolygon {
    bool planar = false;
    std::vector<glm::dvec2> q;
    double flat = 0.0; // twice a triangle's area below which it counts as collinear

    explicit PlanarPolygon(const std::vector<glm::dvec3>& points) {
        const std::size_t n = points.size();
        glm::dvec3 center(0.0);
        for (const glm::dvec3& p : points)
            center += p / double(n);
        glm::dvec3 normal(0.0);
        for (std::size_t i = 0; i < n; ++i)
            normal += glm::cross(points[i] - center, points[(i + 1) % n] - center);
        const double length = glm::length(normal);
        if (!(length > 0.0) || !std::isfinite(length))
            return;
        planar = true;
        // u, v, w right-handed with w the normal: the polygon runs counter-clockwise in (u, v).
        const glm::dvec3 w = normal / length;
        const glm::dvec3 u = glm::normalize(
            glm::cross(std::abs(w.x) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0), w));
        const glm::dvec3 v = glm::cross(w, u);
        q.resize(n);
        double extent = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            const glm::dvec3 d = points[i] - center;
            q[i] = {glm::dot(d, u), glm::dot(d, v)};
            extent = std::max({extent, std::abs(q[i].x), std::abs(q[i].y)});
        }
        flat = 1e-12 * extent * extent;
    }

    // Twice the signed area of (a, b, c).
    double turn(std::size_t a, std::size_t b, std::size_t c) const {
        const glm::dvec2 ab = q[b] - q[a], ac = q[c] - q[a];
        return ab.x * ac.y - ab.y * ac.x;
    }
};

// A convex quad split along its shorter diagonal (as tinyobj did, so existing models
// triangulate as before); false when the quad is not convex.
bool split_convex_quad(const std::vector<glm::dvec3>& points, const PlanarPolygon& plane,
                       std::vector<Triangle3>& out) {
    for (std::size_t i = 0; i < 4; ++i)
        if (!(plane.turn(i, (i + 1) % 4, (i + 2) % 4) > plane.flat))
            return false;
    const double d02 = glm::length(points[2] - points[0]);
    const double d13 = glm::length(points[3] - points[1]);
    if (d02 < d13)
        out = {{0, 1, 2}, {0, 2, 3}};
    else
        out = {{0, 1, 3}, {1, 2, 3}};
    return true;
}

// The corners that can spoil an ear (reflex or flat ones: a convex corner never lies
// inside an ear of a simple polygon unless a reflex one does too), filed by position
// in a uniform grid of about one cell per corner over the polygon's bounds. A corner
// is filed once and keeps its cell (positions do not move); whether it still counts
// is the clipper's flag, read at each look.
class ReflexGrid {
  public:
    explicit ReflexGrid(const std::vector<glm::dvec2>& q) {
        lo_ = hi_ = q[0];
        for (const glm::dvec2& p : q) {
            lo_ = glm::min(lo_, p);
            hi_ = glm::max(hi_, p);
        }
        side_ = std::size_t(std::clamp(std::ceil(std::sqrt(double(q.size()))), 1.0, 2048.0));
        const glm::dvec2 size = hi_ - lo_;
        scale_ = {size.x > 0.0 ? double(side_) / size.x : 0.0,
                  size.y > 0.0 ? double(side_) / size.y : 0.0};
        cells_.resize(side_ * side_);
    }

    void file(std::size_t corner, const glm::dvec2& p) {
        cells_[row_of(p.y) * side_ + column_of(p.x)].push_back(corner);
    }

    // Calls `visit` with every corner filed in a cell that meets the box [lo, hi],
    // until it returns true; true when it did. `work` counts cells and corners seen.
    template <class Visit>
    bool any_in(const glm::dvec2& lo, const glm::dvec2& hi, std::size_t& work,
                const Visit& visit) const {
        const std::size_t x0 = column_of(lo.x), x1 = column_of(hi.x);
        const std::size_t y0 = row_of(lo.y), y1 = row_of(hi.y);
        for (std::size_t y = y0; y <= y1; ++y)
            for (std::size_t x = x0; x <= x1; ++x) {
                ++work;
                for (std::size_t corner : cells_[y * side_ + x]) {
                    ++work;
                    if (visit(corner))
                        return true;
                }
            }
        return false;
    }

  private:
    std::size_t cell(double at, double lo, double scale) const {
        const double c = (at - lo) * scale; // NaN-free: positions are finite
        return c <= 0.0 ? 0 : std::min(side_ - 1, std::size_t(c));
    }
    std::size_t column_of(double x) const { return cell(x, lo_.x, scale_.x); }
    std::size_t row_of(double y) const { return cell(y, lo_.y, scale_.y); }

    glm::dvec2 lo_, hi_, scale_;
    std::size_t side_ = 1;
    std::vector<std::vector<std::size_t>> cells_;
};

// Up to this many corners, a concave polygon is clipped in the old order.
constexpr std::size_t kOrderedCorners = 64;

// Ear clipping over a ring of the polygon's corners.
class EarClipper {
  public:
    explicit EarClipper(const PlanarPolygon& plane)
        : plane_(plane), n_(plane.q.size()), prev_(n_), next_(n_), removed_(n_, false),
          spoiler_(n_, false), filed_(n_, false), left_(n_), grid_(plane.q) {
        for (std::size_t k = 0; k < n_; ++k) {
            prev_[k] = (k + n_ - 1) % n_;
            next_[k] = (k + 1) % n_;
            check_.push_back(n_ - 1 - k);
        }
        for (std::size_t k = 0; k < n_; ++k)
            classify(k);
    }

    std::vector<Triangle3> run(std::size_t& work) {
        std::vector<Triangle3> out;
        drop_flats();
        const bool onward = n_ > kOrderedCorners && spoilers_ > 0;
        std::size_t tried = 0;
        while (left_ > 3) {
            ++work;
            if (is_ear(i_, work)) {
                out.push_back({prev_[i_], i_, next_[i_]});
            } else if (++tried <= left_) {
                i_ = next_[i_];
                continue;
            } else if (std::abs(turn(prev_[i_], i_, next_[i_])) > plane_.flat) {
                // No ear anywhere (self-intersecting): the rest as a fan.
                std::vector<std::size_t> ring{i_};
                for (std::size_t j = next_[i_]; j != i_; j = next_[j])
                    ring.push_back(j);
                return fan_of(ring, std::move(out));
            }
            // An ear cut off, or a flat vertex dropped (its triangle has no area).
            const std::size_t before = prev_[i_], after = next_[i_];
            remove(i_);
            i_ = onward ? next_[after] : before;
            tried = 0;
            check_ = {before, after};
            drop_flats();
        }
        if (turn(prev_[i_], i_, next_[i_]) > plane_.flat)
            out.push_back({prev_[i_], i_, next_[i_]});
        return out;
    }

  private:
    double turn(std::size_t a, std::size_t b, std::size_t c) const { return plane_.turn(a, b, c); }

    bool inside(std::size_t p, std::size_t a, std::size_t b, std::size_t c) const {
        const std::vector<glm::dvec2>& q = plane_.q;
        if (q[p] == q[a] || q[p] == q[b] || q[p] == q[c])
            return false; // a repeated point, not one inside
        return turn(a, b, p) >= 0.0 && turn(b, c, p) >= 0.0 && turn(c, a, p) >= 0.0;
    }

    // Whether corner k, with its neighbors now, could spoil an ear: a reflex or flat
    // corner. Kept true to the ring: called for every corner at the start, and for
    // both neighbors of every corner removed (the only corners whose turn changes).
    void classify(std::size_t k) {
        spoiler_[k] = turn(prev_[k], k, next_[k]) <= plane_.flat;
        if (spoiler_[k]) {
            ++spoilers_;
            if (!filed_[k])
                grid_.file(k, plane_.q[k]);
            filed_[k] = true;
        }
    }

    bool is_ear(std::size_t k, std::size_t& work) const {
        const std::size_t a = prev_[k], c = next_[k];
        if (turn(a, k, c) <= plane_.flat)
            return false;
        if (spoilers_ == 0)
            return true; // a convex ring: every convex corner is an ear
        const std::vector<glm::dvec2>& q = plane_.q;
        const glm::dvec2 lo = glm::min(q[a], glm::min(q[k], q[c]));
        const glm::dvec2 hi = glm::max(q[a], glm::max(q[k], q[c]));
        // Only a reflex (or flat) corner can lie inside an ear.
        return !grid_.any_in(lo, hi, work, [&](std::size_t j) {
            return spoiler_[j] && !removed_[j] && j != a && j != k && j != c && inside(j, a, k, c);
        });
    }

    void remove(std::size_t j) {
        next_[prev_[j]] = next_[j];
        prev_[next_[j]] = prev_[j];
        removed_[j] = true;
        --left_;
        unclassify(j);
        for (std::size_t neighbor : {prev_[j], next_[j]}) {
            unclassify(neighbor);
            classify(neighbor);
        }
    }

    void unclassify(std::size_t k) {
        if (spoiler_[k])
            --spoilers_;
        spoiler_[k] = false;
    }

    // Flat vertices (collinear, repeated, the tip of a zero-width spike) have no area
    // to give and fool the ear test: dropped as soon as they appear, before any ear
    // is tested, and again around every cut.
    void drop_flats() {
        while (!check_.empty() && left_ > 3) {
            const std::size_t j = check_.back();
            check_.pop_back();
            if (removed_[j] || std::abs(turn(prev_[j], j, next_[j])) > plane_.flat)
                continue;
            check_.push_back(prev_[j]);
            check_.push_back(next_[j]);
            if (i_ == j)
                i_ = prev_[j];
            remove(j);
        }
        check_.clear();
    }

    const PlanarPolygon& plane_;
    const std::size_t n_;
    std::vector<std::size_t> prev_, next_;
    std::vector<bool> removed_;
    std::vector<bool> spoiler_; // reflex or flat now (see classify)
    std::vector<bool> filed_;   // in the grid (it stays there once filed)
    std::size_t spoilers_ = 0;
    std::vector<std::size_t> check_; // vertices to test for flatness, the last first
    std::size_t left_;
    std::size_t i_ = 0; // the vertex tested next
    ReflexGrid grid_;
};

} // namespace

std::vector<Triangle3> triangulate_polygon(const std::vector<glm::dvec3>& points,
                                           std::size_t* work) {
    const std::size_t n = points.size();
    if (n < 3)
        return {};
    if (n == 3)
        return {{0, 1, 2}};
    const PlanarPolygon plane(points);
    if (!plane.planar) {
        std::vector<std::size_t> all(n);
        for (std::size_t i = 0; i < n; ++i)
            all[i] = i;
        return fan_of(all);
    }
    std::vector<Triangle3> quad;
    if (n == 4 && split_convex_quad(points, plane, quad))
        return quad;
    std::size_t counted = 0;
    std::vector<Triangle3> out = EarClipper(plane).run(counted);
    if (work)
        *work += counted;
    return out;
}

} // namespace lanterne
