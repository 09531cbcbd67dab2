// STL after 3D Systems' StereoLithography Interface Specification (1989), ASCII and binary forms.
// Differs from the specification in what it accepts and infers: coordinates may be negative (it asks
// for the positive octant), a binary header may begin with "solid" (as many CAD exporters write it),
// several ASCII solids make several surfaces, the stored normal is not trusted (the vertex winding
// decides the front; a disagreement is a warning), and vertices are welded so facets share corners
// (the format repeats every vertex in each of its facets).
#include "io/stl_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "core/validate.h"
#include "core/message_text.h"

namespace ff {
namespace {

constexpr size_t kBinaryPrefixBytes = 84;  // the 80-byte header and the uint32 facet count
constexpr size_t kBinaryFacetBytes = 50;   // normal, 3 vertices (12 float32), uint16 attribute
// Degenerate facets named one by one in the warning; beyond, a count.
constexpr size_t kListedFacets = 10;
// The default weld tolerance, relative to the bounding box's diagonal (why: stl_reader.h).
constexpr double kDefaultWeldTolerance = 1e-9;

struct RawFacet {
    std::array<Vec3, 3> vertices;  // absolute, as read
    Vec3 normal{0.0};              // as stored: may be zero, or non-finite for a degenerate facet
    int line = 0;                  // ASCII: the line of `facet`; binary: 0
    int solid = 0;                 // index into RawStl::solidNames
};

struct RawStl {
    std::vector<RawFacet> facets;
    std::vector<std::string> solidNames;  // ASCII: as written, maybe empty; binary: one empty name
    bool ascii = false;
};

bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

bool equalsIgnoringCase(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t k = 0; k < a.size(); ++k) {
        const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
        if (lower(a[k]) != lower(b[k])) return false;
    }
    return true;
}


std::string_view withoutByteOrderMark(std::string_view bytes) {
    if (bytes.starts_with("\xEF\xBB\xBF")) bytes.remove_prefix(3);
    return bytes;
}

// The first word is `solid` (any case), followed by whitespace or the end.
bool beginsWithSolid(std::string_view bytes) {
    bytes = withoutByteOrderMark(bytes);
    size_t i = 0;
    while (i < bytes.size() && isSpace(bytes[i])) ++i;
    return bytes.size() - i >= 5 && equalsIgnoringCase(bytes.substr(i, 5), "solid") &&
           (bytes.size() - i == 5 || isSpace(bytes[i + 5]));
}

// The offset of the first byte no text file holds (a control character other than whitespace), if any.
// Bytes from 0x80 are text: names may be UTF-8. float32 data has such bytes almost always (0x00 in
// every small integer and in zero normals).
std::optional<size_t> firstNonTextByte(std::string_view bytes) {
    for (size_t k = 0; k < bytes.size(); ++k) {
        const auto c = static_cast<unsigned char>(bytes[k]);
        if ((c < 0x20 && !isSpace(bytes[k])) || c == 0x7F) return k;
    }
    return std::nullopt;
}

// ---- ASCII ----------------------------------------------------------------------------------------

class AsciiParser {
public:
    AsciiParser(std::string_view text, const std::string& source)
        : text_(withoutByteOrderMark(text)), source_(source) {}

    RawStl parse() {
        RawStl out;
        out.ascii = true;
        for (Token t = next(); !t.text.empty(); t = next()) {
            if (!is(t, "solid")) fail(t.line, "expected 'solid', got " + inQuotes(t.text));
            const int solid = static_cast<int>(out.solidNames.size());
            out.solidNames.push_back(readName());
            for (;;) {
                const Token k = next();
                if (is(k, "endsolid")) break;
                if (!is(k, "facet")) {
                    fail(k.line, "expected 'facet' or 'endsolid' in solid " + std::to_string(solid + 1) + ", got " +
                                     describe(k));
                }
                out.facets.push_back(parseFacet(k.line, solid, out.facets.size() + 1));
            }
            readName();  // `endsolid [name]`: the name need not repeat the solid's
        }
        if (out.solidNames.empty()) fail(line_, "empty file: expected 'solid'");
        return out;
    }

private:
    struct Token {
        std::string_view text;  // empty at the end of the input
        int line;
    };

