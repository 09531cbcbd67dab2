// The per-surface CSV tables of the solve and render commands (solve/boundary_conditions.h,
// render/materials.h): records split at commas outside double quotes, fields trimmed of spaces, a
// quoted field keeping its inner spaces and reading "" as one quote; blank lines and lines starting
// with # skipped; lines ending in LF, CRLF or CR; a UTF-8 byte-order mark (as spreadsheets write one)
// ignored. Errors are InputError(source, line, problem).
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "core/scene.h"

namespace ff {

struct CsvRecord {
    int line = 0;  // 1-based line of the text
    std::vector<std::string> fields;
};

// Every record of `text` in order (the header first, if any). Throws for an unclosed quote and for
// text after a quoted field.
std::vector<CsvRecord> csvRecords(std::string_view text, const std::string& source);

// A finite number filling the whole field (a leading + allowed); `what` names it in the message
// ("emissivity 'x' is not a number").
double parseCsvNumber(const std::string& field, const char* what, const std::string& source, int line);

// The shortest form that reads back to the same double, as the file most likely wrote it.
std::string formatCsvNumber(double v);


// The scene's surface labels, for "unknown surface" messages: the first 20, then how many in all.
std::string surfaceList(const Scene& scene);

// The whole file; `what` names it in the messages ("boundary conditions file").
std::string readCsvFile(const std::string& path, const std::string& what);

}  // namespace ff
