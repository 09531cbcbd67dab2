#include "solve/csv_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/message_text.h"

namespace ff {
namespace {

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

}  // namespace

std::vector<CsvRecord> csvRecords(std::string_view text, const std::string& source) {
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    std::vector<CsvRecord> records;
    for (const auto& [number, raw] : splitLines(text)) {
        const std::string_view line = trimmed(raw);
        if (line.empty() || line.front() == '#') continue;
        records.push_back({number, splitFields(line, source, number)});
    }
    return records;
}

double parseCsvNumber(const std::string& field, const char* what, const std::string& source, int line) {
    std::string_view s = field;
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (s.empty() || ec != std::errc{} || end != s.data() + s.size())
        throw InputError(source, line, std::string(what) + " " + inQuotes(field) + " is not a number");
    if (!std::isfinite(value))
        throw InputError(source, line, std::string(what) + " " + inQuotes(field) + " is not a finite number");
    return value;
}

std::string formatCsvNumber(double v) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, ec == std::errc{} ? end : buf);
}

std::string surfaceList(const Scene& scene) {
    std::string list;
    const size_t shown = std::min<size_t>(scene.surfaces.size(), 20);
    for (size_t s = 0; s < shown; ++s) list += (s ? ", " : "") + scene.surfaces[s];
    if (shown < scene.surfaces.size()) list += ", ... (" + std::to_string(scene.surfaces.size()) + " in all)";
    return list;
}

std::string readCsvFile(const std::string& path, const std::string& what) {
    if (std::filesystem::is_directory(path)) throw InputError(path, 0, "is a directory, not a " + what);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open the " + what);
    std::stringstream s;
    s << in.rdbuf();
    if (in.bad()) throw InputError(path, 0, "cannot read the " + what);
    return s.str();
}

}  // namespace ff