    [[noreturn]] void fail(int line, const std::string& message) const { throw InputError(source_, line, message); }

    static bool is(const Token& t, std::string_view keyword) { return equalsIgnoringCase(t.text, keyword); }
    static std::string describe(const Token& t) { return t.text.empty() ? "the end of the file" : inQuotes(t.text); }

    Token next() {
        while (pos_ < text_.size() && isSpace(text_[pos_])) {
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
        }
        if (pos_ == text_.size()) return {{}, lastLine_};  // the end: named at the last line read
        const size_t start = pos_;
        while (pos_ < text_.size() && !isSpace(text_[pos_])) ++pos_;
        lastLine_ = line_;
        return {text_.substr(start, pos_ - start), line_};
    }

    // The rest of the line after `solid` / `endsolid`, trimmed; empty when the line holds nothing or the
    // next keyword already (everything on one line), which is then left to be read.
    std::string readName() {
        size_t i = pos_;
        while (i < text_.size() && text_[i] != '\n' && isSpace(text_[i])) ++i;
        size_t end = i;
        while (end < text_.size() && text_[end] != '\n') ++end;
        std::string_view name = text_.substr(i, end - i);
        while (!name.empty() && isSpace(name.back())) name.remove_suffix(1);
        std::string_view first = name.substr(0, std::min(name.size(), name.find_first_of(" \t\f\v")));
        for (const char* keyword : {"facet", "endsolid", "solid"})
            if (equalsIgnoringCase(first, keyword)) return {};
        pos_ = end;
        return std::string(name);
    }

    void expect(std::string_view keyword, const std::string& facet) {
        const Token t = next();
        if (!is(t, keyword)) fail(t.line, facet + ": expected " + inQuotes(keyword) + ", got " + describe(t));
    }

    // A normal component may be non-finite (some exporters write NaN normals for degenerate facets: the
    // normal is not used); a coordinate may not.
    double number(const std::string& facet, bool coordinate) {
        const Token t = next();
        std::string_view s = t.text;
        if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);  // from_chars refuses '+'
        double value = 0.0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
        if (s.empty() || end != s.data() + s.size() || ec == std::errc::invalid_argument)
            fail(t.line, facet + ": expected a number, got " + describe(t));
        if (ec == std::errc::result_out_of_range) {
            // from_chars reports underflow and overflow alike; strtod tells them apart.
            value = std::strtod(std::string(s).c_str(), nullptr);
            if (coordinate && !std::isfinite(value))
                fail(t.line, facet + ": number " + inQuotes(t.text) + " is too large for a double");
        }
        if (coordinate && std::isnan(value)) fail(t.line, facet + ": coordinate " + inQuotes(t.text) + " is NaN");
        if (coordinate && std::isinf(value)) fail(t.line, facet + ": coordinate " + inQuotes(t.text) + " is infinite");
        return value;
    }

    RawFacet parseFacet(int line, int solid, size_t number1) {
        const std::string facet = "facet " + std::to_string(number1);
        RawFacet f;
        f.line = line;
        f.solid = solid;
        expect("normal", facet);
        for (int k = 0; k < 3; ++k) f.normal[k] = number(facet, false);
        expect("outer", facet);
        expect("loop", facet);
        size_t count = 0;
        for (;;) {
            const Token t = next();
            if (is(t, "endloop")) {
                if (count != 3) {
                    fail(t.line, facet + " has " + std::to_string(count) + (count == 1 ? " vertex" : " vertices") +
                                     "; STL facets are triangles of 3 vertices");
                }
                break;
            }
            if (!is(t, "vertex")) fail(t.line, facet + ": expected 'vertex' or 'endloop', got " + describe(t));
            if (count == 3) fail(t.line, facet + " has a 4th vertex; STL facets are triangles of 3 vertices");
            for (int k = 0; k < 3; ++k) f.vertices[count][k] = number(facet, true);
            ++count;
        }
        expect("endfacet", facet);
        return f;
    }

