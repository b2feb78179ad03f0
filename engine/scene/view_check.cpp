#include "scene/view_check.h"

#include "base/text.h"
#include "scene/framing.h"
#include "scene/state.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace lanterne {

namespace {

glm::dvec3 corner_of(const glm::dvec3& min, const glm::dvec3& max, int k) {
    return {k & 1 ? max.x : min.x, k & 2 ? max.y : min.y, k & 4 ? max.z : min.z};
}

std::string number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", value);
    return text;
}

// Where an entity of the scene is reported: its provenance, or for a scene built in
// code, the scene file and the pointer it would have.
std::string pointer_of(const Provenance& where, const std::string& fallback) {
    return where.pointer.empty() ? fallback : where.pointer;
}

// The view depth of the box's farthest corner.
double farthest_depth(const CameraState& camera, const glm::dvec3& min, const glm::dvec3& max) {
    const glm::dmat4 view = view_matrix(camera);
    double farthest = -HUGE_VAL;
    for (int k = 0; k < 8; ++k)
        farthest = std::max(farthest, -(view * glm::dvec4(corner_of(min, max, k), 1.0)).z);
    return farthest;
}

// Whether the light shines on anything (a zero color or intensity does not).
bool shines(const Light& light) {
    const glm::dvec3 shine = light.color * light.intensity;
    return std::max({shine.r, shine.g, shine.b}) > 0.0 || light.color_path.has_value();
}

// The objects in view at t = 0, and one warning per object that is not.
std::vector<bool> warn_of_objects(const Scene& scene, const CameraState& camera,
                                  const SceneBounds& bounds, Diagnostics& diag) {
    std::vector<bool> visible(scene.objects.size(), false);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const WorldBox& box = bounds.objects[i];
        if (box.empty())
            continue;
        const ViewSide side = view_side(camera, view_check_aspect, box.min, box.max);
        visible[i] = side == ViewSide::Inside;
        if (visible[i])
            continue;
        const Object& object = scene.objects[i];
        std::string message =
            "object " + quoted(object.name) + " lies wholly " + view_side_text(side) + " at t = 0";
        if (side == ViewSide::Nearer)
            message += " (near " + number(camera.near) + ")";
        else if (side == ViewSide::Beyond)
            message += " (far " + number(camera.far) + "; far " +
                       number(round_up_3(1.01 * farthest_depth(camera, box.min, box.max))) +
                       " would reach it)";
        else if (side != ViewSide::Behind)
            message += " (at a 4:3 aspect)";
        diag.warning(scene.file, pointer_of(object.where, "/objects/" + std::to_string(i)),
                     message + ": it is not drawn");
    }
    return visible;
}

// Object boxes in a hierarchy of median splits, so that each light finds its nearest
// box in about log(objects) visits rather than visiting every box: the view check
// runs at every load, and a scene may hold a million lights and a million objects.
class BoxTree {
  public:
    // The non-empty boxes, only those marked in `only` when it is given.
    BoxTree(const std::vector<WorldBox>& boxes, const std::vector<bool>* only) : boxes_(boxes) {
        for (std::size_t i = 0; i < boxes.size(); ++i)
            if (!boxes[i].empty() && (!only || (*only)[i]))
                order_.push_back(i);
        if (!order_.empty()) {
            nodes_.resize(1);
            build(0, 0, order_.size());
        }
    }

    // The nearest box to `p` and its distance (the first in the scene's order on a
    // tie, as a scan would find); HUGE_VAL when there is none. Counts boxes measured.
    std::pair<double, std::size_t> nearest(const glm::dvec3& p, std::size_t& visits) const {
        std::pair<double, std::size_t> best{HUGE_VAL, 0};
        std::vector<std::size_t> stack;
        if (!nodes_.empty())
            stack.push_back(0);
        while (!stack.empty()) {
            const Node& node = nodes_[stack.back()];
            stack.pop_back();
            if (distance_to_box(p, node.box.min, node.box.max) > best.first)
                continue; // equal may still hold an earlier box of the same distance
            if (node.left == 0) {
                for (std::size_t k = node.first; k < node.first + node.count; ++k) {
                    const std::size_t i = order_[k];
                    const double d = distance_to_box(p, boxes_[i].min, boxes_[i].max);
                    ++visits;
                    if (d < best.first || (d == best.first && i < best.second))
                        best = {d, i};
                }
                continue;
            }
            const bool left_first =
                distance_to_box(p, nodes_[node.left].box.min, nodes_[node.left].box.max) <=
                distance_to_box(p, nodes_[node.left + 1].box.min, nodes_[node.left + 1].box.max);
            stack.push_back(left_first ? node.left + 1 : node.left);
            stack.push_back(left_first ? node.left : node.left + 1);
        }
        return best;
    }

