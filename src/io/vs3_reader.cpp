// View3D .vs3 reader (formats F 3 and F 3a). Source: View3D 3.2 manual (Walton 2002;
// doc/view3d-manual.tex of jasondegraw/View3D) for the records and their meaning, NREL/View3D-3.2
// src/getdat.c for how View3D reads them (CountVS3D, GetVS3D, GetVS3Da, GetSrfD) and the checks it makes
// (sequence numbers, base and cmb rules, TestSubSrf's coplanarity, facing and enclosure tests and their
// tolerances), src/misc.c for its word reader (io/vs3_words.h). Differs from View3D in reading in one
// pass after a pre-pass for F only (View3D's count pass also reads T and C, which is the same unless a
// record's fields run onto a line that starts with one of those letters), and where io/vs3_reader.h
// says so; every error names file:line.
#include "io/vs3_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <iterator>
#include <optional>
#include <sstream>
#include <string_view>

#include "core/error.h"
#include "core/message_text.h"
#include "core/polygon.h"
#include "core/validate.h"
#include "io/file_io.h"
#include "io/vs3_blast.h"
#include "io/vs3_controls.h"
#include "io/vs3_words.h"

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

enum class Format { F3, F3a };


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

std::string joined(const std::vector<Vs3Word>& words) {
    std::string out;
    for (const Vs3Word& w : words) {
        if (!out.empty()) out.push_back(' ');
        out.append(w.text);
    }
    return out;
}

char upper(char c) {
    return static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
}

// One record being read: its first line, how to name it in messages, what it takes.
struct Record {
    std::string self;  // "S 3", "V 12"
    // What the record takes ("n v1 v2 v3 v4 base cmb emit name"), for usage(): composed only for an error.
    const char* takes = "";
    int line = 0;
    bool continued = false;  // a field came from a later line (warned once)
    // "S takes n v1 v2 v3 v4 base cmb emit name"
    std::string usage() const { return self.substr(0, 1) + " takes " + takes; }
};

class Vs3Parser {
public:
    Vs3Parser(const std::string& source, const ReadOptions& options)
        : source_(source), strictPlanarity_(options.strictPlanarity), builder_(source) {
        builder_.setStrictPlanarity(options.strictPlanarity);
    }

    Vs3Model parse(std::istream& in) {
        const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        if (in.bad()) throw InputError(source_, 0, "cannot read file");
        return parse(text);
    }

    Vs3Model parse(const std::string& text) {
        format_ = findFormat(text);
        Vs3Words words(text);
        while (const std::optional<Vs3Word> key = words.nextLine())
            if (!parseRecord(words, *key)) break;
        return finish();
    }

private:
    [[noreturn]] void fail(int line, const std::string& message) const { throw InputError(source_, line, message); }
    void warn(int line, const std::string& message) { builder_.warn(line, message); }

    // CountVS3D's reading of F: the first word of any line, the last F record for the whole file.
    Format findFormat(const std::string& text) {
        Vs3Words words(text);
        Format format = Format::F3;
        int formatLine = 0;
        std::string written;
        while (const std::optional<Vs3Word> key = words.nextLine()) {
            const char letter = upper(key->text[0]);
            if (letter == 'E') break;
            if (letter != 'F') continue;
            const std::optional<Vs3Word> value = words.next();
            // "F3": View3D reads the F and takes the next word for the format.
            const std::string hint = key->text.size() > 1 ? " (the record word " + inQuotes(key->text) +
                                                                " counts as F alone: write 'F 3' or 'F 3a')"
                                                          : std::string();
            if (!value) fail(key->line, "F record without its value, the geometry format (3 or 3a)" + hint);
            const std::string f = lower(value->text);
            if (f != "3" && f != "3a")
                fail(value->line,
                     "unknown geometry format " + inQuotes(value->text) + ": View3D reads F 3 and F 3a" + hint);
            const Format now = f == "3" ? Format::F3 : Format::F3a;
            if (formatLine > 0 && now != format)
                warn(key->line, "F " + std::string(value->text) + " after F " + written + " on line " +
                                    std::to_string(formatLine) +
                                    ": the last F record decides the format of the whole file, as in View3D");
            format = now;
            formatLine = key->line;
            written = std::string(value->text);
        }
        return format;
    }

