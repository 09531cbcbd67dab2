#include "io/matrix_writer.h"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "io/scene_loader.h"
#include "io/view3d_file.h"
#include "io/vs3_writer.h"

namespace ff {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The shortest decimal that reads back to the same double (std::to_chars without a precision): exact
// like 17 significant digits, fewer bytes, and ~5x faster than printf's %.17g.
void appendNumber(std::string& out, double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, size_t(r.ptr - buf));
}

std::string npyHeader(size_t n) {
    std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(n) + ", " +
                       std::to_string(n) + "), }";
    // magic(6) + version(2) + header length(2) + dict + padding + '\n' is a multiple of 64.
    size_t total = 10 + dict.size() + 1;
    dict.append((64 - total % 64) % 64, ' ');
    dict.push_back('\n');
    std::string header("\x93NUMPY\x01\x00", 8);
    const auto len = static_cast<uint16_t>(dict.size());
    header.push_back(static_cast<char>(len & 0xff));
    header.push_back(static_cast<char>(len >> 8));
    return header + dict;
}

}  // namespace

MatrixFormat matrixFormatForPath(const std::string& path) {
    if (endsWith(path, ".csv")) return MatrixFormat::Csv;
    if (endsWith(path, ".mtx")) return MatrixFormat::MatrixMarket;
    if (endsWith(path, ".npy")) return MatrixFormat::Npy;
    throw InputError(path, 0,
                     "unknown matrix format: the output must end in .csv, .mtx or .npy, or its format be named "
                     "(csv, mtx, npy or view3d)");
}

MatrixFormat matrixFormatFromName(const std::string& name, const std::string& option) {
    if (name == "csv") return MatrixFormat::Csv;
    if (name == "mtx") return MatrixFormat::MatrixMarket;
    if (name == "npy") return MatrixFormat::Npy;
    if (name == "view3d") return MatrixFormat::View3D;
    throw InputError(option, 0, "unknown matrix format '" + name + "' (expected csv, mtx, npy or view3d)");
}

std::string matrixMarketHeader(size_t n, uint64_t nonzeros) {
    return "%%MatrixMarket matrix coordinate real general\n"
           "% form factors F[i][j], heat-transfer convention, written by formfactor\n" +
           std::to_string(n) + ' ' + std::to_string(n) + ' ' + std::to_string(nonzeros) + '\n';
}

void appendMatrixMarketEntry(std::string& out, size_t i, size_t j, double value) {
    out += std::to_string(i + 1);
    out += ' ';
    out += std::to_string(j + 1);
    out += ' ';
    appendNumber(out, value);
    out += '\n';
}

std::string csvLine(const double* values, size_t count) {
    std::string line;
    line.reserve(count * 24);
    for (size_t j = 0; j < count; ++j) {
        if (j) line.push_back(',');
        appendNumber(line, values[j]);
    }
    return line;
}

void writeMatrix(const std::string& path, const Matrix& m) { writeMatrix(path, m, matrixFormatForPath(path)); }

void writeMatrix(const std::string& path, const Matrix& m, MatrixFormat format, std::span<const double> areas,
                 std::span<const double> emissivities) {
    if (format == MatrixFormat::View3D) {
        FF_CHECK(areas.size(), ==, m.n);
        View3DFile file;
        file.f = m;
        file.area.assign(areas.begin(), areas.end());
        if (emissivities.empty())
            file.emissivity.assign(m.n, kVs3DefaultEmissivity);
        else
            file.emissivity.assign(emissivities.begin(), emissivities.end());
        writeView3DFile(path, file);
        return;
    }
    writeFileAtomically(path, [&](std::ostream& out) {
        if (format == MatrixFormat::Csv) {
            for (size_t i = 0; i < m.n; ++i) {
                std::string line = csvLine(m.values.data() + i * m.n, m.n);
                line.push_back('\n');
                out.write(line.data(), std::streamsize(line.size()));
            }
        } else if (format == MatrixFormat::MatrixMarket) {
            size_t nnz = 0;
            for (double v : m.values) nnz += v != 0.0;
            out << matrixMarketHeader(m.n, nnz);
            std::string line;
            for (size_t i = 0; i < m.n; ++i) {
                for (size_t j = 0; j < m.n; ++j) {
                    const double v = m(i, j);
                    if (v == 0.0) continue;
                    line.clear();
                    appendMatrixMarketEntry(line, i, j, v);
                    out.write(line.data(), std::streamsize(line.size()));
                }
            }
        } else {
            const std::string header = npyHeader(m.n);
            out.write(header.data(), std::streamsize(header.size()));
            static_assert(std::endian::native == std::endian::little, "npy writer assumes little-endian");
            out.write(reinterpret_cast<const char*>(m.values.data()), std::streamsize(m.values.size() * sizeof(double)));
        }
    });
}