  private:
    struct Node {
        WorldBox box;
        std::size_t first = 0, count = 0;
        std::size_t left = 0; // its children are left and left + 1; 0: a leaf
    };
    static constexpr std::size_t kLeafBoxes = 4;

    // The node at `slot` over order_[first, first + count), and its subtree.
    void build(std::size_t slot, std::size_t first, std::size_t count) {
        WorldBox box;
        for (std::size_t k = first; k < first + count; ++k)
            box.grow(boxes_[order_[k]]);
        nodes_[slot] = {box, first, count, 0};
        if (count <= kLeafBoxes)
            return;
        const glm::dvec3 extent = box.max - box.min;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                         : extent.y >= extent.z                       ? 1
                                                                      : 2;
        const auto begin = order_.begin() + std::ptrdiff_t(first);
        std::nth_element(begin, begin + std::ptrdiff_t(count / 2), begin + std::ptrdiff_t(count),
                         [&](std::size_t a, std::size_t b) {
                             return boxes_[a].min[axis] + boxes_[a].max[axis] <
                                    boxes_[b].min[axis] + boxes_[b].max[axis];
                         });
        const std::size_t left = nodes_.size(); // children side by side: one index names both
        nodes_.resize(left + 2);
        nodes_[slot].left = left;
        build(left, first, count / 2);
        build(left + 1, first + count / 2, count - count / 2);
    }

    const std::vector<WorldBox>& boxes_;
    std::vector<std::size_t> order_;
    std::vector<Node> nodes_;
};

// A point light or spot whose radius reaches no object's box, at t = 0; for the
// others, whether it reaches a visible one.
// The object boxes a light is measured against: all of them, and those in view.
struct ObjectBoxes {
    BoxTree all, visible;
    bool anything_visible = false;
    std::size_t visits = 0; // boxes measured, for the test of its growth
};

bool warn_of_light(const Scene& scene, std::size_t l, ObjectBoxes& boxes, Diagnostics& diag) {
    const Light& light = scene.lights[l];
    if (light.type == LightType::Directional)
        return shines(light) && boxes.anything_visible;
    const LightState state = light_at(light, 0.0);
    const auto [nearest, nearest_object] = boxes.all.nearest(state.position, boxes.visits);
    const bool reaches_visible =
        boxes.visible.nearest(state.position, boxes.visits).first < state.radius;
    if (std::isfinite(nearest) && !(nearest < state.radius) && !scene.default_light) {
        const bool moves = light.motion.orbit || light.motion.path;
        diag.warning(
            scene.file, pointer_of(light.where, "/lights/" + std::to_string(l)) + "/radius",
            "light " + quoted(light.name) + " reaches no object" +
                (moves ? " at t = 0 (it moves)" : std::string()) + ": the nearest, " +
                quoted(scene.objects[nearest_object].name) + ", is " + number(nearest) +
                " away; radius " + number(round_up_3(nearest * 1.025)) + " would reach it");
    }
    return shines(light) && reaches_visible;
}

} // namespace