    // False at the end of data.
    bool parseRecord(Vs3Words& words, const Vs3Word& key) {
        const char letter = upper(key.text[0]);
        if (letter == 'E') return false;  // "E", "End of data"
        glued_.clear();
        if (key.text.size() > 1 && std::string_view("TCFVSMNOX").find(letter) != std::string_view::npos &&
            std::any_of(key.text.begin() + 1, key.text.end(), [](char c) { return std::isdigit(uchar(c)); })) {
            glued_ = " (the record word " + inQuotes(key.text) + " counts as " + std::string(1, letter) +
                     " alone: View3D reads only its first letter)";
            warn(key.line, "record word " + inQuotes(key.text) + " is read as " + std::string(1, letter) +
                               ", as View3D reads only a record word's first letter");
        }
        switch (letter) {
            case 'T': {
                std::string_view t = words.restOfLine();
                while (!t.empty() && std::isspace(uchar(t.front()))) t.remove_prefix(1);
                while (!t.empty() && std::isspace(uchar(t.back()))) t.remove_suffix(1);
                model_.title = std::string(t);
                return true;
            }
            case 'C':
                readVs3Controls(words.restOfLine(), key.line, source_, model_.controls, controlState_,
                                [&](const std::string& m) { warn(key.line, m); });
                return true;
            case 'F':
                words.next();  // the format, read by findFormat
                ignoreRest(words, [] { return "the F record"; });
                return true;
            case 'X':
                words.restOfLine();  // coordinate transformation: View3D's reader skips it too
                return true;
            case 'V':
                if (format_ == Format::F3a) {
                    warn(key.line,
                         "V record ignored: an F 3a file gives each surface's corners (View3D ignores "
                         "V records there too)");
                    words.restOfLine();
                } else {
                    parseVertex(words, key);
                }
                return true;
            case 'S':
            case 'M':
            case 'N':
            case 'O': {
                const Vs3Type type = letter == 'S'   ? Vs3Type::Surface
                                     : letter == 'M' ? Vs3Type::Mask
                                     : letter == 'N' ? Vs3Type::Null
                                                     : Vs3Type::Obstruction;
                parseSurface(type, words, key);
                return true;
            }
            default:
                warn(key.line, "unknown record " + inQuotes(key.text) +
                                   ": line skipped, as View3D skips it (records start with T, C, F, V, S, M, N, "
                                   "O, X, E or *; comments with ! or /)");
                words.restOfLine();
                return true;
        }
    }

    static unsigned char uchar(char c) { return static_cast<unsigned char>(c); }

    // View3D reads nothing more on the line where a record ends.
    // Warns of words left on the line after the record; `after` names what they follow (called only then).
    template <class After>
    void ignoreRest(Vs3Words& words, After&& after) {
        const std::vector<Vs3Word> rest = words.restOfLineWords();
        if (rest.empty()) return;
        warn(rest.front().line, inQuotes(joined(rest)) + " after " + std::string(after()) +
                                    " ignored, as View3D ignores it (comments start with ! or /)");
    }

    // The next field of a record, on its line or a later one (View3D's NxtWord flag 0).
    Vs3Word field(Vs3Words& words, Record& r, std::string_view what, bool warnContinued = true) {
        const std::optional<Vs3Word> w = words.next();
        if (!w) fail(r.line, r.usage() + ": the data ends before " + std::string(what) + glued_);
        if (w->line != r.line && warnContinued && !r.continued) {
            warn(w->line, r.self + " continues on this line, as View3D reads a record's fields across lines");
            r.continued = true;
        }
        return *w;
    }

    double real(const Vs3Word& w, std::string_view what) const { return vs3Real(w.text, what, source_, w.line); }
    long long integer(const Vs3Word& w, std::string_view what) const {
        return vs3Integer(w.text, what, source_, w.line);
    }

    void parseVertex(Vs3Words& words, const Vs3Word& key) {
        const long long expected = static_cast<long long>(model_.vertices.size()) + 1;
        Record r{"V " + std::to_string(expected), "a vertex number and x y z", key.line};
        const long long n = integer(field(words, r, "the vertex number"), "the vertex number");
        if (n != expected)
            fail(key.line, "vertex number " + std::to_string(n) + " is out of sequence: expected " +
                               std::to_string(expected) + " (vertices are numbered 1, 2, ... in order)" + glued_);
        Vec3 p;
        for (int k = 0; k < 3; ++k) {
            const std::string what(1, char('x' + k));
            p[k] = real(field(words, r, what), what);
        }
        ignoreRest(words, [&] { return r.self; });
        addVertex(p, key.line);
    }

