// Headless OpenGL contexts (the only code, with the renderer, that sees GL). One small interface, one
// class per platform (EGL: device platform when a GPU driver offers one, surfaceless otherwise;
// OSMesa: core profile), every platform call checked, and no half-built context ever returned: the
// factory throws InputError (exit code 2 in the CLI) with what each platform said.
#pragma once
#include <memory>
#include <string>

#include "raster/gl/gl_functions.h"

namespace ff {

enum class GlBackend { Auto, Egl, OsMesa };

GlBackend parseGlBackend(const std::string& name);  // "auto", "egl", "osmesa"; throws InputError

class OffscreenContext {
public:
    virtual ~OffscreenContext() = default;
    // "egl-device", "egl-surfaceless", "egl-software-device" or "osmesa".
    virtual std::string backend() const = 0;
    virtual void makeCurrent() = 0;

    const gl::Functions& gl() const { return gl_; }
    const std::string& renderer() const { return renderer_; }  // GL_RENDERER
    const std::string& version() const { return version_; }    // GL_VERSION
    const std::string& platformInfo() const { return platformInfo_; }  // e.g. EGL vendor and device

protected:
    // Loads the GL table and reads the strings; throws on a missing function or GL < 3.3.
    void initGl(gl::ProcLoader loader, void* user);
    gl::Functions gl_;
    std::string renderer_, version_, platformInfo_;
};

// Auto tries EGL, then OSMesa. Throws InputError naming every failure. `instance` numbers the
// contexts of one run that draw on threads of their own: without a GPU, EGL gives odd instances
// another display (another llvmpipe rasterizer); the same renderer either way.
std::unique_ptr<OffscreenContext> createOffscreenContext(GlBackend backend, int instance = 0);

// Whether a context of this kind can be created here, with the reason when not (for test skips).
bool offscreenContextAvailable(GlBackend backend, std::string* reason);

namespace detail {
std::unique_ptr<OffscreenContext> createEglContext(int instance);  // throws std::runtime_error with the reason
std::unique_ptr<OffscreenContext> createOsMesaContext();  // throws std::runtime_error with the reason
}  // namespace detail

}  // namespace ff
