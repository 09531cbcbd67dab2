// Wavefront OBJ, after the format's appendix B1 of the Advanced Visualizer manual (polygonal subset).
// Differs from lenient readers (tinyobjloader and most exporters' importers) in refusing what it does
// not understand: an unknown keyword or free-form geometry is an error, not a skipped line, because a
// silently missing surface changes every form factor in the enclosure.
#include "io/obj_reader.h"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/message_text.h"

namespace ff {
namespace {

constexpr std::array kIgnoredKeywords = {"vn", "vt", "vp", "s", "mtllib", "l", "p",
                                         // Render and display attributes: they do not change the geometry.
                                         "lod", "bevel", "c_interp", "d_interp", "usemap", "maplib",
                                         "shadow_obj", "trace_obj", "mg"};
constexpr std::array kFreeFormKeywords = {"cstype", "deg",  "bmat", "step", "curv", "curv2", "surf",
                                          "parm",   "trim", "hole", "scrv", "sp",   "end",   "con"};

template <size_t N>
bool contains(const std::array<const char*, N>& list, std::string_view word) {
    for (const char* w : list)
        if (word == w) return true;
    return false;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::vector<std::string_view> tokenize(std::string_view s) {
    std::vector<std::string_view> tokens;
    size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && isSpace(s[i])) ++i;
        const size_t start = i;
        while (i < s.size() && !isSpace(s[i])) ++i;
        if (i > start) tokens.push_back(s.substr(start, i - start));
    }
    return tokens;
}


class ObjParser {
public:
    ObjParser(const std::string& source, const ReadOptions& options) : source_(source), builder_(source) {
        builder_.setStrictPlanarity(options.strictPlanarity);
    }

    Scene parse(std::istream& in) {
        std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        if (in.bad()) throw InputError(source_, 0, "cannot read file");
        std::string_view rest = text;
        if (rest.starts_with("\xEF\xBB\xBF")) rest.remove_prefix(3);  // UTF-8 byte-order mark

        int lineNo = 0;
        std::string statement;
        int statementLine = 0;
        while (!rest.empty()) {
            const size_t eol = rest.find('\n');
            std::string_view line = rest.substr(0, eol);
            rest = eol == std::string_view::npos ? std::string_view{} : rest.substr(eol + 1);
            ++lineNo;
            while (!line.empty() && isSpace(line.back())) line.remove_suffix(1);  // CR, trailing blanks
            if (statement.empty()) statementLine = lineNo;
            if (!line.empty() && line.back() == '\\') {  // continues on the next line
                line.remove_suffix(1);
                statement.append(line).push_back(' ');
                continue;
            }
            statement.append(line);
            parseStatement(statement, statementLine);
            statement.clear();
        }
        if (!statement.empty()) parseStatement(statement, statementLine);
        addFaces();
        return builder_.build();
    }

private:
    [[noreturn]] void fail(int line, const std::string& message) const {
        throw InputError(source_, line, message);
    }

    void parseStatement(std::string_view s, int line) {
        if (const size_t hash = s.find('#'); hash != std::string_view::npos) s = s.substr(0, hash);
        const std::vector<std::string_view> tokens = tokenize(s);
        if (tokens.empty()) return;
        const std::string_view keyword = tokens[0];
        const std::span<const std::string_view> args(tokens.begin() + 1, tokens.end());
        if (keyword == "v") {
            parseVertex(args, line);
        } else if (keyword == "f") {
            parseFace(args, line);
        } else if (keyword == "o" || keyword == "g") {
            groups_.push_back(joinLabel(args));
            sawGroup_ = true;
        } else if (keyword == "usemtl") {
            materials_.push_back(joinLabel(args));
        } else if (contains(kIgnoredKeywords, keyword)) {
            return;
        } else if (contains(kFreeFormKeywords, keyword)) {
            fail(line, "unsupported OBJ keyword " + inQuotes(keyword) +
                           ": free-form curves and surfaces are not supported, only polygonal faces ('f')");
        } else {
            fail(line, "unknown OBJ keyword " + inQuotes(keyword));
        }
    }

    double parseNumber(std::string_view token, int line) const {
        std::string_view t = token;
        if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);  // from_chars refuses '+'
        double value = 0.0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
        if (end != t.data() + t.size() || ec == std::errc::invalid_argument)
            fail(line, "expected a number, got " + inQuotes(token));
        if (ec == std::errc::result_out_of_range) {
            // from_chars reports underflow and overflow alike; strtod tells them apart.
            const std::string copy(t);
            value = std::strtod(copy.c_str(), nullptr);
            if (!std::isfinite(value)) fail(line, "number " + inQuotes(token) + " is too large for a double");
        }
        if (std::isnan(value)) fail(line, "coordinate " + inQuotes(token) + " is NaN");
        if (std::isinf(value)) fail(line, "coordinate " + inQuotes(token) + " is infinite");
        return value;
    }

