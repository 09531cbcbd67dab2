// View3D's output file, text and binary; the layout of NREL/View3D-3.2 src/savevf.c, our numbers
// (shortest round-trip decimals instead of %g / %.6f / %.3f, see the header).
#include "io/view3d_file.h"

#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string_view>

#include "core/error.h"
#include "io/scene_loader.h"

namespace ff {

namespace {

constexpr size_t kHeaderWidth = 30;  // View3D pads its header line to 30 characters

void appendNumber(std::string& out, double v) {
    if (v == 0.0) v = 0.0;  // no "-0"
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

std::string header(const View3DFile& f) {
    std::string h = f.program;
    for (const std::string& part :
         {f.version, std::to_string(f.format), std::to_string(f.encl), std::to_string(f.emit), std::to_string(f.f.n)}) {
        h.push_back(' ');
        h += part;
    }
    if (h.size() < kHeaderWidth) h.append(kHeaderWidth - h.size(), ' ');
    return h;
}

void checkShape(const View3DFile& f) {
    FF_CHECK(f.area.size(), ==, f.f.n);
    FF_CHECK(f.emissivity.size(), ==, f.f.n);
    FF_CHECK(f.decimals, >=, -1);
    FF_CHECK(f.decimals, <=, kMaxDecimals);
}


// v rounded to `decimals` places, trailing zeros dropped ("0.25", "0.000123", "0"): integer
// arithmetic, ~10x faster than to_chars' shortest form, for the factors whose stated error makes
// further digits noise. Falls back to to_chars (fixed) where the scaled value leaves 2^53.
void appendFixed(std::string& out, double v, int decimals) {
    static constexpr uint64_t kPow10[] = {1ULL,
                                          10ULL,
                                          100ULL,
                                          1000ULL,
                                          10000ULL,
                                          100000ULL,
                                          1000000ULL,
                                          10000000ULL,
                                          100000000ULL,
                                          1000000000ULL,
                                          10000000000ULL,
                                          100000000000ULL,
                                          1000000000000ULL,
                                          10000000000000ULL,
                                          100000000000000ULL,
                                          1000000000000000ULL};
    const double scaled = std::abs(v) * static_cast<double>(kPow10[decimals]);
    if (!(scaled < 9.0e15)) {
        char buf[400];
        const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
        out.append(buf, r.ptr);
        return;
    }
    const uint64_t x = static_cast<uint64_t>(std::llround(scaled));
    if (x == 0) {
        out.push_back('0');
        return;
    }
    if (v < 0.0) out.push_back('-');
    const uint64_t whole = x / kPow10[decimals];
    uint64_t fraction = x % kPow10[decimals];
    char buf[24];
    auto r = std::to_chars(buf, buf + sizeof buf, whole);
    out.append(buf, r.ptr);
    if (fraction == 0) return;
    int digits = decimals;
    while (fraction % 10 == 0) {
        fraction /= 10;
        --digits;
    }
    out.push_back('.');
    char* end = buf + digits;
    for (char* c = end; c != buf;) {
        *--c = static_cast<char>('0' + fraction % 10);
        fraction /= 10;
    }
    out.append(buf, end);
}

void appendLine(std::string& out, const double* v, size_t n, int decimals = -1) {
    for (size_t k = 0; k < n; ++k) {
        if (k) out.push_back(' ');
        if (decimals >= 0)
            appendFixed(out, v[k], decimals);
        else
            appendNumber(out, v[k]);
    }
    out.push_back('\n');
}

// Text is handed to the sink in chunks of whole rows of about this size: one buffer, reused, so it is
// touched once (a 1 MiB chunk was 256 first-touch page faults on the 2-core VM, a third of the 384-
// patch cube's write).
constexpr size_t kTextChunk = size_t(64) << 10;

// The text form, row by row into `sink` (whole rows, about kTextChunk at a time).
void writeText(const View3DFile& f, const std::function<void(const std::string&)>& sink) {
    View3DFile text;
    text.program = f.program;
    text.version = f.version;
    text.encl = f.encl;
    text.emit = f.emit;
    text.f.n = f.f.n;
    std::string out;
    // The chunk's room once (a row's worth past it), not by doubling copies.
    out.reserve(kTextChunk + 26 * (f.f.n + 1));
    out += header(text);
    out.push_back('\n');
    appendLine(out, f.area.data(), f.area.size());
    for (size_t i = 0; i < f.f.n; ++i) {
        appendLine(out, f.f.values.data() + i * f.f.n, f.f.n, f.decimals);
        if (out.size() >= kTextChunk) {
            sink(out);
            out.clear();
        }
    }
    appendLine(out, f.emissivity.data(), f.emissivity.size());
    sink(out);
}

std::string binary(const View3DFile& f) {
    static_assert(std::endian::native == std::endian::little, "View3D's binary file is written little-endian");
    std::string h = header(f);
    if (h.size() > kHeaderWidth)
        throw InputError("", 0, "the binary header has room for 30 characters: too many surfaces");
    h += "\r\n";
    std::string out = h;
    auto put = [&out](double v) {
        const float x = static_cast<float>(v);
        char b[4];
        std::memcpy(b, &x, 4);
        out.append(b, 4);
    };
    for (double a : f.area) put(a);
    for (double v : f.f.values) put(v);
    for (double e : f.emissivity) put(e);
    return out;
}

View3DFile parseHeader(const std::string& line, const std::string& path) {
    std::istringstream s(line);
    View3DFile f;
    long long n = -1;
    if (!(s >> f.program >> f.version >> f.format >> f.encl >> f.emit >> n) || n < 0)
        throw InputError(path, 1,
                         "not a View3D output header: expected 'View3D VERSION OUT ENCL EMIT N', got '" + line + "'");
    if (f.format != 0 && f.format != 1)
        throw InputError(path, 1, "unknown View3D output format " + std::to_string(f.format) + " (0 text, 1 binary)");
    if (n > 1000000) throw InputError(path, 1, "implausible surface count " + std::to_string(n));
    f.f = Matrix(static_cast<size_t>(n));
    return f;
}

}  // namespace

std::string formatView3DText(const View3DFile& f) {
    checkShape(f);
    std::string all;
    writeText(f, [&all](const std::string& part) { all += part; });
    return all;
}

void writeView3DFile(const std::string& path, const View3DFile& f) {
    checkShape(f);
    if (f.format == 1) {
        std::string data;
        try {
            data = binary(f);
        } catch (const InputError& e) {
            throw InputError(path, 0, e.message());
        }
        writeFileAtomically(path, data);
    } else {
        writeFileAtomically(path, [&f](std::ostream& out) {
            writeText(f, [&out](const std::string& part) { out.write(part.data(), std::streamsize(part.size())); });
        });
    }
}

View3DFile readView3DFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
    const std::string data{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    const size_t eol = data.find('\n');
    std::string first = data.substr(0, eol);
    if (!first.empty() && first.back() == '\r') first.pop_back();
    View3DFile f = parseHeader(first, path);
    const size_t n = f.f.n;
    f.area.assign(n, 0.0);
    f.emissivity.assign(n, 0.0);
    if (f.format == 1) {
        constexpr size_t kBinaryHeader = 32;
        const size_t need = kBinaryHeader + 4 * (n * n + 2 * n);
        if (data.size() != need)
            throw InputError(path, 0,
                             "binary View3D file of " + std::to_string(n) + " surfaces should have " +
                                 std::to_string(need) + " bytes, has " + std::to_string(data.size()));
        size_t at = kBinaryHeader;
        auto get = [&]() {
            float x;
            std::memcpy(&x, data.data() + at, 4);
            at += 4;
            return static_cast<double>(x);
        };
        for (double& a : f.area) a = get();
        for (double& v : f.f.values) v = get();
        for (double& e : f.emissivity) e = get();
        return f;
    }
    // Text: blank-separated numbers after the header, the line structure checked only for messages.
    const std::string_view rest =
        eol == std::string::npos ? std::string_view{} : std::string_view(data).substr(eol + 1);
    size_t i = 0;
    int line = 2, lastLine = 1;  // lastLine: where the last number was
    auto next = [&](const char* what, size_t index) {
        while (i < rest.size() && (rest[i] == ' ' || rest[i] == '\t' || rest[i] == '\r' || rest[i] == '\n')) {
            if (rest[i] == '\n') ++line;
            ++i;
        }
        if (i >= rest.size())
            throw InputError(path, lastLine, std::string("file ends before ") + what + " " + std::to_string(index + 1));
        lastLine = line;
        const size_t start = i;
        while (i < rest.size() && !(rest[i] == ' ' || rest[i] == '\t' || rest[i] == '\r' || rest[i] == '\n')) ++i;
        std::string_view token = rest.substr(start, i - start);
        if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
        double v = 0.0;
        const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
        if (ec != std::errc{} || end != token.data() + token.size() || !std::isfinite(v))
            throw InputError(path, line,
                             std::string("expected a finite number for ") + what + " " + std::to_string(index + 1) +
                                 ", got '" + std::string(rest.substr(start, i - start)) + "'");
        return v;
    };
    for (size_t k = 0; k < n; ++k) f.area[k] = next("area", k);
    for (size_t k = 0; k < n * n; ++k) f.f.values[k] = next("view factor", k);
    for (size_t k = 0; k < n; ++k) f.emissivity[k] = next("emissivity", k);
    while (i < rest.size() && (rest[i] == ' ' || rest[i] == '\t' || rest[i] == '\r' || rest[i] == '\n')) {
        if (rest[i] == '\n') ++line;
        ++i;
    }
    if (i < rest.size())
        throw InputError(path, line, "unexpected data after the " + std::to_string(n) + " emissivities");
    return f;
}

}  // namespace ff
