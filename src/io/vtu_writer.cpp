#include "io/vtu_writer.h"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "io/scene_loader.h"

namespace ff {
namespace {

// Attribute values: names come from the scene's labels and the caller.
std::string escaped(const std::string& s) {
    std::string out;
    for (const char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out.push_back(c);
        }
    }
    return out;
}

void appendValue(std::string& out, double v) {
    char buf[32];
    // A NaN as "nan", which VTK's reader takes (printf may write "-nan").
    const int len = std::isnan(v) ? std::snprintf(buf, sizeof buf, "nan") : std::snprintf(buf, sizeof buf, "%.17g", v);
    out.append(buf, size_t(len));
}
void appendValue(std::string& out, int64_t v) {
    out += std::to_string(v);
}
void appendValue(std::string& out, int32_t v) {
    out += std::to_string(v);
}
void appendValue(std::string& out, uint8_t v) {
    out += std::to_string(unsigned(v));
}

template <class T>
const char* vtkType() {
    if constexpr (std::is_same_v<T, double>) return "Float64";
    if constexpr (std::is_same_v<T, int64_t>) return "Int64";
    if constexpr (std::is_same_v<T, int32_t>) return "Int32";
    if constexpr (std::is_same_v<T, uint8_t>) return "UInt8";
}

// Base64 of a UInt64 byte count followed by the bytes, as one stream (VTK's inline binary).
std::string binaryPayload(const void* data, size_t bytes) {
    std::vector<unsigned char> all(sizeof(uint64_t) + bytes);
    const uint64_t count = bytes;
    std::memcpy(all.data(), &count, sizeof count);
    if (bytes > 0) std::memcpy(all.data() + sizeof count, data, bytes);
    return base64(all);
}

class Document {
public:
    explicit Document(VtuEncoding encoding) : encoding_(encoding) {}

    template <class T>
    void array(const char* element, const std::string& name, std::span<const T> values, int components = 1,
               const std::string& extra = "") {
        open(element, vtkType<T>(), name, components, extra);
        if (encoding_ == VtuEncoding::Base64) {
            out += binaryPayload(values.data(), values.size_bytes());
        } else {
            for (size_t k = 0; k < values.size(); ++k) {
                if (k > 0) out.push_back(k % 6 == 0 ? '\n' : ' ');
                appendValue(out, values[k]);
            }
        }
        close(element);
    }

    // A String array: each string's bytes and a terminating 0 (as VTK writes them).
    void strings(const char* element, const std::string& name, const std::vector<std::string>& values) {
        std::vector<unsigned char> bytes;
        for (const std::string& s : values) {
            bytes.insert(bytes.end(), s.begin(), s.end());
            bytes.push_back(0);
        }
        open(element, "String", name, 1, "NumberOfTuples=\"" + std::to_string(values.size()) + "\"");
        if (encoding_ == VtuEncoding::Base64) {
            out += binaryPayload(bytes.data(), bytes.size());
        } else {
            for (size_t k = 0; k < bytes.size(); ++k) {
                if (k > 0) out.push_back(' ');
                out += std::to_string(unsigned(bytes[k]));
            }
        }
        close(element);
    }

    std::string out;

private:
    void open(const char* element, const char* type, const std::string& name, int components,
              const std::string& extra) {
        out += "<";
        out += element;
        out += " type=\"";
        out += type;
        out += "\"";
        if (!name.empty()) out += " Name=\"" + escaped(name) + "\"";
        if (components > 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
        if (!extra.empty()) out += " " + extra;
        out += encoding_ == VtuEncoding::Base64 ? " format=\"binary\">\n" : " format=\"ascii\">\n";
    }
    void close(const char* element) {
        out += "\n</";
        out += element;
        out += ">\n";
    }
    VtuEncoding encoding_;
};

}  // namespace

VtuEncoding vtuEncodingFromName(const std::string& name, const std::string& option) {
    if (name == "ascii") return VtuEncoding::Ascii;
    if (name == "binary") return VtuEncoding::Base64;
    throw InputError(option, 0, "unknown .vtu encoding '" + name + "' (expected ascii or binary)");
}

std::string base64(std::span<const unsigned char> bytes) {
    static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (size_t k = 0; k < bytes.size(); k += 3) {
        const size_t left = bytes.size() - k;
        const uint32_t triple = uint32_t(bytes[k]) << 16 | (left > 1 ? uint32_t(bytes[k + 1]) << 8 : 0u) |
                                (left > 2 ? uint32_t(bytes[k + 2]) : 0u);
        out.push_back(kDigits[triple >> 18 & 63]);
        out.push_back(kDigits[triple >> 12 & 63]);
        out.push_back(left > 1 ? kDigits[triple >> 6 & 63] : '=');
        out.push_back(left > 2 ? kDigits[triple & 63] : '=');
    }
    return out;
}

void writeVtu(const std::string& path, const Scene& scene, std::span<const VtuField> fields, VtuEncoding encoding,
              std::span<const VtuFieldInteger> fieldData) {
    const size_t n = scene.patches.size();
    for (const VtuField& f : fields) FF_CHECK(f.values.size(), ==, n);
    std::vector<double> points;
    std::vector<int64_t> connectivity, offsets, patch;
    std::vector<int32_t> surface;
    std::vector<uint8_t> types(n, uint8_t(7));  // VTK_POLYGON: any vertex count, concave too
    for (size_t i = 0; i < n; ++i) {
        const Patch& p = scene.patches[i];
        for (const Vec3& v : p.vertices) {
            const Vec3 x = scene.origin + v;
            connectivity.push_back(int64_t(points.size() / 3));
            points.insert(points.end(), {x.x, x.y, x.z});
        }
        offsets.push_back(int64_t(connectivity.size()));
        patch.push_back(int64_t(i));
        surface.push_back(int32_t(p.surface));
    }

    Document d(encoding);
    d.out += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"";
    d.out += std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
    d.out += "\" header_type=\"UInt64\">\n<UnstructuredGrid>\n<FieldData>\n";
    d.strings("Array", "surface_names", scene.surfaces);
    for (const VtuFieldInteger& f : fieldData)
        d.array<int64_t>("DataArray", f.name, std::span<const int64_t>(&f.value, 1), 1, "NumberOfTuples=\"1\"");
    d.out += "</FieldData>\n<Piece NumberOfPoints=\"" + std::to_string(points.size() / 3) + "\" NumberOfCells=\"" +
             std::to_string(n) + "\">\n<Points>\n";
    d.array<double>("DataArray", "Points", points, 3);
    d.out += "</Points>\n<Cells>\n";
    d.array<int64_t>("DataArray", "connectivity", connectivity);
    d.array<int64_t>("DataArray", "offsets", offsets);
    d.array<uint8_t>("DataArray", "types", types);
    d.out += "</Cells>\n<CellData Scalars=\"surface\">\n";
    d.array<int64_t>("DataArray", "patch", patch);
    d.array<int32_t>("DataArray", "surface", surface);
    for (const VtuField& f : fields) d.array<double>("DataArray", f.name, f.values);
    d.out += "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    writeFileAtomically(path, d.out);
}

}  // namespace ff
