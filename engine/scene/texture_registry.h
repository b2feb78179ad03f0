// Scene textures, each registered once per file and per flag of Texture that
// changes the decoded image or its sampling, however many slots use it. Used by
// phase 1 for material slots and, through SceneBuilder, by phase 2 for MTL
// materials and by scenes built in code. Private to engine/scene.
#pragma once

#include "scene/scene.h"

#include <map>
#include <string>
#include <tuple>

namespace lanterne {

class TextureRegistry {
  public:
    // Knows the textures `scene` already has.
    explicit TextureRegistry(Scene& scene) : scene_(scene) {
        for (std::size_t i = 0; i < scene.textures.size(); ++i)
            index_.emplace(key_of(scene.textures[i]), int(i));
    }

    // The index in Scene::textures of the texture `wanted` describes (its path and
    // flags; its provenance is kept when it is new); `added` tells whether it is new.
    int add(Texture wanted, bool* added = nullptr) {
        auto key = key_of(wanted);
        auto found = index_.find(key);
        if (added)
            *added = found == index_.end();
        if (found != index_.end())
            return found->second;
        scene_.textures.push_back(std::move(wanted));
        int index = int(scene_.textures.size()) - 1;
        index_.emplace(key, index);
        return index;
    }

    // What makes two textures the same one; SceneBuilder::finish checks by it too.
    using Key = std::tuple<std::string, bool, bool, bool, bool, bool, float>;
    static Key key_of(const Texture& t) {
        return {t.path, t.flip_green, t.from_height, t.depth, t.srgb, t.clamp, t.height_strength};
    }

  private:
    Scene& scene_;
    std::map<Key, int> index_;
};

} // namespace lanterne