    std::string_view text_;
    const std::string& source_;
    size_t pos_ = 0;
    int line_ = 1;
    int lastLine_ = 1;  // the line of the last token
};

// ---- binary ---------------------------------------------------------------------------------------

uint32_t littleEndianU32(const char* p) {
    const auto b = [&](int k) { return static_cast<uint32_t>(static_cast<unsigned char>(p[k])); };
    return b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24;
}

Vec3 float32Vec3(const char* p) {
    return {std::bit_cast<float>(littleEndianU32(p)), std::bit_cast<float>(littleEndianU32(p + 4)),
            std::bit_cast<float>(littleEndianU32(p + 8))};
}

std::string facets(uint64_t n) {
    return std::to_string(n) + (n == 1 ? " facet" : " facets");
}

bool binarySizeMatches(std::string_view bytes) {
    if (bytes.size() < kBinaryPrefixBytes) return false;
    const uint64_t count = littleEndianU32(bytes.data() + 80);
    return kBinaryPrefixBytes + kBinaryFacetBytes * count == bytes.size();
}

// `note` ends the size errors (why a file that begins with "solid" was read as binary).
RawStl parseBinary(std::string_view bytes, const std::string& source, const std::string& note) {
    const uint64_t size = bytes.size();
    if (size < kBinaryPrefixBytes) {
        throw InputError(source, 0,
                         "binary STL of " + std::to_string(size) +
                             " bytes is shorter than its 80-byte header and 4-byte facet count" + note);
    }
    const uint64_t count = littleEndianU32(bytes.data() + 80);
    const uint64_t expected = kBinaryPrefixBytes + kBinaryFacetBytes * count;
    const std::string declared = "the header declares " + facets(count) + " (84 + 50 * " + std::to_string(count) +
                                 " = " + std::to_string(expected) + " bytes) but the file has " + std::to_string(size) +
                                 " bytes";
    if (size < expected) {
        const uint64_t whole = (size - kBinaryPrefixBytes) / kBinaryFacetBytes;
        const bool partial = (size - kBinaryPrefixBytes) % kBinaryFacetBytes != 0;
        throw InputError(source, 0,
                         "truncated binary STL: " + declared + "; data ends " + (partial ? "in" : "before") +
                             " facet " + std::to_string(whole + 1) + " (" + std::to_string(whole) +
                             (whole == 1 ? " whole facet)" : " whole facets)") + note);
    }
    if (size > expected) {
        throw InputError(source, 0,
                         "binary STL size does not match its facet count: " + declared + ", " +
                             std::to_string(size - expected) + " more after facet " + std::to_string(count) + note);
    }
    RawStl out;
    out.solidNames.emplace_back();
    out.facets.reserve(count);
    for (uint64_t i = 0; i < count; ++i) {
        const char* p = bytes.data() + kBinaryPrefixBytes + kBinaryFacetBytes * i;
        RawFacet f;
        f.normal = float32Vec3(p);
        for (size_t k = 0; k < 3; ++k) {
            const Vec3 v = float32Vec3(p + 12 * (k + 1));
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
                std::ostringstream s;
                s << "facet " << i + 1 << ": vertex " << k + 1 << " has a non-finite coordinate (" << v.x << ", " << v.y
                  << ", " << v.z << ")";
                throw InputError(source, 0, s.str());
            }
            f.vertices[k] = v;
        }
        out.facets.push_back(f);
    }
    return out;
}

// ---- welding and the scene ------------------------------------------------------------------------

// A vertex joins the nearest earlier representative within the tolerance, searched in the 27 grid cells
// around it: cells twice the tolerance wide miss none, whatever the rounding of the cell index. Cells are
// also at least 1e-12 of the extent, which keeps cell indices within int64 for any tolerance (0
// included: then equal points share a cell).
class VertexWelder {
public:
    VertexWelder(double tolerance, double extent)
        : tolerance2_(tolerance * tolerance),
          cell_(std::max({2.0 * tolerance, 1e-12 * extent, std::numeric_limits<double>::min()})) {}

