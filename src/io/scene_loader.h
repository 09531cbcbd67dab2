// One entry point for every scene source: "builtin:NAME[?k=v&...]", a View3D .vs3 path, an STL .stl
// path (ASCII or binary; any case of either extension) or a Wavefront OBJ path (anything else).
#pragma once
#include <functional>
#include <ostream>
#include <string>

#include "core/scene.h"

namespace ff {

// Throws InputError (file, line, problem) for anything it cannot turn into a valid scene. A .vs3 file
// gives its geometry only: one patch per surface in file order (O surfaces flagged obstruction, M and
// N surfaces as written, facing their base), without View3D's post-processing (io/view3d.h).
Scene loadScene(const std::string& spec, const ReadOptions& options = {});

// Runs `write` on a temporary file beside `path` and renames it into place, so a failed or interrupted
// write leaves no output file; throws InputError naming `path`.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace ff
