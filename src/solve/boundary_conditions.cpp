#include "solve/boundary_conditions.h"

#include <algorithm>
#include <map>

#include "core/error.h"
#include "core/message_text.h"
#include "solve/csv_table.h"

namespace ff {
namespace {

enum Column { kSurface, kEmissivity, kTemperature, kFlux, kColumns };
constexpr const char* kColumnNames[kColumns] = {"surface", "emissivity", "temperature", "flux"};

// The header's column positions (-1 where absent).
std::vector<int> parseHeader(const std::vector<std::string>& fields, const std::string& source, int number) {
    std::vector<int> at(kColumns, -1);
    const std::string expected =
        "expected surface,emissivity,temperature or surface,emissivity,flux (or both "
        "temperature and flux)";
    for (size_t k = 0; k < fields.size(); ++k) {
        int column = -1;
        for (int c = 0; c < kColumns; ++c)
            if (fields[k] == kColumnNames[c]) column = c;
        if (column < 0)
            throw InputError(source, number, "unknown column " + inQuotes(fields[k]) + " in the header: " + expected);
        if (at[size_t(column)] >= 0)
            throw InputError(source, number, "column " + inQuotes(fields[k]) + " appears twice in the header");
        at[size_t(column)] = int(k);
    }
    if (at[kSurface] < 0 || at[kEmissivity] < 0 || (at[kTemperature] < 0 && at[kFlux] < 0))
        throw InputError(source, number, "bad header: " + expected);
    return at;
}

}  // namespace

std::vector<bool> exchangingSurfaces(const Scene& scene) {
    std::vector<bool> exchanging(scene.surfaces.size(), false);
    for (const Patch& p : scene.patches)
        if (!p.obstruction) exchanging[size_t(p.surface)] = true;
    return exchanging;
}

BoundaryConditions parseBoundaryConditions(std::string_view text, const std::string& source, const Scene& scene) {
    BoundaryConditions bc;
    bc.source = source;
    bc.surfaces.assign(scene.surfaces.size(), SurfaceCondition{});
    std::map<std::string, size_t> surfaceIndex;
    for (size_t s = 0; s < scene.surfaces.size(); ++s) surfaceIndex.emplace(scene.surfaces[s], s);

    std::vector<int> at;
    // Not a structured binding: the lambda below uses the fields, and clang 14 (the fuzz build) cannot
    // capture one.
    for (const CsvRecord& record : csvRecords(text, source)) {
        const int number = record.line;
        const std::vector<std::string>& fields = record.fields;
        if (at.empty()) {
            at = parseHeader(fields, source, number);
            continue;
        }
        const size_t width = std::count_if(at.begin(), at.end(), [](int k) { return k >= 0; });
        if (fields.size() != width)
            throw InputError(
                source, number,
                "expected " + std::to_string(width) + " fields as in the header, got " + std::to_string(fields.size()));
        const auto field = [&](Column c) -> const std::string& {
            static const std::string kEmpty;
            return at[c] >= 0 ? fields[size_t(at[c])] : kEmpty;
        };
        const std::string& name = field(kSurface);
        const auto found = surfaceIndex.find(name);
        if (found == surfaceIndex.end())
            throw InputError(
                source, number,
                "unknown surface " + inQuotes(name) + " (the scene's surfaces: " + surfaceList(scene) + ")");
        SurfaceCondition& c = bc.surfaces[found->second];
        if (c.line > 0)
            throw InputError(
                source, number,
                "surface " + inQuotes(name) + " is given twice (first on line " + std::to_string(c.line) + ")");
        c.line = number;
        if (field(kEmissivity).empty()) throw InputError(source, number, "the emissivity is missing");
        c.emissivity = parseCsvNumber(field(kEmissivity), "emissivity", source, number);
        if (!(c.emissivity > 0.0 && c.emissivity <= 1.0))
            throw InputError(source, number, "emissivity " + formatCsvNumber(c.emissivity) + " is outside (0, 1]");
        const bool hasTemperature = !field(kTemperature).empty(), hasFlux = !field(kFlux).empty();
        if (hasTemperature && hasFlux)
            throw InputError(source, number,
                             "both a temperature and a flux for surface " + inQuotes(name) + ": give one of them");
        if (!hasTemperature && !hasFlux)
            throw InputError(source, number, "neither a temperature nor a flux for surface " + inQuotes(name));
        c.temperatureGiven = hasTemperature;
        if (hasTemperature) {
            c.temperature = parseCsvNumber(field(kTemperature), "temperature", source, number);
            if (c.temperature < 0.0)
                throw InputError(source, number, "temperature " + formatCsvNumber(c.temperature) + " K is negative");
        } else {
            c.flux = parseCsvNumber(field(kFlux), "flux", source, number);
        }
    }
    if (at.empty())
        throw InputError(source, 0, "no header: expected surface,emissivity,temperature or surface,emissivity,flux");
    const std::vector<bool> exchanging = exchangingSurfaces(scene);
    std::string missing;
    size_t missingCount = 0;
    for (size_t s = 0; s < scene.surfaces.size(); ++s) {
        if (!exchanging[s] || bc.surfaces[s].line > 0) continue;
        if (++missingCount <= 20) missing += (missingCount > 1 ? ", " : "") + inQuotes(scene.surfaces[s]);
    }
    if (missingCount > 0) {
        if (missingCount > 20) missing += ", ... (" + std::to_string(missingCount) + " in all)";
        throw InputError(source, 0,
                         std::string(missingCount == 1 ? "surface " : "surfaces ") + missing + " of " + scene.source +
                             (missingCount == 1 ? " is" : " are") + " missing: every surface needs a row");
    }
    return bc;
}

BoundaryConditions readBoundaryConditions(const std::string& path, const Scene& scene) {
    return parseBoundaryConditions(readCsvFile(path, "boundary conditions file"), path, scene);
}

}  // namespace ff
