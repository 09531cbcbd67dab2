// EGL headless context. libEGL is opened at run time (dlopen), so formfactor runs where it is absent
// and says why. Display: eglGetPlatformDisplayEXT on the device platform when a device other than
// Mesa's software one is offered (a GPU), else the Mesa surfaceless platform; never a bare
// eglGetDisplay (which fails headless). Without a GPU, odd instances (createOffscreenContext) take
// Mesa's software device on the device platform: another EGLDisplay, so another llvmpipe screen with
// rasterizer threads of its own (one screen's contexts share its rasterizer). FF_EGL_LIBRARY overrides the library's name. Context: OpenGL 3.3 core, no config and no surface where
// EGL_KHR_no_config_context / EGL_KHR_surfaceless_context allow, a 16×16 pbuffer otherwise.
#include <dlfcn.h>
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "raster/gl/offscreen_context.h"

namespace ff::detail {

namespace {

// Contexts on one EGLDisplay (EstimatorPool's threads): eglTerminate only when the last one closes,
// since terminating a display ends every context on it.
std::mutex displaysMutex;
std::map<EGLDisplay, int> displayUsers;

void retain(EGLDisplay d) {
    std::lock_guard lock(displaysMutex);
    ++displayUsers[d];
}

// Whether d is unused now (a display never retained counts as unused).
bool release(EGLDisplay d) {
    std::lock_guard lock(displaysMutex);
    auto it = displayUsers.find(d);
    if (it == displayUsers.end()) return true;
    if (--it->second > 0) return false;
    displayUsers.erase(it);
    return true;
}

struct EglApi {
    void* lib = nullptr;
    PFNEGLGETPROCADDRESSPROC getProcAddress = nullptr;
    PFNEGLQUERYSTRINGPROC queryString = nullptr;
    PFNEGLGETERRORPROC getError = nullptr;
    PFNEGLINITIALIZEPROC initialize = nullptr;
    PFNEGLTERMINATEPROC terminate = nullptr;
    PFNEGLBINDAPIPROC bindApi = nullptr;
    PFNEGLCHOOSECONFIGPROC chooseConfig = nullptr;
    PFNEGLCREATECONTEXTPROC createContext = nullptr;
    PFNEGLDESTROYCONTEXTPROC destroyContext = nullptr;
    PFNEGLMAKECURRENTPROC makeCurrent = nullptr;
    PFNEGLCREATEPBUFFERSURFACEPROC createPbufferSurface = nullptr;
    PFNEGLDESTROYSURFACEPROC destroySurface = nullptr;
    PFNEGLGETPLATFORMDISPLAYEXTPROC getPlatformDisplay = nullptr;
    PFNEGLQUERYDEVICESEXTPROC queryDevices = nullptr;
    PFNEGLQUERYDEVICESTRINGEXTPROC queryDeviceString = nullptr;
};

std::string hex(EGLint e) {
    std::ostringstream s;
    s << "0x" << std::hex << e;
    return s.str();
}

bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    }
    return false;
}

template <class F>
F symbol(void* lib, const char* name) {
    void* s = dlsym(lib, name);
    if (!s) throw std::runtime_error(std::string("libEGL lacks ") + name);
    return reinterpret_cast<F>(s);
}

EglApi loadEgl() {
    EglApi api;
    // FF_EGL_LIBRARY names another libEGL (a vendor's, or a missing one to test the error path).
    const char* override = std::getenv("FF_EGL_LIBRARY");
    const char* name = override && *override ? override : "libEGL.so.1";
    api.lib = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (!api.lib) throw std::runtime_error(std::string("cannot load ") + name + ": " + dlerror());
    api.getProcAddress = symbol<PFNEGLGETPROCADDRESSPROC>(api.lib, "eglGetProcAddress");
    api.queryString = symbol<PFNEGLQUERYSTRINGPROC>(api.lib, "eglQueryString");
    api.getError = symbol<PFNEGLGETERRORPROC>(api.lib, "eglGetError");
    api.initialize = symbol<PFNEGLINITIALIZEPROC>(api.lib, "eglInitialize");
    api.terminate = symbol<PFNEGLTERMINATEPROC>(api.lib, "eglTerminate");
    api.bindApi = symbol<PFNEGLBINDAPIPROC>(api.lib, "eglBindAPI");
    api.chooseConfig = symbol<PFNEGLCHOOSECONFIGPROC>(api.lib, "eglChooseConfig");
    api.createContext = symbol<PFNEGLCREATECONTEXTPROC>(api.lib, "eglCreateContext");
    api.destroyContext = symbol<PFNEGLDESTROYCONTEXTPROC>(api.lib, "eglDestroyContext");
    api.makeCurrent = symbol<PFNEGLMAKECURRENTPROC>(api.lib, "eglMakeCurrent");
    api.createPbufferSurface = symbol<PFNEGLCREATEPBUFFERSURFACEPROC>(api.lib, "eglCreatePbufferSurface");
    api.destroySurface = symbol<PFNEGLDESTROYSURFACEPROC>(api.lib, "eglDestroySurface");
    const char* client = api.queryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(client, "EGL_EXT_platform_base"))
        throw std::runtime_error("EGL_EXT_platform_base is not offered (client extensions: " +
                                 std::string(client ? client : "none") + ")");
    api.getPlatformDisplay =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(api.getProcAddress("eglGetPlatformDisplayEXT"));
    if (hasExtension(client, "EGL_EXT_device_enumeration") && hasExtension(client, "EGL_EXT_platform_device")) {
        api.queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(api.getProcAddress("eglQueryDevicesEXT"));
        api.queryDeviceString =
            reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(api.getProcAddress("eglQueryDeviceStringEXT"));
    }
    if (!api.getPlatformDisplay) throw std::runtime_error("eglGetPlatformDisplayEXT is missing");
    return api;
}