    void addVertex(const Vec3& p, int line) {
        model_.vertices.push_back(p);
        builder_.addVertex(p, line);
    }

    void parseSurface(Vs3Type type, Vs3Words& words, const Vs3Word& key) {
        const bool obstruction = type == Vs3Type::Obstruction;
        const bool blast = format_ == Format::F3a;
        const char letter = vs3TypeLetter(type);
        const long long expected = static_cast<long long>(model_.surfaces.size()) + 1;
        Record r{std::string(1, letter) + " " + std::to_string(expected),
                 blast ? (obstruction ? "n shape, then x y z azimuth tilt and the shape's dimensions"
                                      : "n shape base cmb emit name, then x y z azimuth tilt and the shape's "
                                        "dimensions")
                       : (obstruction ? "n v1 v2 v3 v4 [base cmb emit name]" : "n v1 v2 v3 v4 base cmb emit name"),
                 key.line};
        const long long n = integer(field(words, r, "the surface number", !blast), "the surface number");
        if (n != expected)
            fail(key.line, "surface number " + std::to_string(n) + " is out of sequence: expected " +
                               std::to_string(expected) + " (surfaces are numbered 1, 2, ... in order)" + glued_);
        if (!obstruction && firstObstructionLine_ > 0)
            fail(key.line, typeName(type) + " " + std::to_string(n) + " follows an obstruction surface (line " +
                               std::to_string(firstObstructionLine_) +
                               "): View3D needs every O surface after all S, M and N surfaces");
        if (obstruction && firstObstructionLine_ == 0) firstObstructionLine_ = key.line;

        Vs3Surface s;
        s.type = type;
        s.line = key.line;
        std::vector<int> ids;
        char shape = 0;
        if (blast) {
            const Vs3Word w = field(words, r, "the shape (R, T or Q)", false);
            shape = upper(w.text[0]);
            if (shape != 'R' && shape != 'T' && shape != 'Q')
                fail(w.line, "unknown shape " + inQuotes(w.text) + " of " + r.self +
                                 ": F 3a surfaces are R (rectangle), T (triangle) or Q (quadrilateral)");
        } else {
            ids = vertexIds(words, r);
        }
        if (obstruction)
            obstructionTail(words, s, static_cast<int>(n));
        else
            surfaceData(words, r, s, blast);
        if (blast) ids = readBlastGeometry(words, r, shape);
        addSurface(s, ids, static_cast<int>(n));
    }

    // F 3: v1 v2 v3 v4 as 0-based vertex ids (v4 = 0: a triangle).
    std::vector<int> vertexIds(Vs3Words& words, Record& r) {
        std::vector<int> ids;
        ids.reserve(4);
        const long long defined = static_cast<long long>(model_.vertices.size());
        for (int k = 0; k < 4; ++k) {
            std::string what = "v";  // piecewise: GCC 12's false -Wrestrict on "literal" + std::string
            what += std::to_string(k + 1);
            const Vs3Word w = field(words, r, what);
            const long long v = integer(w, what);
            if (v == 0 && k == 3) break;  // a triangle
            if (v < 1)
                fail(w.line, what + " = " + std::to_string(v) +
                                 " is not a vertex number (vertices count from 1; only v4 may be 0, for a triangle)");
            if (v > defined)
                fail(w.line, what + " = " + std::to_string(v) + " is out of range: " + std::to_string(defined) +
                                 (defined == 1 ? " vertex" : " vertices") + " defined so far");
            ids.push_back(static_cast<int>(v - 1));
        }
        return ids;
    }

