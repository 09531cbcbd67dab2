// OpenEXR 3 scanline files through in-memory streams: the bytes are written atomically with the
// project's one file writer, and a file is checked (exists, EXR magic, then its header by OpenEXRCore)
// before OpenEXR's C++ reader parses it, so each failure gets its own message. The only translation
// unit that includes OpenEXR headers (STYLE.md).
#include "exr/item_buffer_exr.h"

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <ImfStringAttribute.h>
#include <ImfVecAttribute.h>
#include <ImfVersion.h>
#include <OpenEXRConfig.h>
#include <half.h>
#include <openexr.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "io/scene_loader.h"

namespace ff {

namespace {

// ffFormat marks our files; ffFormatVersion changes when a reader of the old layout could misread a file.
constexpr const char* kFormat = "formfactor item buffer";
constexpr int kFormatVersion = 1;
constexpr int kMaxResolution = 4096;  // ffResolution; the largest image is the hemicube's N x 3N

constexpr const char* kRowOrder = "EXR row y = atlas row height-1-y (GL rows are bottom-up): the image is upright";
constexpr const char* kIdMeaning =
    "patch index; 4294967295 (0xffffffff) nothing seen, 4294967294 (0xfffffffe) back face";
constexpr const char* kDepthMeaning = "distance from the eye along the face's forward axis, scene units; inf: nothing";

// "0.5,0.5,0": 17 significant digits (exrheader does not print v3d values).
std::string vectorText(const Vec3& v) {
    char text[96];
    std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g", v.x, v.y, v.z);
    return text;
}

Imath::V3d toV3d(const Vec3& v) {
    return {v.x, v.y, v.z};
}
Vec3 fromV3d(const Imath::V3d& v) {
    return {v.x, v.y, v.z};
}

// Row y of the atlas (bottom-up) is row height-1-y of the file (top-down).
template <class T>
std::vector<T> flipRows(const std::vector<T>& in, int width, int height) {
    std::vector<T> out(in.size());
    for (int y = 0; y < height; ++y) {
        std::copy_n(in.begin() + ptrdiff_t(y) * width, width, out.begin() + ptrdiff_t(height - 1 - y) * width);
    }
    return out;
}

template <class T>
Imf::Slice slice(Imf::PixelType type, std::vector<T>& v, int width) {
    return Imf::Slice(type, reinterpret_cast<char*>(v.data()), sizeof(T), sizeof(T) * size_t(width));
}

struct Preview {
    std::vector<half> r, g, b;
    explicit Preview(size_t n) : r(n), g(n), b(n) {}
    void set(size_t k, const std::array<float, 3>& c) {
        r[k] = half(c[0]);
        g[k] = half(c[1]);
        b[k] = half(c[2]);
    }
    void addTo(Imf::Header& header, Imf::FrameBuffer& fb, int width) {
        header.channels().insert("R", Imf::Channel(Imf::HALF));
        header.channels().insert("G", Imf::Channel(Imf::HALF));
        header.channels().insert("B", Imf::Channel(Imf::HALF));
        fb.insert("R", slice(Imf::HALF, r, width));
        fb.insert("G", slice(Imf::HALF, g, width));
        fb.insert("B", slice(Imf::HALF, b, width));
    }
};

// Writes one scanline image to memory (OutputFile finishes the file in its destructor), then to disk.
void writeImage(const std::string& path, const Imf::Header& header, const Imf::FrameBuffer& fb, int height) {
    std::string bytes;
    try {
        Imf::StdOSStream stream;
        {
            Imf::OutputFile file(stream, header);
            file.setFrameBuffer(fb);
            file.writePixels(height);
        }
        bytes = stream.str();
    } catch (const std::exception& e) {
        throw InputError(path, 0, std::string("cannot encode OpenEXR: ") + e.what());
    }
    writeFileAtomically(path, bytes);
}

void requireExrPath(const std::string& path) {
    const std::string ext = std::filesystem::path(path).extension().string();
    if (ext != ".exr" && ext != ".EXR")
        throw InputError(path, 0, "an item-buffer dump is OpenEXR: the path must end in .exr");
}

template <class A>
const auto& required(const Imf::Header& h, const char* name, const char* type) {
    const A* a = h.findTypedAttribute<A>(name);
    if (!a) {
        throw InputError(std::string("foreign or damaged formfactor dump: no attribute ") + name + " of type " + type);
    }
    return a->value();
}

std::string optionalString(const Imf::Header& h, const char* name) {
    const Imf::StringAttribute* a = h.findTypedAttribute<Imf::StringAttribute>(name);
    return a ? a->value() : std::string();
}

void requireChannel(const Imf::Header& h, const char* name, Imf::PixelType type, const char* typeName) {
    const Imf::Channel* c = h.channels().findChannel(name);
    if (!c || c->type != type || c->xSampling != 1 || c->ySampling != 1) {
        throw InputError(std::string("foreign or damaged formfactor dump: no full-resolution channel '") + name +
                         "' of type " + typeName);
    }
}

// The header's description of the dump, pixels not yet read. Throws InputError without the path.
ItemBufferDump dumpFromHeader(const Imf::Header& h) {
    const Imf::StringAttribute* format = h.findTypedAttribute<Imf::StringAttribute>("ffFormat");
    if (!format || format->value() != kFormat) {
        throw InputError("foreign OpenEXR file: no ffFormat attribute \"" + std::string(kFormat) +
                         "\" (not an item-buffer dump of formfactor)");
    }
    const int version = required<Imf::IntAttribute>(h, "ffFormatVersion", "int");
    if (version != kFormatVersion) {
        throw InputError("formfactor item-buffer format version " + std::to_string(version) +
                         ", this formfactor reads version " + std::to_string(kFormatVersion));
    }
    ItemBufferDump d;
    const std::string method = required<Imf::StringAttribute>(h, "ffMethod", "string");
    const int n = required<Imf::IntAttribute>(h, "ffResolution", "int");
    const double a = required<Imf::DoubleAttribute>(h, "ffPlaneHalfWidth", "double");
    if (n < 2 || n > kMaxResolution || n % 2 != 0)
        throw InputError("inconsistent dump: ffResolution " + std::to_string(n) + " is not an even N in [2, 4096]");
    if (method == "hemicube") {
        d.layout = ItemBufferLayout::hemicube(n);
    } else if (method == "plane") {
        if (!(a > 0.0 && a <= 1e3)) throw InputError("inconsistent dump: ffPlaneHalfWidth must be in (0, 1000]");
        d.layout = ItemBufferLayout::plane(n, a);
    } else {
        throw InputError("inconsistent dump: ffMethod '" + method + "' is neither hemicube nor plane");
    }
    const std::string rule = required<Imf::StringAttribute>(h, "ffDeltaRule", "string");
    if (rule != "exact" && rule != "centre")
        throw InputError("inconsistent dump: ffDeltaRule '" + rule + "' is neither exact nor centre");
    d.rule = rule == "exact" ? DeltaRule::Exact : DeltaRule::CentrePoint;
    d.point = fromV3d(required<Imf::V3dAttribute>(h, "ffReceiverPoint", "v3d"));
    d.normal = fromV3d(required<Imf::V3dAttribute>(h, "ffReceiverNormal", "v3d"));
    d.eyeOffset = required<Imf::DoubleAttribute>(h, "ffEyeOffset", "double");
    const int patches = required<Imf::IntAttribute>(h, "ffPatchCount", "int");
    if (patches < 0) throw InputError("inconsistent dump: negative ffPatchCount");
    d.patchCount = size_t(patches);
    d.receiverIndex = required<Imf::IntAttribute>(h, "ffReceiverIndex", "int");
    d.sceneHash = required<Imf::StringAttribute>(h, "ffSceneHash", "string");
    d.sceneSource = optionalString(h, "ffSceneSource");
    d.backend = optionalString(h, "ffBackend");
    d.renderer = optionalString(h, "ffGlRenderer");
    requireChannel(h, "id", Imf::UINT, "UINT");
    requireChannel(h, "depth", Imf::FLOAT, "FLOAT");
    const Imath::Box2i& dw = h.dataWindow();
    if (dw.min.x != 0 || dw.min.y != 0 || dw.max.x + 1 != d.layout.width || dw.max.y + 1 != d.layout.height) {
        throw InputError("inconsistent dump: data window (" + std::to_string(dw.min.x) + "," +
                         std::to_string(dw.min.y) + ")-(" + std::to_string(dw.max.x) + "," + std::to_string(dw.max.y) +
                         ") but " + d.layout.describe() + " needs (0,0)-(" + std::to_string(d.layout.width - 1) + "," +
                         std::to_string(d.layout.height - 1) + ")");
    }
    return d;
}

}  // namespace

std::array<float, 3> itemBufferPreviewColour(uint32_t id) {
    if (id == kNoPatch) return {0.0f, 0.0f, 0.0f};
    if (id == kBackFace) return {0.05f, 0.05f, 0.05f};
    uint32_t h = id * 0x9e3779b1u;  // murmur3's finaliser: neighbouring IDs get unrelated colours
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    // Channels in [0.1, 1] (linear), never as dark as a back face.
    const auto channel = [&](int shift) { return 0.1f + 0.9f * float((h >> shift) & 0xffu) / 255.0f; };
    return {channel(0), channel(8), channel(16)};
}

std::string openExrVersion() {
    return OPENEXR_VERSION_STRING;
}

void writeItemBufferExr(const std::string& path, const ItemBufferDump& dump) {
    requireExrPath(path);
    checkItemBufferDump(dump, path);
    const ItemBufferLayout& layout = dump.layout;
    const int w = layout.width, h = layout.height;
    const size_t pixels = size_t(w) * size_t(h);
    const DeltaFormFactorTable& table = cachedTable(layout, dump.rule);

    std::vector<uint32_t> ids = flipRows(dump.ids, w, h);
    std::vector<float> depth = flipRows(dump.depth, w, h);
    std::vector<float> dff(pixels);
    for (size_t k = 0; k < pixels; ++k) dff[k] = float(table.weights[k]);
    dff = flipRows(dff, w, h);
    Preview preview(pixels);
    for (size_t k = 0; k < pixels; ++k) preview.set(k, itemBufferPreviewColour(ids[k]));

    Imf::Header header(w, h);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.insert("ffFormat", Imf::StringAttribute(kFormat));
    header.insert("ffFormatVersion", Imf::IntAttribute(kFormatVersion));
    header.insert("ffVersion", Imf::StringAttribute(FF_VERSION));
    header.insert("ffReceiverPoint", Imf::V3dAttribute(toV3d(dump.point)));
    header.insert("ffReceiverNormal", Imf::V3dAttribute(toV3d(dump.normal)));
    header.insert("ffReceiver",
                  Imf::StringAttribute("--at " + vectorText(dump.point) + " --normal " + vectorText(dump.normal)));
    header.insert("ffEyeOffset", Imf::DoubleAttribute(dump.eyeOffset));
    header.insert("ffReceiverIndex", Imf::IntAttribute(dump.receiverIndex));
    header.insert("ffMethod", Imf::StringAttribute(projectionMethodName(layout.method)));
    header.insert("ffResolution", Imf::IntAttribute(layout.resolution));
    header.insert("ffPlaneHalfWidth", Imf::DoubleAttribute(layout.planeHalfWidth));
    header.insert("ffDeltaRule", Imf::StringAttribute(deltaRuleName(dump.rule)));
    header.insert("ffFaceLayout", Imf::StringAttribute(layout.describe()));
    header.insert("ffRowOrder", Imf::StringAttribute(kRowOrder));
    header.insert("ffId", Imf::StringAttribute(kIdMeaning));
    header.insert("ffDepth", Imf::StringAttribute(kDepthMeaning));
    header.insert("ffBackend", Imf::StringAttribute(dump.backend));
    header.insert("ffGlRenderer", Imf::StringAttribute(dump.renderer));
    header.insert("ffSceneSource", Imf::StringAttribute(dump.sceneSource));
    header.insert("ffSceneHash", Imf::StringAttribute(dump.sceneHash));
    header.insert("ffPatchCount", Imf::IntAttribute(int(dump.patchCount)));
    header.channels().insert("id", Imf::Channel(Imf::UINT));
    header.channels().insert("dff", Imf::Channel(Imf::FLOAT));
    header.channels().insert("depth", Imf::Channel(Imf::FLOAT));
    Imf::FrameBuffer fb;
    fb.insert("id", slice(Imf::UINT, ids, w));
    fb.insert("dff", slice(Imf::FLOAT, dff, w));
    fb.insert("depth", slice(Imf::FLOAT, depth, w));
    preview.addTo(header, fb, w);
    writeImage(path, header, fb, h);
}

namespace {

// The file's bytes, after the checks that give their own messages (missing, a directory).
std::string readExrBytes(const std::string& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) throw InputError(path, 0, "cannot read: no such file");
    if (std::filesystem::is_directory(status)) throw InputError(path, 0, "cannot read: it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, std::string("cannot read: ") + std::strerror(errno));
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw InputError(path, 0, "cannot read: I/O error");
    return bytes;
}

// OpenEXR's C++ reader (3.1) allocates, and zeroes, what a string attribute's size field claims before
// it reads the value: a damaged 1.5 kB dump can make it take 2 GB. OpenEXRCore's header parser checks
// every size against the bytes there are (and the data window against the largest dump), so it reads
// the header first; its first complaint is the message.
struct CoreSource {
    const std::string& bytes;
    std::string error;
};

int64_t readCore(exr_const_context_t, void* user, void* buffer, uint64_t size, uint64_t offset,
                 exr_stream_error_func_ptr_t) {
    const std::string& bytes = static_cast<CoreSource*>(user)->bytes;
    if (offset >= bytes.size()) return 0;
    const uint64_t n = std::min<uint64_t>(size, bytes.size() - offset);
    std::memcpy(buffer, bytes.data() + offset, n);
    return int64_t(n);
}

int64_t sizeOfCore(exr_const_context_t, void* user) {
    return int64_t(static_cast<CoreSource*>(user)->bytes.size());
}

void keepCoreError(exr_const_context_t context, exr_result_t, const char* message) {
    void* user = nullptr;
    if (exr_get_user_data(context, &user) == EXR_ERR_SUCCESS && user) {
        std::string& error = static_cast<CoreSource*>(user)->error;
        if (error.empty()) error = message;
    }
}

void checkHeaderWithCore(const std::string& bytes, const std::string& path) {
    CoreSource source{bytes, {}};
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.user_data = &source;
    init.read_fn = readCore;
    init.size_fn = sizeOfCore;
    init.error_handler_fn = keepCoreError;
    init.flags = EXR_CONTEXT_FLAG_STRICT_HEADER;  // as the C++ reader: names of at most 31 characters
    init.max_image_width = init.max_tile_width = kMaxResolution;
    init.max_image_height = init.max_tile_height = 3 * kMaxResolution;
    exr_context_t context = nullptr;
    const exr_result_t result = exr_start_read(&context, path.c_str(), &init);
    exr_finish(&context);
    if (result != EXR_ERR_SUCCESS) {
        if (source.error.empty()) source.error = exr_get_default_error_message(result);
        throw InputError(path, 0, "corrupt or truncated OpenEXR file: " + source.error);
    }
}

// Runs read(file, dump header) on the parsed bytes; every failure becomes an InputError naming `path`.
template <class Read>
auto parseDump(const std::string& bytes, const std::string& path, Read&& read) {
    if (bytes.size() < 4 || !Imf::isImfMagic(bytes.data()))
        throw InputError(path, 0, "not an OpenEXR file (it does not start with the EXR magic number 76 2f 31 01)");
    checkHeaderWithCore(bytes, path);
    try {
        Imf::StdISStream stream;
        stream.str(bytes);
        Imf::InputFile file(stream);
        ItemBufferDump d = dumpFromHeader(file.header());
        return read(file, d);
    } catch (const InputError& e) {
        if (!e.file().empty()) throw;
        throw InputError(path, 0, e.message());
    } catch (const std::exception& e) {
        // OpenEXR names the in-memory stream "(string)"; the path is already in front.
        std::string what = e.what();
        for (size_t at; (at = what.find(" \"(string)\"")) != std::string::npos;) what.erase(at, 11);
        throw InputError(path, 0, "corrupt or truncated OpenEXR file: " + what);
    }
}

}  // namespace

ItemBufferDump readItemBufferExr(const std::string& path) {
    return parseItemBufferExr(readExrBytes(path), path);
}

ItemBufferDump parseItemBufferExr(const std::string& bytes, const std::string& source) {
    return parseDump(bytes, source, [&](Imf::InputFile& file, ItemBufferDump& d) {
        const int w = d.layout.width, h = d.layout.height;
        d.ids.assign(size_t(w) * size_t(h), kNoPatch);
        d.depth.assign(d.ids.size(), 0.0f);
        Imf::FrameBuffer fb;
        fb.insert("id", slice(Imf::UINT, d.ids, w));
        fb.insert("depth", slice(Imf::FLOAT, d.depth, w));
        file.setFrameBuffer(fb);
        file.readPixels(0, h - 1);
        d.ids = flipRows(d.ids, w, h);
        d.depth = flipRows(d.depth, w, h);
        checkItemBufferDump(d, source);
        return std::move(d);
    });
}

std::vector<float> readItemBufferDffChannel(const std::string& path) {
    return parseDump(readExrBytes(path), path, [&](Imf::InputFile& file, const ItemBufferDump& d) {
        requireChannel(file.header(), "dff", Imf::FLOAT, "FLOAT");
        const int w = d.layout.width, h = d.layout.height;
        std::vector<float> dff(size_t(w) * size_t(h), 0.0f);
        Imf::FrameBuffer fb;
        fb.insert("dff", slice(Imf::FLOAT, dff, w));
        file.setFrameBuffer(fb);
        file.readPixels(0, h - 1);
        return flipRows(dff, w, h);
    });
}

void prepareDumpDirectory(const std::string& dir) {
    if (dir.empty()) throw InputError::ofParameter("dump directory", "needs a directory");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(dir, 0, "cannot create the dump directory: " + ec.message());
    if (!std::filesystem::is_directory(dir, ec)) throw InputError(dir, 0, "the dump directory is not a directory");
    const std::string probe = dir + "/.formfactor-write-test-" + std::to_string(::getpid());
    {
        std::ofstream out(probe, std::ios::binary);
        if (!out) throw InputError(dir, 0, std::string("cannot write in the dump directory: ") + std::strerror(errno));
    }
    std::filesystem::remove(probe, ec);
}

std::string receiverDumpPath(const std::string& dir, size_t receiver) {
    char name[48];
    std::snprintf(name, sizeof name, "receiver-%06zu.exr", receiver);
    return (std::filesystem::path(dir) / name).string();
}

void writeItemBufferDiffExr(const std::string& path, const ItemBufferDump& expected, const ItemBufferDump& actual) {
    requireExrPath(path);
    const int w = expected.layout.width, h = expected.layout.height;
    const size_t pixels = size_t(w) * size_t(h);
    if (actual.layout.width != w || actual.layout.height != h || expected.ids.size() != pixels ||
        actual.ids.size() != pixels)
        throw InputError(path, 0, "cannot compare item buffers of different layouts");
    const std::vector<uint32_t> e = flipRows(expected.ids, w, h), a = flipRows(actual.ids, w, h);
    Preview preview(pixels);
    int mismatches = 0;
    for (size_t k = 0; k < pixels; ++k) {
        if (e[k] != a[k]) {
            preview.set(k, {1.0f, 0.0f, 0.0f});
            ++mismatches;
        } else {
            const std::array<float, 3> c = itemBufferPreviewColour(e[k]);
            preview.set(k, {0.25f * c[0], 0.25f * c[1], 0.25f * c[2]});
        }
    }
    Imf::Header header(w, h);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.insert("ffDiff", Imf::StringAttribute("red: IDs differ; elsewhere the expected preview at 1/4"));
    header.insert("ffDiffMismatches", Imf::IntAttribute(mismatches));
    header.insert("ffFaceLayout", Imf::StringAttribute(expected.layout.describe()));
    Imf::FrameBuffer fb;
    preview.addTo(header, fb, w);
    writeImage(path, header, fb, h);
}

}  // namespace ff