ViewSide view_side(const CameraState& camera, double aspect, const glm::dvec3& min,
                   const glm::dvec3& max) {
    const glm::dmat4 view = view_matrix(camera);
    const double tan_y = std::tan(glm::radians(camera.fov_y_deg) * 0.5);
    const double tan_x = tan_y * aspect;
    // Each side's test, true when the corner at (x, y, depth) is outside it.
    auto outside = [&](ViewSide side, const glm::dvec3& v) {
        const double depth = -v.z;
        switch (side) {
        case ViewSide::Behind:
            return depth <= 0.0;
        case ViewSide::Nearer:
            return depth < camera.near;
        case ViewSide::Beyond:
            return depth > camera.far;
        case ViewSide::Left:
            return v.x < -tan_x * depth;
        case ViewSide::Right:
            return v.x > tan_x * depth;
        case ViewSide::Below:
            return v.y < -tan_y * depth;
        case ViewSide::Above:
            return v.y > tan_y * depth;
        case ViewSide::Inside:
            break;
        }
        return false;
    };
    glm::dvec3 corners[8];
    for (int k = 0; k < 8; ++k)
        corners[k] = glm::dvec3(view * glm::dvec4(corner_of(min, max, k), 1.0));
    for (ViewSide side : {ViewSide::Behind, ViewSide::Nearer, ViewSide::Beyond, ViewSide::Left,
                          ViewSide::Right, ViewSide::Below, ViewSide::Above})
        if (std::all_of(std::begin(corners), std::end(corners),
                        [&](const glm::dvec3& v) { return outside(side, v); }))
            return side;
    return ViewSide::Inside;
}

const char* view_side_text(ViewSide side) {
    switch (side) {
    case ViewSide::Inside:
        return nullptr;
    case ViewSide::Behind:
        return "behind the camera";
    case ViewSide::Nearer:
        return "in front of the near plane";
    case ViewSide::Beyond:
        return "beyond the far plane";
    case ViewSide::Left:
        return "left of the view";
    case ViewSide::Right:
        return "right of the view";
    case ViewSide::Below:
        return "below the view";
    case ViewSide::Above:
        return "above the view";
    }
    return nullptr;
}

double distance_to_box(const glm::dvec3& p, const glm::dvec3& min, const glm::dvec3& max) {
    if (!(min.x <= max.x && min.y <= max.y && min.z <= max.z))
        return HUGE_VAL;
    return glm::length(glm::clamp(p, min, max) - p);
}

double round_up_3(double value) {
    if (!(value > 0.0) || !std::isfinite(value))
        return value;
    const double step = std::pow(10.0, std::floor(std::log10(value)) - 2.0);
    return std::ceil(value / step) * step;
}

std::size_t warn_of_view(const Scene& scene, Diagnostics& diag) {
    const SceneBounds bounds = world_bounds(scene);
    if (bounds.scene.empty())
        return 0; // nothing to draw: nothing to see or light
    const CameraState camera = camera_at(scene.camera, 0.0);
    const std::vector<bool> visible = warn_of_objects(scene, camera, bounds, diag);
    if (scene.camera.far) {
        const double farthest = farthest_depth(camera, bounds.scene.min, bounds.scene.max);
        if (farthest > camera.far)
            diag.warning(scene.file, "/camera/far",
                         "far " + number(camera.far) + " cuts the scene at t = 0; far " +
                             number(round_up_3(1.01 * farthest)) + " would hold it");
    }
    const bool anything_visible = std::find(visible.begin(), visible.end(), true) != visible.end();
    ObjectBoxes boxes{BoxTree(bounds.objects, nullptr), BoxTree(bounds.objects, &visible),
                      anything_visible};
    bool lit = false;
    for (std::size_t l = 0; l < scene.lights.size(); ++l)
        lit = warn_of_light(scene, l, boxes, diag) || lit;
    if (!anything_visible)
        diag.warning(scene.file, "/camera",
                     "NOTHING IN VIEW: no object lies in the view at t = 0: the frame will show "
                     "only the background");
    else if (!lit) {
        const bool dark = std::max({scene.ambient.r, scene.ambient.g, scene.ambient.b}) <= 0.0f;
        diag.warning(scene.file, "/lights",
                     std::string("NO LIGHT: no light reaches any visible object: the frame will ") +
                         (dark ? "be black (ambient is 0)" : "be lit by ambient only"));
    }
    return boxes.visits;
}

} // namespace lanterne
