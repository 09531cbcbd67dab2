// A scene and per-patch fields as a VTK XML UnstructuredGrid (.vtu), for ParaView and VTK's own
// reader (vtkXMLUnstructuredGridReader). One polygon cell (VTK_POLYGON) per patch in patch order, its
// own vertices as points (absolute coordinates: origin + vertex, Float64, so a scene far from 0 keeps
// its digits), and cell data:
//   patch    Int64    the patch index (the row of F and of the CSV outputs)
//   surface  Int32    index into the field data's surface_names (Scene::surfaces)
//   fields   Float64  each caller field, one value per patch (NaN where it has none)
// and field data: surface_names (String, one per surface label) and the caller's integers.
// Ascii writes 17 significant digits; Base64 writes the arrays' bytes inline (VTK's "binary" format:
// little-endian, a UInt64 byte count before each array, base64 over both). Both read back exactly.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/scene.h"

namespace ff {

enum class VtuEncoding { Ascii, Base64 };

// "ascii" or "binary"; InputError(option, 0, ...) for anything else.
VtuEncoding vtuEncodingFromName(const std::string& name, const std::string& option);

struct VtuField {
    std::string name;
    std::vector<double> values;  // one per patch
};

struct VtuFieldInteger {
    std::string name;
    int64_t value = 0;
};

// Writes PATH (through a temporary file renamed into place); InputError naming the path on an I/O
// error. Every field must have one value per patch (FF_CHECK).
void writeVtu(const std::string& path, const Scene& scene, std::span<const VtuField> fields, VtuEncoding encoding,
              std::span<const VtuFieldInteger> fieldData = {});

// RFC 4648 base64 with padding (exposed for its test).
std::string base64(std::span<const unsigned char> bytes);

}  // namespace ff