    void parseVertex(std::span<const std::string_view> args, int line) {
        if (args.size() < 3) {
            fail(line, "too few coordinates: 'v' needs x y z, got " + std::to_string(args.size()) +
                           (args.size() == 1 ? " number" : " numbers"));
        }
        if (args.size() != 3 && args.size() != 4 && args.size() != 6) {
            fail(line,
                 "'v' takes x y z [w] (or x y z r g b), got " + std::to_string(args.size()) + " numbers");
        }
        Vec3 p;
        for (size_t k = 0; k < 3; ++k) p[static_cast<int>(k)] = parseNumber(args[k], line);
        for (size_t k = 3; k < args.size(); ++k) parseNumber(args[k], line);  // w or colour: checked, unused
        builder_.addVertex(p, line);
    }

    // One `f` entry: i, i/t, i/t/n or i//n. Returns the 0-based vertex id.
    int parseFaceVertex(std::string_view token, int line) const {
        std::array<std::string_view, 3> parts{};
        size_t count = 0;
        size_t start = 0;
        for (;;) {
            const size_t slash = token.find('/', start);
            if (count == 3)
                fail(line, "malformed face vertex " + inQuotes(token) + " (expected i, i/t, i/t/n or i//n)");
            parts[count++] = token.substr(start, slash == std::string_view::npos ? slash : slash - start);
            if (slash == std::string_view::npos) break;
            start = slash + 1;
        }
        // i//n leaves the texture part empty; nothing else may be.
        const bool wellFormed = !parts[0].empty() && (count < 2 || !parts[1].empty() || count == 3) &&
                                (count < 3 || !parts[2].empty());
        if (!wellFormed)
            fail(line, "malformed face vertex " + inQuotes(token) + " (expected i, i/t, i/t/n or i//n)");
        for (size_t k = 1; k < count; ++k) {
            if (!parts[k].empty()) parseIndex(parts[k], token, line);  // syntax only: vt and vn are unused
        }

        const long long index = parseIndex(parts[0], token, line);
        const long long defined = static_cast<long long>(builder_.vertexCount());
        if (index == 0) {
            fail(line,
                 "vertex index 0 in " + inQuotes(token) +
                     " is invalid: OBJ indices start at 1 (negative ones count back from the last vertex)");
        }
        const long long id = index > 0 ? index - 1 : defined + index;
        if (id < 0 || id >= defined) {
            fail(line, "vertex index " + std::to_string(index) + " is out of range (" +
                           std::to_string(defined) + (defined == 1 ? " vertex" : " vertices") +
                           " defined so far)");
        }
        return static_cast<int>(id);
    }

    long long parseIndex(std::string_view part, std::string_view token, int line) const {
        std::string_view t = part;
        if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
        long long value = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
        if (ec == std::errc::result_out_of_range)
            fail(line, "index " + inQuotes(part) + " in face vertex " + inQuotes(token) + " is too large");
        if (ec != std::errc{} || end != t.data() + t.size()) {
            fail(line, "expected an integer index, got " + inQuotes(part) +
                           (part.size() == token.size() ? "" : " in face vertex " + inQuotes(token)));
        }
        return value;
    }

    void parseFace(std::span<const std::string_view> args, int line) {
        if (args.size() < 3) {
            fail(line, "face has " + std::to_string(args.size()) +
                           (args.size() == 1 ? " vertex" : " vertices") + "; at least 3 are needed");
        }
        Face face{{}, line, static_cast<int>(groups_.size()) - 1, static_cast<int>(materials_.size()) - 1};
        face.ids.reserve(args.size());
        for (const std::string_view a : args) face.ids.push_back(parseFaceVertex(a, line));
        faces_.push_back(std::move(face));
    }

    // The whole rest of the line: `g left wall` is one label, "left wall"; no name is "default".
    static std::string joinLabel(std::span<const std::string_view> args) {
        std::string label;
        for (const std::string_view a : args) {
            if (!label.empty()) label += ' ';
            label += a;
        }
        return label.empty() ? "default" : label;
    }

    // Faces wait for the end of the file: whether usemtl names the surfaces depends on whether any o/g
    // statement comes, maybe after the first faces.
    void addFaces() {
        const bool byMaterial = !sawGroup_ && !materials_.empty();
        const std::vector<std::string>& labels = byMaterial ? materials_ : groups_;
        for (const Face& face : faces_) {
            const int label = byMaterial ? face.material : face.group;
            const std::string& name = label < 0 ? kDefaultLabel : labels[static_cast<size_t>(label)];
            builder_.addPatch(face.ids, builder_.surface(name), face.line);
        }
    }

    struct Face {
        std::vector<int> ids;
        int line;
        int group;     // index into groups_ of the o/g label in force; -1: none yet
        int material;  // index into materials_ of the usemtl name in force; -1: none yet
    };
    inline static const std::string kDefaultLabel = "default";

    std::string source_;
    SceneBuilder builder_;
    std::vector<Face> faces_;
    std::vector<std::string> groups_;     // o/g labels in file order
    std::vector<std::string> materials_;  // usemtl names in file order
    bool sawGroup_ = false;
};

}  // namespace

Scene parseObj(std::istream& in, const std::string& source, const ReadOptions& options) {
    return ObjParser(source, options).parse(in);
}

Scene readObj(const std::string& path, const ReadOptions& options) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError(path, 0, "cannot open file: it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
    return parseObj(in, path, options);
}

}  // namespace ff