class EglContext final : public OffscreenContext {
public:
    explicit EglContext(int instance) : api_(loadEgl()) {
        try {
            open(instance);
        } catch (...) {
            close();
            throw;
        }
    }
    ~EglContext() override { close(); }

    std::string backend() const override { return backend_; }
    void makeCurrent() override {
        if (!api_.makeCurrent(display_, surface_, surface_, context_))
            throw std::runtime_error("eglMakeCurrent failed: " + hex(api_.getError()));
    }

private:
    void open(int instance) {
        std::string platformNote;
        EGLDeviceEXT software = nullptr;
        // A hardware device if the driver offers one; Mesa's software device is the surfaceless path.
        if (api_.queryDevices) {
            EGLint count = 0;
            if (api_.queryDevices(0, nullptr, &count) && count > 0) {
                std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
                api_.queryDevices(count, devices.data(), &count);
                for (EGLDeviceEXT d : devices) {
                    const char* ext = api_.queryDeviceString ? api_.queryDeviceString(d, EGL_EXTENSIONS) : nullptr;
                    if (hasExtension(ext, "EGL_MESA_device_software")) {
                        software = d;
                        continue;
                    }
                    EGLDisplay dpy = api_.getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, d, nullptr);
                    EGLint major = 0, minor = 0;
                    if (dpy != EGL_NO_DISPLAY && api_.initialize(dpy, &major, &minor)) {
                        display_ = dpy;
                        backend_ = "egl-device";
                        break;
                    }
                    platformNote += "device display failed (" + hex(api_.getError()) + "); ";
                }
            }
        }
        if (display_ == EGL_NO_DISPLAY && software && instance % 2 == 1) {
            EGLDisplay dpy = api_.getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, software, nullptr);
            EGLint major = 0, minor = 0;
            if (dpy != EGL_NO_DISPLAY && api_.initialize(dpy, &major, &minor)) {
                display_ = dpy;
                backend_ = "egl-software-device";
            }
        }
        if (display_ == EGL_NO_DISPLAY) {
            EGLDisplay dpy = api_.getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
            EGLint major = 0, minor = 0;
            if (dpy == EGL_NO_DISPLAY || !api_.initialize(dpy, &major, &minor))
                throw std::runtime_error(platformNote + "surfaceless display failed (" + hex(api_.getError()) + ")");
            display_ = dpy;
            backend_ = "egl-surfaceless";
        }
        retain(display_);
        const char* vendor = api_.queryString(display_, EGL_VENDOR);
        const char* version = api_.queryString(display_, EGL_VERSION);
        const char* ext = api_.queryString(display_, EGL_EXTENSIONS);
        platformInfo_ = backend_ + ", EGL " + (version ? version : "?") + " (" + (vendor ? vendor : "?") + ")";
        if (!api_.bindApi(EGL_OPENGL_API)) throw std::runtime_error("eglBindAPI(EGL_OPENGL_API) failed: " + hex(api_.getError()));

        EGLConfig config = nullptr;  // EGL_NO_CONFIG_KHR
        const bool configless = hasExtension(ext, "EGL_KHR_no_config_context") || hasExtension(ext, "EGL_MESA_configless_context");
        const bool surfaceless = hasExtension(ext, "EGL_KHR_surfaceless_context");
        if (!configless || !surfaceless) {
            const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
            EGLint n = 0;
            if (!api_.chooseConfig(display_, attribs, &config, 1, &n) || n < 1)
                throw std::runtime_error("no pbuffer-capable OpenGL EGLConfig: " + hex(api_.getError()));
        }
        const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
        context_ = api_.createContext(display_, config, EGL_NO_CONTEXT, contextAttribs);
        if (context_ == EGL_NO_CONTEXT)
            throw std::runtime_error("eglCreateContext (OpenGL 3.3 core) failed: " + hex(api_.getError()));
        if (!surfaceless) {
            const EGLint pb[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
            surface_ = api_.createPbufferSurface(display_, config, pb);
            if (surface_ == EGL_NO_SURFACE) throw std::runtime_error("eglCreatePbufferSurface failed: " + hex(api_.getError()));
        }
        makeCurrent();
        initGl([](const char* name, void* user) {
            return reinterpret_cast<void*>(static_cast<EglApi*>(user)->getProcAddress(name));
        }, &api_);
    }

    void close() {
        if (display_ != EGL_NO_DISPLAY) {
            api_.makeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            if (surface_ != EGL_NO_SURFACE) api_.destroySurface(display_, surface_);
            if (context_ != EGL_NO_CONTEXT) api_.destroyContext(display_, context_);
            if (release(display_)) api_.terminate(display_);
        }
        display_ = EGL_NO_DISPLAY;
        surface_ = EGL_NO_SURFACE;
        context_ = EGL_NO_CONTEXT;
        // libEGL stays loaded: unloading Mesa's driver while its threads wind down is not safe.
    }

    EglApi api_;
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLSurface surface_ = EGL_NO_SURFACE;
    EGLContext context_ = EGL_NO_CONTEXT;
    std::string backend_;
};

}  // namespace

std::unique_ptr<OffscreenContext> createEglContext(int instance) { return std::make_unique<EglContext>(instance); }

}  // namespace ff::detail
