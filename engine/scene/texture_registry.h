// Scene textures, each registered once per (file, green flip, derived from a
// height map), however many slots use it. Used by phase 1 for material slots
// and, through SceneBuilder, by phase 2 for MTL materials and by scenes built in
// code. Private to engine/scene.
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
        for (std::size_t i = 0; i < scene.textures.size(); ++i) {
            const Texture& t = scene.textures[i];
            index_.emplace(std::make_tuple(t.path, t.flip_green, t.from_height), int(i));
        }
    }

    // The texture's index in Scene::textures; `added` tells whether it is new.
    // `json_path`: where the scene names it, kept when the texture is new.
    int add(const std::string& path, bool flip_green, bool from_height, bool* added = nullptr,
            const std::string& json_path = "") {
        auto key = std::make_tuple(path, flip_green, from_height);
        auto found = index_.find(key);
        if (added)
            *added = found == index_.end();
        if (found != index_.end())
            return found->second;
        Texture texture;
        texture.path = path;
        texture.flip_green = flip_green;
        texture.from_height = from_height;
        texture.json_path = json_path;
        scene_.textures.push_back(std::move(texture));
        int index = int(scene_.textures.size()) - 1;
        index_.emplace(key, index);
        return index;
    }

  private:
    Scene& scene_;
    std::map<std::tuple<std::string, bool, bool>, int> index_;
};

} // namespace lanterne
