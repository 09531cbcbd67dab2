#include "solve/boundary_conditions.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.h"

namespace ff {
namespace {

std::string inQuotes(std::string_view s) {
    std::string q;
    q.reserve(s.size() + 2);
    q.push_back('\'');
    q.append(s);
    q.push_back('\'');
    return q;
}

std::string_view trimmed(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}

// The lines of `text` with their 1-based numbers; LF, CRLF and CR all end a line.
std::vector<std::pair<int, std::string_view>> splitLines(std::string_view text) {
    std::vector<std::pair<int, std::string_view>> lines;
    int number = 1;
    size_t start = 0;
    for (size_t k = 0; k <= text.size(); ++k) {
        if (k < text.size() && text[k] != '\n' && text[k] != '\r') continue;
        lines.emplace_back(number++, text.substr(start, k - start));
        if (k + 1 < text.size() && text[k] == '\r' && text[k + 1] == '\n') ++k;
        start = k + 1;
    }
    return lines;
}

// One CSV record: fields split at commas outside double quotes, each trimmed; a quoted field keeps
// its inner spaces and reads "" as one quote.
std::vector<std::string> splitFields(std::string_view line, const std::string& source, int number) {
    std::vector<std::string> fields;
    size_t k = 0;
    while (true) {
        while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
        std::string field;
        if (k < line.size() && line[k] == '"') {
            ++k;
            bool closed = false;
            while (k < line.size()) {
                if (line[k] == '"') {
                    if (k + 1 < line.size() && line[k + 1] == '"') {
                        field.push_back('"');
                        k += 2;
                        continue;
                    }
                    closed = true;
                    ++k;
                    break;
                }
                field.push_back(line[k++]);
            }
            if (!closed) throw InputError(source, number, "a quoted field is not closed (a \" is missing)");
            while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
            if (k < line.size() && line[k] != ',')
                throw InputError(source, number, "text after a quoted field: put the whole field in quotes");
        } else {
            const size_t end = std::min(line.find(',', k), line.size());
            field = std::string(trimmed(line.substr(k, end - k)));
            k = end;
        }
        fields.push_back(std::move(field));
        if (k >= line.size()) break;
        ++k;  // the comma
    }
    return fields;
}

// A finite number filling the whole field (a leading + allowed).
double parseNumber(const std::string& field, const char* what, const std::string& source, int number) {
    std::string_view s = field;
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (s.empty() || ec != std::errc{} || end != s.data() + s.size())
        throw InputError(source, number, std::string(what) + " " + inQuotes(field) + " is not a number");
    if (!std::isfinite(value))
        throw InputError(source, number, std::string(what) + " " + inQuotes(field) + " is not a finite number");
    return value;
}

// The shortest form that reads back to the same double, as the file most likely wrote it.
std::string formatNumber(double v) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, ec == std::errc{} ? end : buf);
}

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

std::string surfaceList(const Scene& scene) {
    std::string list;
    const size_t shown = std::min<size_t>(scene.surfaces.size(), 20);
    for (size_t s = 0; s < shown; ++s) list += (s ? ", " : "") + scene.surfaces[s];
    if (shown < scene.surfaces.size()) list += ", ... (" + std::to_string(scene.surfaces.size()) + " in all)";
    return list;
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

    // A byte-order mark, as spreadsheets write one, is not part of the header.
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    std::vector<int> at;
    for (const auto& [number, raw] : splitLines(text)) {
        const std::string_view line = trimmed(raw);
        if (line.empty() || line.front() == '#') continue;
        const std::vector<std::string> fields = splitFields(line, source, number);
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
        c.emissivity = parseNumber(field(kEmissivity), "emissivity", source, number);
        if (!(c.emissivity > 0.0 && c.emissivity <= 1.0))
            throw InputError(source, number, "emissivity " + formatNumber(c.emissivity) + " is outside (0, 1]");
        const bool hasTemperature = !field(kTemperature).empty(), hasFlux = !field(kFlux).empty();
        if (hasTemperature && hasFlux)
            throw InputError(source, number,
                             "both a temperature and a flux for surface " + inQuotes(name) + ": give one of them");
        if (!hasTemperature && !hasFlux)
            throw InputError(source, number, "neither a temperature nor a flux for surface " + inQuotes(name));
        c.temperatureGiven = hasTemperature;
        if (hasTemperature) {
            c.temperature = parseNumber(field(kTemperature), "temperature", source, number);
            if (c.temperature < 0.0)
                throw InputError(source, number, "temperature " + formatNumber(c.temperature) + " K is negative");
        } else {
            c.flux = parseNumber(field(kFlux), "flux", source, number);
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
    if (std::filesystem::is_directory(path))
        throw InputError(path, 0, "is a directory, not a boundary conditions file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open the boundary conditions file");
    std::stringstream s;
    s << in.rdbuf();
    if (in.bad()) throw InputError(path, 0, "cannot read the boundary conditions file");
    return parseBoundaryConditions(s.str(), path, scene);
}

}  // namespace ff
