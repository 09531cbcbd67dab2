// One entry point for every scene source: "builtin:NAME[?k=v&...]" or a Wavefront OBJ path.
#pragma once
#include <string>

#include "core/scene.h"

namespace ff {

// Throws InputError (file, line, problem) for anything it cannot turn into a valid scene.
Scene loadScene(const std::string& spec);

// Writes `content` to a temporary file beside `path` and renames it into place; throws InputError.
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace ff