    int weld(const Vec3& p) {
        const Key key = keyOf(p);
        int best = -1;
        double bestDistance2 = tolerance2_;
        for (int64_t dx = -1; dx <= 1; ++dx)
            for (int64_t dy = -1; dy <= 1; ++dy)
                for (int64_t dz = -1; dz <= 1; ++dz) {
                    const auto found = cells_.find({key.x + dx, key.y + dy, key.z + dz});
                    if (found == cells_.end()) continue;
                    for (const int id : found->second) {
                        const Vec3 d = points_[static_cast<size_t>(id)] - p;
                        const double distance2 = dot(d, d);
                        if (distance2 <= bestDistance2 && (best < 0 || distance2 < bestDistance2 || id < best)) {
                            best = id;
                            bestDistance2 = distance2;
                        }
                    }
                }
        if (best >= 0) return best;
        const int id = static_cast<int>(points_.size());
        points_.push_back(p);
        cells_[key].push_back(id);
        return id;
    }

    const Vec3& point(int id) const { return points_[static_cast<size_t>(id)]; }

private:
    struct Key {
        int64_t x, y, z;
        bool operator==(const Key&) const = default;
    };
    struct KeyHash {
        size_t operator()(const Key& k) const {
            uint64_t h = static_cast<uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
            h ^= static_cast<uint64_t>(k.y) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
            h ^= static_cast<uint64_t>(k.z) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
            return static_cast<size_t>(h);
        }
    };
    Key keyOf(const Vec3& p) const {
        return {static_cast<int64_t>(std::floor(p.x / cell_)), static_cast<int64_t>(std::floor(p.y / cell_)),
                static_cast<int64_t>(std::floor(p.z / cell_))};
    }

    double tolerance2_;
    double cell_;
    std::vector<Vec3> points_;
    std::unordered_map<Key, std::vector<int>, KeyHash> cells_;
};

std::string surfaceName(const RawStl& raw, int solid, const std::string& source) {
    const std::string& name = raw.solidNames[static_cast<size_t>(solid)];
    if (!name.empty()) return name;
    const std::string stem = std::filesystem::path(source).stem().string();
    if (raw.solidNames.size() == 1) return stem.empty() ? "solid1" : stem;
    return "solid" + std::to_string(solid + 1);
}

std::string facetName(const RawFacet& f, size_t index) {
    std::string s = std::to_string(index + 1);
    if (f.line > 0) s += " (line " + std::to_string(f.line) + ")";
    return s;
}

// Names the dropped facets, up to kListedFacets of them.
std::string degenerateWarning(const RawStl& raw, const std::vector<size_t>& degenerate, double tolerance) {
    std::ostringstream m;
    m << "dropped " << degenerate.size() << " degenerate facet" << (degenerate.size() == 1 ? "" : "s")
      << " (a repeated vertex after welding at tolerance " << tolerance << ", or zero area): ";
    for (size_t k = 0; k < std::min(degenerate.size(), kListedFacets); ++k)
        m << (k ? ", " : "") << facetName(raw.facets[degenerate[k]], degenerate[k]);
    if (degenerate.size() > kListedFacets) m << " and " << degenerate.size() - kListedFacets << " more";
    return m.str();
}

