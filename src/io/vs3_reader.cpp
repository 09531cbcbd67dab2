// View3D .vs3 reader (format F 3). Source: View3D 3.2 manual (Walton 2002; doc/view3d-manual.tex of
// jasondegraw/View3D) for the records and their meaning, NREL/View3D-3.2 src/getdat.c for the checks
// View3D makes (sequence numbers, base and cmb rules, TestSubSrf's coplanarity, facing and enclosure
// tests and their tolerances). Our own line-oriented parser: View3D reads word by word, so a record may
// run over several lines there and trailing words are ignored; here a record is one line and anything
// unexpected is an error naming file:line.
#include "io/vs3_reader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string_view>

#include "core/error.h"
#include "core/polygon.h"
#include "core/validate.h"

namespace ff {

char vs3TypeLetter(Vs3Type t) {
    switch (t) {
        case Vs3Type::Surface:
            return 'S';
        case Vs3Type::Mask:
            return 'M';
        case Vs3Type::Null:
            return 'N';
        case Vs3Type::Obstruction:
            return 'O';
    }
    return '?';
}

bool isVs3Path(const std::string& path) {
    if (path.size() < 4) return false;
    std::string ext = path.substr(path.size() - 4);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".vs3";
}

namespace {

// View3D's subsurface tests (getdat.c TestSubSrf): coplanar within 1e-5 of the subsurface's enclosing
// radius, facing within a cosine of 0.999, inside the base within 1e-6 of the square root of its area.
constexpr double kCoplanarTolerance = 1e-5;
constexpr double kFacingCosine = 0.999;
constexpr double kEnclosureTolerance = 1e-6;

std::string quoted(std::string_view s) {
    std::string q;  // piecewise: GCC 12's false -Wrestrict on "'" + std::string
    q.reserve(s.size() + 2);
    q.push_back('\'');
    q.append(s);
    q.push_back('\'');
    return q;
}

std::string typeName(Vs3Type t) {
    switch (t) {
        case Vs3Type::Surface:
            return "surface";
        case Vs3Type::Mask:
            return "mask surface";
        case Vs3Type::Null:
            return "null surface";
        case Vs3Type::Obstruction:
            return "obstruction surface";
    }
    return "surface";
}

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

// Words of a line, View3D's separators (blank, tab, comma, and for C lines '='), up to a comment (a
// word that starts with ! or /).
std::vector<std::string_view> words(std::string_view line, bool equalsSeparates = false) {
    auto separator = [&](char c) {
        return c == ' ' || c == '\t' || c == ',' || c == '\r' || c == '\f' || c == '\v' ||
               (equalsSeparates && c == '=');
    };
    std::vector<std::string_view> out;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && separator(line[i])) ++i;
        if (i >= line.size()) break;
        if (line[i] == '!' || line[i] == '/') break;
        const size_t start = i;
        while (i < line.size() && !separator(line[i])) ++i;
        out.push_back(line.substr(start, i - start));
    }
    return out;
}

class Vs3Parser {
public:
    Vs3Parser(const std::string& source, const ReadOptions& options) : source_(source), builder_(source) {
        builder_.setStrictPlanarity(options.strictPlanarity);
    }

    Vs3Model parse(std::istream& in) {
        std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        if (in.bad()) throw InputError(source_, 0, "cannot read file");
        std::string_view rest = text;
        if (rest.starts_with("\xEF\xBB\xBF")) rest.remove_prefix(3);  // UTF-8 byte-order mark
        int lineNo = 0;
        while (!rest.empty()) {
            const size_t eol = rest.find('\n');
            std::string_view line = rest.substr(0, eol);
            rest = eol == std::string_view::npos ? std::string_view{} : rest.substr(eol + 1);
            ++lineNo;
            if (!parseLine(line, lineNo)) break;
        }
        return finish();
    }

private:
    [[noreturn]] void fail(int line, const std::string& message) const { throw InputError(source_, line, message); }

