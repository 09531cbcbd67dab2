#include "render/materials.h"

#include <algorithm>
#include <map>

#include "core/error.h"
#include "core/message_text.h"
#include "solve/csv_table.h"

namespace ff {
namespace {

enum Column { kSurface, kR, kG, kB, kEmissionR, kEmissionG, kEmissionB, kColumns };
constexpr const char* kColumnNames[kColumns] = {"surface", "r", "g", "b", "emission_r", "emission_g", "emission_b"};
constexpr const char* kExpected = "expected surface,r,g,b,emission_r,emission_g,emission_b";

std::vector<int> parseHeader(const std::vector<std::string>& fields, const std::string& source, int line) {
    std::vector<int> at(kColumns, -1);
    for (size_t k = 0; k < fields.size(); ++k) {
        const auto* name = std::find(std::begin(kColumnNames), std::end(kColumnNames), fields[k]);
        if (name == std::end(kColumnNames))
            throw InputError(source, line, "unknown column " + inQuotes(fields[k]) + " in the header: " + kExpected);
        const size_t column = size_t(name - std::begin(kColumnNames));
        if (at[column] >= 0)
            throw InputError(source, line, "column " + inQuotes(fields[k]) + " appears twice in the header");
        at[column] = int(k);
    }
    for (int c = 0; c < kColumns; ++c)
        if (at[size_t(c)] < 0)
            throw InputError(source, line,
                             std::string("the header has no column ") + kColumnNames[c] + ": " + kExpected);
    return at;
}

}  // namespace

void applyMaterials(Materials& materials, std::string_view text, const std::string& source, const Scene& scene) {
    FF_CHECK(materials.surfaces.size(), ==, scene.surfaces.size());
    std::map<std::string, size_t> surfaceIndex;
    for (size_t s = 0; s < scene.surfaces.size(); ++s) surfaceIndex.emplace(scene.surfaces[s], s);
    std::vector<int> seen(scene.surfaces.size(), 0);
    std::vector<int> at;
    for (const auto& [line, fields] : csvRecords(text, source)) {
        if (at.empty()) {
            at = parseHeader(fields, source, line);
            continue;
        }
        if (fields.size() != size_t(kColumns))
            throw InputError(source, line, "expected 7 fields as in the header, got " + std::to_string(fields.size()));
        const std::string& name = fields[size_t(at[kSurface])];
        const auto found = surfaceIndex.find(name);
        if (found == surfaceIndex.end())
            throw InputError(
                source, line,
                "unknown surface " + inQuotes(name) + " (the scene's surfaces: " + surfaceList(scene) + ")");
        if (seen[found->second] > 0)
            throw InputError(source, line,
                             "surface " + inQuotes(name) + " is given twice (first on line " +
                                 std::to_string(seen[found->second]) + ")");
        seen[found->second] = line;
        Material m;
        m.line = line;
        for (int c = 0; c < 3; ++c) {
            const char* column = kColumnNames[kR + c];
            const double rho = parseCsvNumber(fields[size_t(at[size_t(kR + c)])], column, source, line);
            // A reflectance of 1 keeps light forever in a closed room: the system B = E + ρFB is singular.
            if (!(rho >= 0.0 && rho < 1.0))
                throw InputError(
                    source, line,
                    std::string("reflectance ") + column + " " + formatCsvNumber(rho) + " is outside [0, 1)");
            m.reflectance[c] = rho;
            const char* emissionColumn = kColumnNames[kEmissionR + c];
            const double e = parseCsvNumber(fields[size_t(at[size_t(kEmissionR + c)])], emissionColumn, source, line);
            if (e < 0.0)
                throw InputError(source, line, std::string(emissionColumn) + " " + formatCsvNumber(e) + " is negative");
            m.emission[c] = e;
        }
        materials.surfaces[found->second] = m;
    }
    if (at.empty()) throw InputError(source, 0, std::string("no header: ") + kExpected);
    materials.source = source;
}

void readMaterials(Materials& materials, const std::string& path, const Scene& scene) {
    applyMaterials(materials, readCsvFile(path, "materials file"), path, scene);
}

void setLights(Materials& materials, const std::vector<std::string>& names, const Scene& scene, const Rgb& emission) {
    FF_CHECK(materials.surfaces.size(), ==, scene.surfaces.size());
    std::vector<bool> lit(scene.surfaces.size(), false);
    for (const std::string& name : names) {
        const auto found = std::find(scene.surfaces.begin(), scene.surfaces.end(), name);
        if (found == scene.surfaces.end())
            throw InputError::ofParameter(
                "lights", "unknown surface " + inQuotes(name) + " (the scene's surfaces: " + surfaceList(scene) + ")");
        lit[size_t(found - scene.surfaces.begin())] = true;
    }
    for (size_t s = 0; s < lit.size(); ++s) materials.surfaces[s].emission = lit[s] ? emission : Rgb{0.0};
}

PatchMaterials patchMaterials(const Materials& materials, const Scene& scene) {
    FF_CHECK(materials.surfaces.size(), ==, scene.surfaces.size());
    PatchMaterials p;
    bool emits = false;
    for (const Patch& patch : scene.patches) {
        const Material& m = materials.surfaces[size_t(patch.surface)];
        p.reflectance.push_back(m.reflectance);
        p.emission.push_back(m.emission);
        if (!patch.obstruction && patch.area > 0.0 && (m.emission.r > 0.0 || m.emission.g > 0.0 || m.emission.b > 0.0))
            emits = true;
    }
    if (!emits)
        throw InputError(materials.source, 0,
                         "no surface of " + scene.source +
                             " emits light, so the image would be black: give a surface an emission "
                             "(--lights or the emission columns of --materials)");
    return p;
}

}  // namespace ff
