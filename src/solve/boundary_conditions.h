// The boundary conditions of a radiosity solve (solve/radiosity.h): a CSV file with one row per
// surface label of the scene (Scene::surfaces: OBJ o/g names, STL solid names, the built-in scenes'
// face names), giving its emissivity and either its temperature or its net flux:
//   surface,emissivity,temperature        temperature in K (>= 0)
//   surface,emissivity,flux               net flux in W/m², leaving the surface positive
//   surface,emissivity,temperature,flux   both columns, exactly one of them filled on each row
// The header names the columns, in any order. Fields may be double-quoted ("a,b"; "" is a quote) and
// are trimmed of spaces; blank lines and lines starting with # are skipped; lines end in LF, CRLF or
// CR. Every surface that has a patch exchanging radiation (not obstruction-only) must be listed once.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "core/scene.h"

namespace ff {

struct SurfaceCondition {
    double emissivity = 1.0;  // (0, 1]
    bool temperatureGiven = true;
    double temperature = 0.0;  // K, when temperatureGiven
    double flux = 0.0;         // W/m², net leaving, when not temperatureGiven
    int line = 0;              // the file's line that gave it; 0 for a surface the file need not list
};

struct BoundaryConditions {
    std::string source;                      // the file, for messages
    std::vector<SurfaceCondition> surfaces;  // per Scene::surfaces index
};

// Throws InputError(source, line, problem) for a bad header, a row with the wrong number of fields,
// an unknown or repeated surface, an emissivity outside (0, 1], a negative temperature, a field that
// is not a finite number, both or neither of temperature and flux on a row, an unterminated quote;
// and InputError(source, 0, ...) naming the surfaces the file leaves out.
BoundaryConditions parseBoundaryConditions(std::string_view text, const std::string& source, const Scene& scene);
// The same from a file; InputError naming the path when it cannot be read.
BoundaryConditions readBoundaryConditions(const std::string& path, const Scene& scene);

// Whether a surface has a patch that exchanges radiation (one that is not obstruction-only), so that
// a boundary file must list it.
std::vector<bool> exchangingSurfaces(const Scene& scene);

}  // namespace ff
