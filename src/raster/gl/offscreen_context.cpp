#include "raster/gl/offscreen_context.h"

#include <cstdio>
#include <stdexcept>

#include "core/error.h"

namespace ff {

namespace gl {

std::string loadFunctions(Functions& f, ProcLoader getProc, void* user) {
#define FF_GL_LOAD(type, name)                                              \
    f.name = reinterpret_cast<type>(getProc("gl" #name, user));            \
    if (!f.name) return "gl" #name;
    FF_GL_FUNCTIONS(FF_GL_LOAD)
#undef FF_GL_LOAD
#define FF_GL_LOAD_OPTIONAL(type, name) f.name = reinterpret_cast<type>(getProc("gl" #name, user));
    FF_GL_OPTIONAL_FUNCTIONS(FF_GL_LOAD_OPTIONAL)
#undef FF_GL_LOAD_OPTIONAL
    return "";
}

}  // namespace gl

GlBackend parseGlBackend(const std::string& name) {
    if (name == "auto") return GlBackend::Auto;
    if (name == "egl") return GlBackend::Egl;
    if (name == "osmesa") return GlBackend::OsMesa;
    throw InputError::ofParameter("GL backend", "unknown backend '" + name + "' (expected auto, egl or osmesa)");
}

void OffscreenContext::initGl(gl::ProcLoader loader, void* user) {
    const std::string missing = gl::loadFunctions(gl_, loader, user);
    if (!missing.empty()) throw std::runtime_error("GL entry point " + missing + " is missing");
    const auto str = [&](GLenum e) {
        const GLubyte* s = gl_.GetString(e);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
    };
    renderer_ = str(GL_RENDERER);
    version_ = str(GL_VERSION);
    GLint major = 0, minor = 0;
    gl_.GetIntegerv(GL_MAJOR_VERSION, &major);
    gl_.GetIntegerv(GL_MINOR_VERSION, &minor);
    if (major * 10 + minor < 33)
        throw std::runtime_error("OpenGL " + std::to_string(major) + "." + std::to_string(minor) +
                                 " is too old (3.3 core is needed): " + version_);
}

std::unique_ptr<OffscreenContext> createOffscreenContext(GlBackend backend, int instance) {
    std::string why;
    if (backend == GlBackend::Egl || backend == GlBackend::Auto) {
        try {
            return detail::createEglContext(instance);
        } catch (const std::exception& e) {
            why += std::string("EGL: ") + e.what();
        }
    }
    if (backend == GlBackend::OsMesa || backend == GlBackend::Auto) {
        try {
            return detail::createOsMesaContext();
        } catch (const std::exception& e) {
            why += std::string(why.empty() ? "" : "; ") + "OSMesa: " + e.what();
        }
    }
    throw InputError::ofParameter("GL backend",
                     "no headless OpenGL 3.3 core context could be created (" + why +
                         "). Install Mesa (scripts/setup.sh does) or use an analytic method.");
}

bool offscreenContextAvailable(GlBackend backend, std::string* reason) {
    try {
        createOffscreenContext(backend);
        return true;
    } catch (const std::exception& e) {
        if (reason) *reason = e.what();
        return false;
    }
}

}  // namespace ff
