// View3D's output file, text and binary; the layout of NREL/View3D-3.2 src/savevf.c, our numbers
// (shortest round-trip decimals instead of %g / %.6f / %.3f, see the header).
#include "io/view3d_file.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <span>
#include <sstream>
#include <string_view>

#include "core/error.h"
#include "io/file_io.h"
#include "io/scene_loader.h"

namespace ff {

namespace {

constexpr size_t kHeaderWidth = 30;  // View3D pads its header line to 30 characters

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

// 10^k, k = 0 .. kMaxDecimals.
constexpr uint64_t kPow10[] = {1ULL,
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

// Longest number either form writes (to_chars' shortest double is 24 characters) and its separator.
constexpr size_t kNumberRoom = 32;

// v rounded to `decimals` places, trailing zeros dropped ("0.25", "0.000123", "0"), written at p
// (kNumberRoom characters); returns the end. Integer arithmetic, ~5x faster than to_chars' shortest
// form (7 ns a factor at 6 places), for the factors whose stated error makes further digits noise;
// the fraction's digits two at a time from a table. Only where |v| 10^decimals < 9e15 (fitsFixed).
bool fitsFixed(double v, int decimals) {
    return std::abs(v) * static_cast<double>(kPow10[decimals]) < 9.0e15;
}

char* fixedChars(char* p, double v, int decimals) {
    static constexpr char kDigitPairs[] =
        "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
        "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
        "8081828384858687888990919293949596979899";
    const uint64_t unit = kPow10[decimals];
    const double scaled = std::abs(v) * static_cast<double>(unit);
    // Rounded half away from zero, as llround: the integer part and the remainder are exact below 2^53.
    uint64_t x = static_cast<uint64_t>(scaled);
    if (scaled - static_cast<double>(x) >= 0.5) ++x;
    if (x == 0) {
        *p = '0';
        return p + 1;
    }
    if (v < 0.0) *p++ = '-';
    uint64_t fraction = x;
    if (x < unit) {  // a factor below 1 needs no division
        *p++ = '0';
    } else {
        const uint64_t whole = x / unit;
        fraction = x - whole * unit;
        p = std::to_chars(p, p + 24, whole).ptr;
        if (fraction == 0) return p;
    }
    // Every one of the fraction's digits, two at a time from the right, then its trailing zeros
    // dropped by looking at the characters (the fraction is not 0: a digit stops it before the point).
    *p = '.';
    char* const end = p + 1 + decimals;
    char* c = end;
    int d = decimals;
    for (; d >= 2; d -= 2) {
        c -= 2;
        std::memcpy(c, kDigitPairs + size_t(fraction % 100) * 2, 2);
        fraction /= 100;
    }
    if (d == 1) *--c = char('0' + fraction);
    char* last = end;
    while (last[-1] == '0') --last;
    return last;
}

// A line of n numbers, space-separated, appended to out: written in place into room made for the
// widest, then cut to what was written (no append per piece).
void appendLine(std::string& out, const double* v, size_t n, int decimals = -1) {
    const size_t start = out.size();
    out.resize(start + n * kNumberRoom + 1);
    char* p = out.data() + start;
    for (size_t k = 0; k < n; ++k) {
        if (k) *p++ = ' ';
        if (decimals >= 0 && fitsFixed(v[k], decimals)) {
            p = fixedChars(p, v[k], decimals);
        } else if (decimals >= 0) {
            // Past 2^53 (and NaN): to_chars' fixed form, which may be longer than the room.
            char buf[400];
            const auto r = std::to_chars(buf, buf + sizeof buf, v[k], std::chars_format::fixed, decimals);
            const size_t at = size_t(p - out.data()), len = size_t(r.ptr - buf);
            out.resize(out.size() + len);
            p = out.data() + at;
            std::memcpy(p, buf, len);
            p += len;
        } else {
            const double x = v[k] == 0.0 ? 0.0 : v[k];  // no "-0"
            p = std::to_chars(p, p + kNumberRoom - 1, x).ptr;
        }
    }
    *p++ = '\n';
    out.resize(size_t(p - out.data()));
}

// Text is handed to the sink in chunks of whole rows of about this size: one buffer, reused, so it is
// touched once (a 1 MiB chunk would take 256 first-touch page faults on the 2-core VM, a third of the
// 384-patch cube's write).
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
    out.reserve(kTextChunk + kNumberRoom * (f.f.n + 1) + 1);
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

// View3D's binary file in chunks of kTextChunk bytes to `sink`: the header, then area, F and
// emissivity as float32 (a whole N×N copy at once would double a large run's memory: 48 MB at N = 3456).
template <class Sink>
void writeBinary(const View3DFile& f, Sink&& sink) {
    static_assert(std::endian::native == std::endian::little, "View3D's binary file is written little-endian");
    std::string out = header(f);  // at most kHeaderWidth characters (writeView3DFile checks)
    out += "\r\n";
    const size_t headerSize = out.size();
    // No more room than the file takes: the buffer's pages are first touched here (a small model's
    // file is a few KiB).
    out.resize(std::min(kTextChunk, headerSize + 4 * (f.area.size() + f.f.values.size() + f.emissivity.size())));
    size_t used = headerSize;
    auto put = [&](std::span<const double> values) {
        for (double v : values) {
            if (used + 4 > out.size()) {
                sink(std::string_view(out.data(), used));
                used = 0;
            }
            const float x = static_cast<float>(v);
            std::memcpy(out.data() + used, &x, 4);
            used += 4;
        }
    };
    put(f.area);
    put(f.f.values);
    put(f.emissivity);
    sink(std::string_view(out.data(), used));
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
    if (f.format == 1 && header(f).size() > kHeaderWidth)
        throw InputError(path, 0, "the binary header has room for 30 characters: too many surfaces");
    AtomicFile file(path);
    const auto sink = [&file](std::string_view part) { file.write(part); };
    if (f.format == 1)
        writeBinary(f, sink);
    else
        writeText(f, sink);
    file.commit();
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