    // base cmb emit name of an S, M or N surface (GetSrfD).
    void surfaceData(Vs3Words& words, Record& r, Vs3Surface& s, bool blast) {
        const long long base = integer(field(words, r, "base", !blast), "base");
        const long long cmb = integer(field(words, r, "cmb", !blast), "cmb");
        s.emit = real(field(words, r, "emit", !blast), "emit");
        if (base < 0) fail(r.line, "base " + std::to_string(base) + " is negative (0: no base surface)");
        if (cmb < 0) fail(r.line, "cmb " + std::to_string(cmb) + " is negative (0: not combined)");
        if (base > 1000000000 || cmb > 1000000000) fail(r.line, "base or cmb is out of range");
        s.base = static_cast<int>(base);
        s.cmb = static_cast<int>(cmb);
        s.name = name(words, r, blast);
        ignoreRest(words, [&] { return "the name of " + r.self + " (a name is one word)"; });
    }

    // The name: the next word, unless the data ends first or the name would be the first word of a
    // line that starts a record (a single letter, or E...: View3D would take "End" for the name).
    std::string name(Vs3Words& words, Record& r, bool blast) {
        const std::string fallback = "surface" + std::to_string(model_.surfaces.size() + 1);
        const std::optional<Vs3Word> next = words.peek();
        const bool startsRecord =
            next && next->line != words.line() && (next->text.size() == 1 || upper(next->text[0]) == 'E');
        if (!next || startsRecord || (blast && next->line != words.line())) {
            warn(r.line, r.self + " has no name" +
                             (next ? " (View3D would read the next line's " + inQuotes(next->text) + " as its name)"
                                   : std::string()) +
                             ": named " + inQuotes(fallback));
            return fallback;
        }
        return std::string(field(words, r, "the name").text);
    }

    // An O record's optional "base cmb emit name" on its own line: View3D reads none of it.
    void obstructionTail(Vs3Words& words, Vs3Surface& s, int n) {
        s.name = "obstruction" + std::to_string(n);
        const std::vector<Vs3Word> rest = words.restOfLineWords();
        if (rest.empty()) return;
        const std::optional<double> base = tryVs3Real(rest[0].text);
        const std::optional<double> cmb = rest.size() == 4 ? tryVs3Real(rest[1].text) : std::nullopt;
        const std::optional<double> emit = rest.size() == 4 ? tryVs3Real(rest[2].text) : std::nullopt;
        if (rest.size() != 4 || !base || !cmb || !emit) {
            warn(rest.front().line, inQuotes(joined(rest)) + " after O " + std::to_string(n) +
                                        " ignored: View3D reads no more of an O record (an optional tail is "
                                        "base cmb emit name)");
            return;
        }
        if (*base != 0.0 || *cmb != 0.0)
            warn(rest.front().line, "base " + std::string(rest[0].text) + " and cmb " + std::string(rest[1].text) +
                                        " of obstruction surface " + std::to_string(n) +
                                        " ignored, as View3D ignores them");
        s.emit = *emit;
        s.name = std::string(rest[3].text);
    }

    // F 3a: the surface's plane and shape from the next line on (GetVS3Da), as new vertices
    // (io/vs3_blast.h).
    std::vector<int> readBlastGeometry(Vs3Words& words, Record& r, char shape) {
        const std::optional<Vs3Word> first = words.nextLine();
        if (!first) fail(r.line, r.usage() + ": the data ends before the surface's x y z" + glued_);
        const Vec3 origin{real(*first, "x"), real(field(words, r, "y", false), "y"),
                          real(field(words, r, "z", false), "z")};
        const double azimuth = real(field(words, r, "the azimuth", false), "the azimuth");
        const double tilt = real(field(words, r, "the tilt", false), "the tilt");
        std::vector<BlastPoint> plane;
        if (shape == 'R') {
            const double w = real(field(words, r, "the width", false), "the width");
            plane = blastRectangle(w, real(field(words, r, "the height", false), "the height"));
        } else {
            for (int k = 0; k < (shape == 'T' ? 3 : 4); ++k) {
                const std::string u = "x" + std::to_string(k + 1), v = "y" + std::to_string(k + 1);
                const double pu = real(field(words, r, u, false), u);
                plane.push_back({pu, real(field(words, r, v, false), v)});
            }
        }
        ignoreRest(words, [&] { return "the geometry of " + r.self; });
        std::vector<int> ids;
        for (const Vec3& p : blastCorners(origin, azimuth, tilt, plane)) {
            ids.push_back(static_cast<int>(model_.vertices.size()));
            addVertex(p, r.line);
        }
        return ids;
    }