Scene buildScene(const RawStl& raw, const std::string& source, const ReadOptions& options) {
    if (raw.facets.empty())
        throw InputError(source, 0, raw.ascii ? "no facets in any solid" : "binary STL has 0 facets");

    // Coordinates relative to the bounding box's centre, fixed here, so the degeneracy test below sees
    // the numbers SceneBuilder validates.
    constexpr double inf = std::numeric_limits<double>::infinity();
    Vec3 lo{inf}, hi{-inf};
    for (const RawFacet& f : raw.facets)
        for (const Vec3& v : f.vertices) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    const Vec3 origin = 0.5 * (lo + hi);
    const double diagonal = length(hi - lo);
    const double tolerance = options.weldTolerance >= 0.0 ? options.weldTolerance : kDefaultWeldTolerance * diagonal;
    VertexWelder welder(tolerance, diagonal);

    SceneBuilder builder(source);
    builder.setStrictPlanarity(options.strictPlanarity);
    builder.fixOrigin(origin);
    std::vector<int> builderId;  // welded id -> SceneBuilder vertex id (-1: not used yet)
    std::vector<size_t> degenerate;
    size_t against = 0, firstAgainst = 0;
    for (size_t i = 0; i < raw.facets.size(); ++i) {
        const RawFacet& f = raw.facets[i];
        std::array<int, 3> ids{};
        std::array<Vec3, 3> p;
        for (size_t k = 0; k < 3; ++k) {
            ids[k] = welder.weld(f.vertices[k] - origin);
            p[k] = welder.point(ids[k]);
        }
        bool valid = ids[0] != ids[1] && ids[1] != ids[2] && ids[2] != ids[0];
        if (valid) {
            // validatePolygon's own test, so that the builder never refuses a facet kept here: a triangle
            // fails only for a repeated vertex or zero area.
            try {
                validatePolygon(p, source, f.line);
            } catch (const InputError&) {
                valid = false;
            }
        }
        if (!valid) {
            degenerate.push_back(i);
            continue;
        }
        const Vec3 winding = cross(p[1] - p[0], p[2] - p[0]);
        const bool stated = std::isfinite(f.normal.x) && std::isfinite(f.normal.y) && std::isfinite(f.normal.z) &&
                            f.normal != Vec3{0.0};
        if (stated && dot(f.normal, winding) < 0.0 && against++ == 0) firstAgainst = i;
        std::vector<int> patch;
        for (size_t k = 0; k < 3; ++k) {
            const auto welded = static_cast<size_t>(ids[k]);
            if (welded >= builderId.size()) builderId.resize(welded + 1, -1);
            if (builderId[welded] < 0) builderId[welded] = builder.addVertex(p[k], f.line);
            patch.push_back(builderId[welded]);
        }
        builder.addPatch(patch, builder.surface(surfaceName(raw, f.solid, source)), f.line);
    }

    if (degenerate.size() == raw.facets.size()) {
        throw InputError(source, 0,
                         "no valid facets: all " + std::to_string(raw.facets.size()) +
                             " are degenerate (a repeated vertex after welding, or zero area)");
    }
    if (!degenerate.empty()) builder.warn(0, degenerateWarning(raw, degenerate, tolerance));
    if (against > 0) {
        builder.warn(0, std::to_string(against) + (against == 1 ? " facet's" : " facets'") +
                            " stored normal points against its vertex winding (the first: facet " +
                            facetName(raw.facets[firstAgainst], firstAgainst) +
                            "); the winding decides the front (STL vertices are counter-clockwise seen from outside)");
    }
    return builder.build();
}

}  // namespace

Scene parseStl(std::string_view bytes, const std::string& source, const ReadOptions& options) {
    if (bytes.empty()) throw InputError(source, 0, "empty file: neither ASCII nor binary STL");
    std::optional<RawStl> raw;
    std::string note;
    if (beginsWithSolid(bytes)) {
        if (const std::optional<size_t> at = firstNonTextByte(bytes)) {
            note = " (the file begins with 'solid' but byte " + std::to_string(*at) +
                   " is not text, so it was read as binary STL)";
        } else {
            try {
                raw = AsciiParser(bytes, source).parse();
            } catch (const InputError&) {
                // A text-only binary file (its header begins with "solid") is read as binary instead.
                if (!binarySizeMatches(bytes)) throw;
            }
        }
    }
    if (!raw) raw = parseBinary(bytes, source, note);
    return buildScene(*raw, source, options);
}

bool isStlPath(const std::string& path) {
    if (path.size() < 4) return false;
    std::string ext = path.substr(path.size() - 4);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".stl";
}

Scene readStl(const std::string& path, const ReadOptions& options) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "cannot open file: it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) throw InputError(path, 0, "cannot read file");
    return parseStl(bytes, path, options);
}

}  // namespace ff
