// Built-in analytic scenes, named by specs `builtin:NAME` or `builtin:NAME?key=value&key=value`.
// Every scene takes tx, ty, tz (translation, default 0) and scale (uniform, default 1, > 0): vertex
// = t + scale·(the scene's own coordinates). The scene's origin is fixed at t and the vertices are
// stored as scale·(own coordinates), so a translated scene has bit-for-bit the same relative geometry.
// All patches are counter-clockwise seen from their front; vertices that coincide exactly are shared.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "core/scene.h"

namespace ff {

struct BuiltinSceneInfo {
    std::string name;         // NAME in builtin:NAME
    std::string description;  // one paragraph: geometry, patch order, surfaces, orientation
    std::vector<std::pair<std::string, std::string>> params;  // key, "default D; meaning and range"
};

// Every built-in scene, for `formfactor scenes`; the common tx, ty, tz, scale are listed with each.
std::vector<BuiltinSceneInfo> builtinScenes();

// True when `spec` starts with "builtin:".
bool isBuiltinSpec(const std::string& spec);

// Builds the scene named by `spec`. Throws InputError(spec, 0, ...) for an unknown name, an unknown or
// repeated key, a malformed value or one out of range; the message lists the valid names or keys.
Scene makeBuiltinScene(const std::string& spec);

}  // namespace ff