    void addSurface(const Vs3Surface& s, const std::vector<int>& ids, int n) {
        checkLinks(s, n, s.line);
        std::vector<Vec3> polygon;
        polygon.reserve(ids.size());
        for (const int id : ids) polygon.push_back(model_.vertices[size_t(id)]);
        // The checks see what the scene will hold: a non-planar polygon projected (SceneBuilder::build
        // projects it again and warns with the distance), unless planarity is strict.
        if (!strictPlanarity_ && !measurePlanarity(polygon).planar() && length(areaVector(polygon)) > 0.0)
            polygon = projectOntoBestFitPlane(polygon);
        validatePolygon(polygon, source_, s.line);
        if (const int k = findReflexVertex(polygon); k >= 0)
            fail(s.line, "non-convex quadrilateral: the interior angle at v" + std::to_string(k + 1) + " (vertex " +
                             std::to_string(ids[size_t(k)] + 1) +
                             ") exceeds 180 degrees; View3D needs convex quadrilaterals (split it into triangles "
                             "combined with cmb)");
        builder_.addPatch(ids, builder_.surface(s.name), s.line, s.type == Vs3Type::Obstruction);
        model_.surfaces.push_back(s);
        ids_.push_back(ids);
    }

    // base and cmb against what is known at surface n (the later O surfaces a base may name are checked
    // in finish()).
    void checkLinks(const Vs3Surface& s, int n, int line) const {
        const std::string self = typeName(s.type) + " " + std::to_string(n);
        if (s.type == Vs3Type::Obstruction) return;  // base and cmb were dropped (View3D never reads them)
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
        // Vertex numbers as written: projection gives moved vertices new scene ids.
        auto written = [&](size_t surface, size_t v) { return std::to_string(ids_[surface][v] + 1); };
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
                m << self << " is not in the plane" << ofBase << ": its vertex " << written(k, v) << " is "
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
                                     written(k, v) + " lies outside the base's edge from vertex " + written(b, e) +
                                     " to vertex " + written(b, (e + 1) % nb));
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
        const int rowLine = controlState_.rowLine, colLine = controlState_.colLine;
        if (c.col != 0 && c.row == 0) fail(colLine, "col is set without row: View3D needs row to pick a single entry");
        if (c.row > radiating)
            fail(rowLine, "row=" + std::to_string(c.row) + " is beyond the " + std::to_string(radiating) +
                              " radiating surfaces");
        if (c.col > radiating)
            fail(colLine, "col=" + std::to_string(c.col) + " is beyond the " + std::to_string(radiating) +
                              " radiating surfaces");
        // A subsurface's base, as the file states it (core/coincidence.h then takes it as given). Masks
        // and nulls face their base: the scene finds them as its twins.
        for (size_t k = 0; k < model_.surfaces.size(); ++k)
            if (model_.surfaces[k].type == Vs3Type::Surface && model_.surfaces[k].base != 0)
                builder_.setBase(k, size_t(model_.surfaces[k].base - 1));
        model_.scene = builder_.build();
        // Vertices that projection moved were appended to the scene's: the model lists them too.
        for (size_t k = model_.vertices.size(); k < model_.scene.vertices.size(); ++k)
            model_.vertices.push_back(model_.scene.origin + model_.scene.vertices[k]);
        for (size_t k = 0; k < model_.surfaces.size(); ++k)
            if (model_.surfaces[k].base != 0) checkSubsurface(model_.scene, k);
        return std::move(model_);
    }

    std::string source_;
    bool strictPlanarity_ = false;
    SceneBuilder builder_;
    Vs3Model model_;
    Format format_ = Format::F3;
    Vs3ControlState controlState_;
    std::vector<std::vector<int>> ids_;  // per surface: its vertices as written (0-based V numbers)
    std::string glued_;                  // the current record's hint when its word was glued to a number
    int firstObstructionLine_ = 0;
};

}  // namespace

Vs3Model parseVs3(std::istream& in, const std::string& source, const ReadOptions& options) {
    return Vs3Parser(source, options).parse(in);
}

Vs3Model readVs3(const std::string& path, const ReadOptions& options) {
    return Vs3Parser(path, options).parse(readWholeFile(path));
}

}  // namespace ff