    // False at the end of data.
    bool parseLine(std::string_view line, int lineNo) {
        const std::vector<std::string_view> w = words(line);
        if (w.empty()) return true;
        const std::string_view key = w[0];
        const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(key[0])));
        if (key[0] == '*' || letter == 'E') return false;  // "E", "End of data", "*"
        if (key.size() != 1) {
            if (std::string_view("TCFVSMNOX").find(letter) != std::string_view::npos)
                fail(lineNo, "unknown record " + quoted(key) + ": the record letter stands alone (write '" +
                                 std::string(1, key[0]) + " " + std::string(key.substr(1)) + " ...')");
            fail(lineNo, unknownRecord(key));
        }
        const std::span<const std::string_view> args(w.begin() + 1, w.end());
        switch (letter) {
            case 'T': {
                // The whole rest of the line, comment characters included (View3D reads it raw).
                const size_t at = line.find(key[0]);
                std::string_view t = line.substr(at + 1);
                while (!t.empty() && std::isspace(static_cast<unsigned char>(t.front()))) t.remove_prefix(1);
                while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.remove_suffix(1);
                model_.title = std::string(t);
                return true;
            }
            case 'C': {
                const size_t at = line.find(key[0]);
                parseControls(line.substr(at + 1), lineNo);
                return true;
            }
            case 'F':
                parseFormat(args, lineNo);
                return true;
            case 'V':
                parseVertex(args, lineNo);
                return true;
            case 'S':
                parseSurface(Vs3Type::Surface, args, lineNo);
                return true;
            case 'M':
                parseSurface(Vs3Type::Mask, args, lineNo);
                return true;
            case 'N':
                parseSurface(Vs3Type::Null, args, lineNo);
                return true;
            case 'O':
                parseSurface(Vs3Type::Obstruction, args, lineNo);
                return true;
            case 'X':
                return true;  // coordinate transformation: View3D's reader skips it too
            default:
                fail(lineNo, unknownRecord(key));
        }
    }

    static std::string unknownRecord(std::string_view key) {
        return "unknown record " + quoted(key) +
               ": records start with T, C, F, V, S, M, N, O, E or * (comments with ! or /)";
    }

    double parseReal(std::string_view token, int line, const std::string& what) const {
        std::string_view t = token;
        if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);  // from_chars refuses '+'
        double value = 0.0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
        if (end != t.data() + t.size() || ec == std::errc::invalid_argument)
            fail(line, "expected a number for " + what + ", got " + quoted(token));
        if (ec == std::errc::result_out_of_range) {
            const std::string copy(t);  // from_chars reports underflow and overflow alike
            value = std::strtod(copy.c_str(), nullptr);
            if (!std::isfinite(value)) fail(line, what + " " + quoted(token) + " is too large for a double");
        }
        if (std::isnan(value)) fail(line, what + " " + quoted(token) + " is NaN");
        if (std::isinf(value)) fail(line, what + " " + quoted(token) + " is infinite");
        return value;
    }

    long long parseInteger(std::string_view token, int line, const std::string& what) const {
        std::string_view t = token;
        if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
        long long value = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
        if (ec == std::errc::result_out_of_range) fail(line, what + " " + quoted(token) + " is too large");
        if (ec != std::errc{} || end != t.data() + t.size())
            fail(line, "expected an integer for " + what + ", got " + quoted(token));
        return value;
    }

    void parseControls(std::string_view text, int line) {
        const std::vector<std::string_view> w = words(text, true);
        for (size_t k = 0; k < w.size(); k += 2) {
            const std::string name = lower(w[k]);
            static const std::vector<std::string> known = {"eps",  "maxu", "maxo", "mino", "row", "col",
                                                           "encl", "emit", "out",  "list", "prjd"};
            if (std::find(known.begin(), known.end(), name) == known.end())
                fail(line, "unknown control " + quoted(w[k]) +
                               " (View3D's controls: eps, maxU, maxO, minO, row, col, encl, emit, out, list, prjD)");
            if (k + 1 >= w.size()) fail(line, "control " + quoted(w[k]) + " has no value (write " + name + "=VALUE)");
            const std::string_view v = w[k + 1];
            Vs3Controls& c = model_.controls;
            if (name == "eps") {
                c.eps = parseReal(v, line, "eps");
                if (!(c.eps > 0.0)) fail(line, "eps must be positive, got " + quoted(v));
                if (c.eps < 0.99e-6)
                    warn(line, "eps below 1e-6: View3D warns that its single-precision steps cannot reach it");
                if (c.eps > 1e-2) warn(line, "eps above 1e-2: View3D warns that this convergence limit is loose");
                continue;
            }
            const long long i = parseInteger(v, line, name);
            auto needRange = [&](long long lo, long long hi, const std::string& meaning) {
                if (i < lo || i > hi)
                    fail(line, "control " + name + "=" + std::string(v) + " is out of range: " + meaning);
            };
            if (name == "maxu" || name == "maxo") {
                needRange(0, 1000, "a number of recursion levels");
                // View3D raises these to 4 (getdat.c GetCtrl).
                int value = static_cast<int>(i);
                if (value < 4) {
                    warn(line, name + " below 4 is raised to 4, as View3D does");
                    value = 4;
                }
                (name == "maxu" ? c.maxU : c.maxO) = value;
            } else if (name == "mino") {
                needRange(0, 1000, "a number of recursion levels");
                c.minO = static_cast<int>(i);
            } else if (name == "row" || name == "col") {
                needRange(0, 1000000000, "a surface number (1-based), or 0 for all");
                (name == "row" ? c.row : c.col) = static_cast<int>(i);
                (name == "row" ? rowLine_ : colLine_) = line;
            } else if (name == "encl") {
                c.encl = i != 0;
            } else if (name == "emit") {
                c.emit = i != 0;
            } else if (name == "out") {
                if (i == 2) fail(line, "out=2 names no output format View3D 3.2 can write (0: text, 1: binary)");
                needRange(0, 1, "0 for text, 1 for binary");
                c.out = static_cast<int>(i);
            } else if (name == "list") {
                needRange(0, 3, "0 to 3");
                c.list = static_cast<int>(i);
            } else if (name == "prjd") {
                c.prjD = i != 0;
            }
        }
    }

    void warn(int line, const std::string& message) {
        std::ostringstream s;
        s << source_ << ':' << line << ": " << message;
        model_.warnings.push_back(s.str());
    }

    void parseFormat(std::span<const std::string_view> args, int line) {
        if (formatLine_ > 0) fail(line, "repeated F record (the first is on line " + std::to_string(formatLine_) + ")");
        if (firstGeometryLine_ > 0)
            fail(line, "F record after the geometry: it must come before the first V or surface record (line " +
                           std::to_string(firstGeometryLine_) + ")");
        if (args.size() != 1) fail(line, "F takes one value, the geometry format (3)");
        const std::string f = lower(args[0]);
        if (f == "3a")
            fail(line,
                 "F 3a (View3D's BLAST surface format) is not supported: describe the geometry as F 3 "
                 "(V and S records)");
        if (f != "3")
            fail(line, "unknown geometry format " + quoted(args[0]) + ": View3D reads F 3 (or 3a), formfactor F 3");
        formatLine_ = line;
    }

    void geometry(int line) {
        if (firstGeometryLine_ == 0) firstGeometryLine_ = line;
    }

    void parseVertex(std::span<const std::string_view> args, int line) {
        geometry(line);
        if (args.size() != 4)
            fail(line, "V takes a vertex number and x y z, got " + std::to_string(args.size()) +
                           (args.size() == 1 ? " value" : " values"));
        const long long n = parseInteger(args[0], line, "the vertex number");
        const long long expected = static_cast<long long>(model_.vertices.size()) + 1;
        if (n != expected)
            fail(line, "vertex number " + std::to_string(n) + " is out of sequence: expected " +
                           std::to_string(expected) + " (vertices are numbered 1, 2, ... in order)");
        const Vec3 p{parseReal(args[1], line, "x"), parseReal(args[2], line, "y"), parseReal(args[3], line, "z")};
        model_.vertices.push_back(p);
        builder_.addVertex(p, line);
    }

    void parseSurface(Vs3Type type, std::span<const std::string_view> args, int line) {
        geometry(line);
        const bool obstruction = type == Vs3Type::Obstruction;
        const char letter = vs3TypeLetter(type);
        const std::string usage = std::string(1, letter) + (obstruction ? " takes n v1 v2 v3 v4 [base cmb emit name]"
                                                                        : " takes n v1 v2 v3 v4 base cmb emit name");
        if (args.size() < 5 || (!obstruction && args.size() < 9) ||
            (obstruction && args.size() != 5 && args.size() < 9)) {
            fail(line, usage + ", got " + std::to_string(args.size()) + (args.size() == 1 ? " value" : " values") +
                           (args.size() == 8 ? " (the name is missing)" : ""));
        }
        if (args.size() > 9)
            fail(line, "unexpected " + quoted(args[9]) +
                           " after the surface name (a name is one word; comments start with ! or /)");
        const long long n = parseInteger(args[0], line, "the surface number");
        const long long expected = static_cast<long long>(model_.surfaces.size()) + 1;
        if (n != expected)
            fail(line, "surface number " + std::to_string(n) + " is out of sequence: expected " +
                           std::to_string(expected) + " (surfaces are numbered 1, 2, ... in order)");
        if (!obstruction && firstObstructionLine_ > 0)
            fail(line, typeName(type) + " " + std::to_string(n) + " follows an obstruction surface (line " +
                           std::to_string(firstObstructionLine_) +
                           "): View3D needs every O surface after all S, M and N surfaces");
        if (obstruction && firstObstructionLine_ == 0) firstObstructionLine_ = line;

        std::vector<int> ids;
        const long long defined = static_cast<long long>(model_.vertices.size());
        for (int k = 0; k < 4; ++k) {
            std::string what = "v";  // piecewise: GCC 12's false -Wrestrict on "literal" + std::string
            what += std::to_string(k + 1);
            const long long v = parseInteger(args[size_t(k + 1)], line, what);
            if (v == 0 && k == 3) break;  // a triangle
            if (v < 1)
                fail(line, what + " = " + std::to_string(v) +
                               " is not a vertex number (vertices count from 1; only v4 " +
                               "may be 0, for a triangle)");
            if (v > defined)
                fail(line, what + " = " + std::to_string(v) + " is out of range: " + std::to_string(defined) +
                               (defined == 1 ? " vertex" : " vertices") + " defined so far");
            ids.push_back(static_cast<int>(v - 1));
        }
        Vs3Surface s;
        s.type = type;
        s.line = line;
        if (args.size() >= 9) {
            const long long base = parseInteger(args[5], line, "base");
            const long long cmb = parseInteger(args[6], line, "cmb");
            s.emit = parseReal(args[7], line, "emit");
            s.name = std::string(args[8]);
            if (base < 0) fail(line, "base " + std::to_string(base) + " is negative (0: no base surface)");
            if (cmb < 0) fail(line, "cmb " + std::to_string(cmb) + " is negative (0: not combined)");
            if (base > 1000000000 || cmb > 1000000000) fail(line, "base or cmb is out of range");
            s.base = static_cast<int>(base);
            s.cmb = static_cast<int>(cmb);
        } else {
            s.name = "obstruction" + std::to_string(n);
        }
        checkLinks(s, static_cast<int>(n), line);

        std::vector<Vec3> polygon;
        for (const int id : ids) polygon.push_back(model_.vertices[size_t(id)]);
        validatePolygon(polygon, source_, line);
        if (const int k = findReflexVertex(polygon); k >= 0)
            fail(line, "non-convex quadrilateral: the interior angle at v" + std::to_string(k + 1) + " (vertex " +
                           std::to_string(ids[size_t(k)] + 1) +
                           ") exceeds 180 degrees; View3D needs convex quadrilaterals (split it into triangles "
                           "combined with cmb)");
        builder_.addPatch(ids, builder_.surface(s.name), line, obstruction);
        model_.surfaces.push_back(s);
    }

    // base and cmb against what is known at surface n (the later O surfaces a base may name are checked
    // in finish()).
    void checkLinks(const Vs3Surface& s, int n, int line) const {
        const std::string self = typeName(s.type) + " " + std::to_string(n);
        if (s.type == Vs3Type::Obstruction) {
            if (s.base != 0 || s.cmb != 0)
                fail(line, self + " has base " + std::to_string(s.base) + " and cmb " + std::to_string(s.cmb) +
                               ": an obstruction surface takes neither (View3D ignores both; write 0 0)");
            return;
        }
        const bool mask = s.type == Vs3Type::Mask || s.type == Vs3Type::Null;
        if (mask && s.base == 0)
            fail(line, self + " needs a base: the earlier surface it " +
                           (s.type == Vs3Type::Mask ? "masks" : "removes area from"));
        if (s.base == n) fail(line, self + " names itself as its base");
        if (s.base != 0 && s.base < n) {
            const Vs3Surface& b = model_.surfaces[size_t(s.base - 1)];
            if (b.type != Vs3Type::Surface)
                fail(line, "base " + std::to_string(s.base) + " of " + self + " is a " + typeName(b.type) +
                               "; a base must be an S surface (or, for a subsurface, an O surface)");
            if (mask && b.base != 0)
                fail(line, "base " + std::to_string(s.base) + " of " + self +
                               " is itself a subsurface: masks and nulls on subsurfaces are not supported (View3D "
                               "3.2's post-processing gets their areas and factors wrong)");
        }
        if (s.base > n && mask)
            fail(line, "base " + std::to_string(s.base) + " of " + self + " must be an earlier surface");
        if (s.cmb != 0) {
            if (mask) fail(line, self + " cannot be combined: View3D combines only S surfaces");
            if (s.cmb >= n)
                fail(line, "cmb " + std::to_string(s.cmb) + " of " + self +
                               " must name an earlier surface (pieces are combined into the first one)");
            const Vs3Surface& c = model_.surfaces[size_t(s.cmb - 1)];
            if (c.type != Vs3Type::Surface)
                fail(line, "cmb " + std::to_string(s.cmb) + " of " + self + " names a " + typeName(c.type) +
                               "; only S surfaces combine");
            if (c.cmb != 0)
                fail(line, "cmb " + std::to_string(s.cmb) + " of " + self + " is itself combined into surface " +
                               std::to_string(c.cmb) + ": combine every piece into the same first surface (View3D " +
                               "forbids chains)");
        }
    }

    // TestSubSrf: in the plane of the base, facing its way (masks and nulls the other way), inside it.
    void checkSubsurface(const Scene& scene, size_t k) const {
        const Vs3Surface& s = model_.surfaces[k];
        const size_t b = size_t(s.base - 1);
        const Patch& sub = scene.patches[k];
        const Patch& base = scene.patches[b];
        const std::string self = typeName(s.type) + " " + std::to_string(k + 1);
        const std::string ofBase = " of its base " + std::to_string(b + 1);
        const double tolerance = kCoplanarTolerance * sub.radius;
        for (size_t v = 0; v < sub.vertices.size(); ++v) {
            const double d = dot(sub.vertices[v] - base.centroid, base.normal);
            if (std::abs(d) > tolerance) {
                std::ostringstream m;
                m << self << " is not in the plane" << ofBase << ": its vertex " << sub.vertexIds[v] + 1 << " is "
                  << std::abs(d) << " from it (tolerance " << tolerance << ")";
                fail(s.line, m.str());
            }
        }
        const double c = dot(sub.normal, base.normal);
        if (s.type == Vs3Type::Surface && c < kFacingCosine)
            fail(s.line, self + " must face the same way as its base " + std::to_string(b + 1) +
                             " (vertices counter-clockwise seen from the same side)");
        if (s.type != Vs3Type::Surface && c > -kFacingCosine)
            fail(s.line, self + " must face the opposite way to its base " + std::to_string(b + 1) +
                             " (a mask or null faces its base)");
        const double inside = kEnclosureTolerance * std::sqrt(sub.area);
        const size_t nb = base.vertices.size();
        for (size_t e = 0; e < nb; ++e) {
            const Vec3& a = base.vertices[e];
            const Vec3 edge = base.vertices[(e + 1) % nb] - a;
            const Vec3 inward = glm::normalize(cross(base.normal, edge));
            for (size_t v = 0; v < sub.vertices.size(); ++v) {
                if (dot(sub.vertices[v] - a, inward) < -inside) {
                    fail(s.line, self + " is not inside its base " + std::to_string(b + 1) + ": its vertex " +
                                     std::to_string(sub.vertexIds[v] + 1) +
                                     " lies outside the base's edge from vertex " +
                                     std::to_string(base.vertexIds[e] + 1) + " to vertex " +
                                     std::to_string(base.vertexIds[(e + 1) % nb] + 1));
                }
            }
        }
    }

    Vs3Model finish() {
        const int total = static_cast<int>(model_.surfaces.size());
        if (total == 0) fail(0, "no surfaces: a .vs3 file needs S (or M, N, O) records");
        int radiating = 0;
        for (const Vs3Surface& s : model_.surfaces) radiating += s.type != Vs3Type::Obstruction;
        if (radiating == 0) fail(0, "no radiating surfaces: only O (obstruction) records");
        for (int k = 0; k < total; ++k) {
            const Vs3Surface& s = model_.surfaces[size_t(k)];
            if (s.base > k + 1) {  // a later surface: only an O surface may be a base from behind
                if (s.base > total)
                    fail(s.line, "base " + std::to_string(s.base) + " of surface " + std::to_string(k + 1) +
                                     " does not exist (" + std::to_string(total) + " surfaces)");
                if (model_.surfaces[size_t(s.base - 1)].type != Vs3Type::Obstruction)
                    fail(s.line, "base " + std::to_string(s.base) + " of surface " + std::to_string(k + 1) +
                                     " is a later surface: a subsurface follows its base (only an O surface, "
                                     "which comes last, may be the base of an earlier one)");
            }
        }
        const Vs3Controls& c = model_.controls;
        if (c.col != 0 && c.row == 0) fail(colLine_, "col is set without row: View3D needs row to pick a single entry");
        if (c.row > radiating)
            fail(rowLine_, "row=" + std::to_string(c.row) + " is beyond the " + std::to_string(radiating) +
                               " radiating surfaces");
        if (c.col > radiating)
            fail(colLine_, "col=" + std::to_string(c.col) + " is beyond the " + std::to_string(radiating) +
                               " radiating surfaces");
        model_.scene = builder_.build();
        for (size_t k = 0; k < model_.surfaces.size(); ++k)
            if (model_.surfaces[k].base != 0) checkSubsurface(model_.scene, k);
        return std::move(model_);
    }

    std::string source_;
    SceneBuilder builder_;
    Vs3Model model_;
    int formatLine_ = 0;
    int firstGeometryLine_ = 0;
    int firstObstructionLine_ = 0;
    int rowLine_ = 0;
    int colLine_ = 0;
};

}  // namespace

Vs3Model parseVs3(std::istream& in, const std::string& source, const ReadOptions& options) {
    return Vs3Parser(source, options).parse(in);
}

Vs3Model readVs3(const std::string& path, const ReadOptions& options) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "cannot open file: it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
    return parseVs3(in, path, options);
}

}  // namespace ff
