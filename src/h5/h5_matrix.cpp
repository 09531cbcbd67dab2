#include "h5/h5_matrix.h"

#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace ff {

namespace {

constexpr hsize_t kChunk = 65536;
constexpr size_t kCopy = size_t(1) << 20;  // entries per copy step from the parts

// An HDF5 id closed when it goes out of scope.
class Id {
public:
    Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    ~Id() {
        if (id_ >= 0) close_(id_);
    }
    Id(const Id&) = delete;
    Id& operator=(const Id&) = delete;
    operator hid_t() const { return id_; }
    bool ok() const { return id_ >= 0; }

private:
    hid_t id_;
    herr_t (*close_)(hid_t);
};

void check(bool ok, const std::string& path, const std::string& what) {
    if (!ok) throw InputError(path, 0, "HDF5: " + what);
}

void stringAttribute(hid_t on, const char* name, const std::string& value, const std::string& path) {
    Id type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, value.size() + 1);  // with its terminating null
    H5Tset_cset(type, H5T_CSET_UTF8);
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    Id a(H5Acreate2(on, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    check(a.ok() && H5Awrite(a, type, value.c_str()) >= 0, path, std::string("cannot write attribute ") + name);
}

template <class T>
void numberAttribute(hid_t on, const char* name, hid_t type, const std::vector<T>& values, const std::string& path) {
    const hsize_t dims = values.size();
    Id space(H5Screate_simple(1, &dims, nullptr), H5Sclose);
    Id a(H5Acreate2(on, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    check(a.ok() && H5Awrite(a, type, values.data()) >= 0, path, std::string("cannot write attribute ") + name);
}

// A 1-D dataset of `count` entries filled from the binary file `from` (or from `values`).
void dataset(hid_t file, const char* name, hid_t type, size_t elementSize, uint64_t count, const std::string& from,
             const void* values, const std::string& path) {
    const hsize_t dims = count;
    Id space(H5Screate_simple(1, &dims, nullptr), H5Sclose);
    Id props(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    if (count > kChunk) {
        const hsize_t chunk = kChunk;
        H5Pset_chunk(props, 1, &chunk);
        H5Pset_shuffle(props);
        H5Pset_deflate(props, 1);
    }
    Id d(H5Dcreate2(file, name, type, space, H5P_DEFAULT, props, H5P_DEFAULT), H5Dclose);
    check(d.ok(), path, std::string("cannot create dataset ") + name);
    if (count == 0) return;
    if (values) {
        check(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) >= 0, path, std::string("cannot write ") + name);
        return;
    }
    std::ifstream in(from, std::ios::binary);
    if (!in) throw InputError(from, 0, "cannot read the output in progress");
    std::vector<char> buffer(kCopy * elementSize);
    for (uint64_t done = 0; done < count;) {
        const hsize_t step = std::min<uint64_t>(kCopy, count - done);
        in.read(buffer.data(), std::streamsize(step * elementSize));
        if (!in) throw InputError(from, 0, "the output in progress is shorter than its journal says");
        const hsize_t offset = done;
        Id fileSpace(H5Dget_space(d), H5Sclose);
        H5Sselect_hyperslab(fileSpace, H5S_SELECT_SET, &offset, nullptr, &step, nullptr);
        Id memSpace(H5Screate_simple(1, &step, nullptr), H5Sclose);
        check(H5Dwrite(d, type, memSpace, fileSpace, H5P_DEFAULT, buffer.data()) >= 0, path,
              std::string("cannot write ") + name);
        done += step;
    }
}

template <class T>
std::vector<T> readDataset(hid_t file, const char* name, hid_t type, const std::string& path, bool required = true) {
    if (!required && H5Lexists(file, name, H5P_DEFAULT) <= 0) return {};
    Id d(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
    check(d.ok(), path, std::string("no dataset ") + name);
    Id space(H5Dget_space(d), H5Sclose);
    check(H5Sget_simple_extent_ndims(space) == 1, path, std::string(name) + " is not one-dimensional");
    hsize_t dims = 0;
    H5Sget_simple_extent_dims(space, &dims, nullptr);
    std::vector<T> v(dims);
    if (dims > 0) check(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0, path, std::string("cannot read ") + name);
    return v;
}

}  // namespace

std::string hdf5Version() {
    unsigned major = 0, minor = 0, release = 0;
    H5get_libversion(&major, &minor, &release);
    return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release);
}

void writeHdf5Matrix(const StreamParts& p) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become InputError, not stderr dumps
    const std::string tmp = p.path + ".tmp";
    {
        Id file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
        check(file.ok(), p.path, "cannot create the file");
        const std::string dir = p.directory + "/";
        dataset(file, "indptr", H5T_NATIVE_UINT64, 8, p.n + 1, dir + "indptr.bin", nullptr, p.path);
        dataset(file, "indices", H5T_NATIVE_UINT32, 4, p.nonzeros, dir + "indices.bin", nullptr, p.path);
        dataset(file, "data", H5T_NATIVE_DOUBLE, 8, p.nonzeros, dir + "data.bin", nullptr, p.path);
        if (p.withErrors) dataset(file, "error", H5T_NATIVE_DOUBLE, 8, p.nonzeros, dir + "error.bin", nullptr, p.path);
        dataset(file, "areas", H5T_NATIVE_DOUBLE, 8, p.n, "", p.areas.data(), p.path);
        Id root(H5Gopen2(file, "/", H5P_DEFAULT), H5Gclose);
        stringAttribute(root, "format", "csr", p.path);
        numberAttribute(root, "shape", H5T_NATIVE_UINT64, std::vector<uint64_t>{p.n, p.n}, p.path);
        numberAttribute(root, "nonzeros", H5T_NATIVE_UINT64, std::vector<uint64_t>{p.nonzeros}, p.path);
        stringAttribute(root, "convention",
                        "F[i][j]: fraction of the energy leaving patch i that reaches patch j (heat-transfer); "
                        "A_i F_ij = A_j F_ji",
                        p.path);
        stringAttribute(root, "formfactor_version", FF_VERSION, p.path);
        stringAttribute(root, "identity", p.identity.dump(), p.path);
        stringAttribute(root, "method", p.identity.value("method", std::string()), p.path);
        stringAttribute(root, "scene_source", p.identity.value("scene_source", std::string()), p.path);
        stringAttribute(root, "scene_hash", p.identity.value("scene_hash", std::string()), p.path);
        check(H5Fflush(file, H5F_SCOPE_GLOBAL) >= 0, p.path, "cannot flush");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, p.path, ec);
    if (ec) throw InputError(p.path, 0, "cannot move file into place: " + ec.message());
}

Hdf5Matrix readHdf5Matrix(const std::string& path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    check(file.ok(), path, "cannot open the file");
    Hdf5Matrix m;
    const std::vector<uint64_t> indptr = readDataset<uint64_t>(file, "indptr", H5T_NATIVE_UINT64, path);
    check(!indptr.empty() && indptr.front() == 0, path, "indptr must start at 0");
    m.f.n = indptr.size() - 1;
    m.f.rowStart.assign(indptr.begin(), indptr.end());
    m.f.column = readDataset<uint32_t>(file, "indices", H5T_NATIVE_UINT32, path);
    m.f.value = readDataset<double>(file, "data", H5T_NATIVE_DOUBLE, path);
    m.error = readDataset<double>(file, "error", H5T_NATIVE_DOUBLE, path, false);
    m.areas = readDataset<double>(file, "areas", H5T_NATIVE_DOUBLE, path);
    check(m.f.column.size() == indptr.back() && m.f.value.size() == indptr.back(), path,
          "indices and data must hold indptr[N] entries");
    for (size_t i = 0; i < m.f.n; ++i) check(indptr[i] <= indptr[i + 1], path, "indptr must not decrease");
    for (uint32_t j : m.f.column) check(j < m.f.n, path, "a column index is out of range");
    Id root(H5Gopen2(file, "/", H5P_DEFAULT), H5Gclose);
    if (H5Aexists(root, "identity") > 0) {
        Id a(H5Aopen(root, "identity", H5P_DEFAULT), H5Aclose);
        Id type(H5Aget_type(a), H5Tclose);
        std::vector<char> text(H5Tget_size(type) + 1, '\0');
        Id memType(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(memType, text.size());
        H5Tset_cset(memType, H5Tget_cset(type));
        check(H5Aread(a, memType, text.data()) >= 0, path, "cannot read the identity attribute");
        m.identity = text.data();
    }
    return m;
}

}  // namespace ff