void writeMatrix(const std::string& path, const SparseMatrix& m, MatrixFormat format) {
    if (format == MatrixFormat::View3D)
        throw InputError(path, 0, "the View3D output format needs the dense matrix, not its nonzeros alone");
    writeFileAtomically(path, [&](std::ostream& out) {
        if (format == MatrixFormat::MatrixMarket) {
            out << matrixMarketHeader(m.n, m.nonzeros());
            std::string line;
            for (size_t i = 0; i < m.n; ++i) {
                for (size_t k = m.rowStart[i]; k < m.rowStart[i + 1]; ++k) {
                    line.clear();
                    appendMatrixMarketEntry(line, i, m.column[k], m.value[k]);
                    out.write(line.data(), std::streamsize(line.size()));
                }
            }
            return;
        }
        if (format == MatrixFormat::Npy) {
            const std::string header = npyHeader(m.n);
            out.write(header.data(), std::streamsize(header.size()));
        }
        std::vector<double> row(m.n, 0.0);
        for (size_t i = 0; i < m.n; ++i) {
            std::fill(row.begin(), row.end(), 0.0);
            for (size_t k = m.rowStart[i]; k < m.rowStart[i + 1]; ++k) row[m.column[k]] = m.value[k];
            if (format == MatrixFormat::Csv) {
                std::string line = csvLine(row.data(), m.n);
                line.push_back('\n');
                out.write(line.data(), std::streamsize(line.size()));
            } else {
                out.write(reinterpret_cast<const char*>(row.data()), std::streamsize(m.n * sizeof(double)));
            }
        }
    });
}

Matrix readMatrix(const std::string& path) { return readMatrix(path, matrixFormatForPath(path)); }

Matrix readMatrix(const std::string& path, MatrixFormat format) {
    if (format == MatrixFormat::View3D) return readView3DFile(path).f;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open matrix file");
    if (format == MatrixFormat::Npy) {
        char pre[10];
        in.read(pre, 10);
        if (!in || std::memcmp(pre, "\x93NUMPY", 6) != 0) throw InputError(path, 0, "not a .npy file");
        const size_t hlen = size_t(static_cast<unsigned char>(pre[8])) | (size_t(static_cast<unsigned char>(pre[9])) << 8);
        std::string dict(hlen, '\0');
        in.read(dict.data(), std::streamsize(hlen));
        const auto shape = dict.find("'shape': (");
        if (shape == std::string::npos) throw InputError(path, 0, "npy header has no shape");
        const size_t n = std::stoul(dict.substr(shape + 10));
        Matrix m(n);
        in.read(reinterpret_cast<char*>(m.values.data()), std::streamsize(m.values.size() * sizeof(double)));
        if (!in) throw InputError(path, 0, "npy data is truncated");
        return m;
    }
    std::string line;
    int lineNo = 0;
    if (format == MatrixFormat::MatrixMarket) {
        size_t rows = 0, cols = 0, nnz = 0;
        while (std::getline(in, line)) {
            ++lineNo;
            if (line.empty() || line[0] == '%') continue;
            std::istringstream s(line);
            if (!(s >> rows >> cols >> nnz) || rows != cols) throw InputError(path, lineNo, "bad size line");
            break;
        }
        Matrix m(rows);
        for (size_t k = 0; k < nnz; ++k) {
            if (!std::getline(in, line)) throw InputError(path, lineNo, "truncated Matrix Market file");
            ++lineNo;
            std::istringstream s(line);
            size_t i = 0, j = 0;
            double v = 0.0;
            if (!(s >> i >> j >> v) || i < 1 || j < 1 || i > rows || j > rows)
                throw InputError(path, lineNo, "bad entry");
            m(i - 1, j - 1) = v;
        }
        return m;
    }
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
        ++lineNo;
        std::vector<double> row;
        const char* p = line.data();
        const char* end = p + line.size();
        while (p < end) {
            double v = 0.0;
            auto [next, ec] = std::from_chars(p, end, v);
            if (ec != std::errc()) throw InputError(path, lineNo, "expected a number");
            row.push_back(v);
            p = next;
            if (p < end && *p == ',') ++p;
        }
        rows.push_back(std::move(row));
    }
    Matrix m(rows.size());
    for (size_t i = 0; i < rows.size(); ++i) {
        if (rows[i].size() != rows.size()) throw InputError(path, int(i + 1), "row length differs from row count");
        for (size_t j = 0; j < rows.size(); ++j) m(i, j) = rows[i][j];
    }
    return m;
}

}  // namespace ff
