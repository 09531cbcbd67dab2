// OSMesa headless context: libOSMesa is opened at run time (dlopen) and every GL entry point comes from
// OSMesaGetProcAddress (libOSMesa exports no DSA entry points, and its exported gl* symbols must not be
// mixed with another context's). Core profile 3.3 requested (Mesa gives 4.5); a 16×16 RGBA buffer
// backs the context, all rendering goes to our own framebuffer objects.
#include <dlfcn.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <vector>

#include "raster/gl/offscreen_context.h"

namespace ff::detail {

namespace {

// From GL/osmesa.h (Mesa 22), declared here because that header pulls in GL/gl.h, whose 1.1 block
// would hide glcorearb.h's function-pointer types.
struct osmesa_context;
using OSMesaContext = osmesa_context*;
using OSMESAproc = void (*)();
constexpr int OSMESA_RGBA = GL_RGBA;
constexpr int OSMESA_FORMAT = 0x22;
constexpr int OSMESA_DEPTH_BITS = 0x30;
constexpr int OSMESA_PROFILE = 0x33;
constexpr int OSMESA_CORE_PROFILE = 0x34;
constexpr int OSMESA_CONTEXT_MAJOR_VERSION = 0x36;
constexpr int OSMESA_CONTEXT_MINOR_VERSION = 0x37;

using CreateContextAttribs = OSMesaContext (*)(const int*, OSMesaContext);
using MakeCurrent = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
using DestroyContext = void (*)(OSMesaContext);
using GetProcAddress = OSMESAproc (*)(const char*);

class OsMesaContextImpl final : public OffscreenContext {
public:
    OsMesaContextImpl() {
        // FF_OSMESA_LIBRARY names another libOSMesa (or a missing one, to test the error path).
        const char* override = std::getenv("FF_OSMESA_LIBRARY");
        const char* library = override && *override ? override : "libOSMesa.so.8";
        lib_ = dlopen(library, RTLD_NOW | RTLD_LOCAL);
        if (!lib_ && !override) lib_ = dlopen("libOSMesa.so", RTLD_NOW | RTLD_LOCAL);
        if (!lib_) throw std::runtime_error(std::string("cannot load ") + library + ": " + dlerror());
        create_ = reinterpret_cast<CreateContextAttribs>(dlsym(lib_, "OSMesaCreateContextAttribs"));
        make_ = reinterpret_cast<MakeCurrent>(dlsym(lib_, "OSMesaMakeCurrent"));
        destroy_ = reinterpret_cast<DestroyContext>(dlsym(lib_, "OSMesaDestroyContext"));
        getProc_ = reinterpret_cast<GetProcAddress>(dlsym(lib_, "OSMesaGetProcAddress"));
        if (!create_ || !make_ || !destroy_ || !getProc_)
            throw std::runtime_error("libOSMesa lacks OSMesaCreateContextAttribs/MakeCurrent/GetProcAddress");
        const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
        context_ = create_(attribs, nullptr);
        if (!context_) throw std::runtime_error("OSMesaCreateContextAttribs (OpenGL 3.3 core) failed");
        try {
            makeCurrent();
            initGl([](const char* name, void* user) {
                return reinterpret_cast<void*>(static_cast<OsMesaContextImpl*>(user)->getProc_(name));
            }, this);
        } catch (...) {
            destroy_(context_);
            throw;
        }
        platformInfo_ = "osmesa";
    }
    ~OsMesaContextImpl() override {
        if (context_) destroy_(context_);
    }
    std::string backend() const override { return "osmesa"; }
    void makeCurrent() override {
        if (!make_(context_, buffer_.data(), GL_UNSIGNED_BYTE, 16, 16)) throw std::runtime_error("OSMesaMakeCurrent failed");
    }

private:
    void* lib_ = nullptr;
    CreateContextAttribs create_ = nullptr;
    MakeCurrent make_ = nullptr;
    DestroyContext destroy_ = nullptr;
    GetProcAddress getProc_ = nullptr;
    OSMesaContext context_ = nullptr;
    std::vector<unsigned char> buffer_ = std::vector<unsigned char>(16 * 16 * 4);
};

}  // namespace

std::unique_ptr<OffscreenContext> createOsMesaContext() { return std::make_unique<OsMesaContextImpl>(); }

}  // namespace ff::detail
