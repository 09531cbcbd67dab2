// GL test support: a context per backend, or a skip that says why. In CI (CI=true) a missing context
// is a failure, not a skip: the GL tests must run there (scripts/setup.sh installs Mesa llvmpipe).
#pragma once
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "raster/gl/offscreen_context.h"
#include "support/test_support.h"

namespace ff::test {

inline const char* backendName(GlBackend b) { return b == GlBackend::Egl ? "egl" : b == GlBackend::OsMesa ? "osmesa" : "auto"; }

// Returns a context or nullptr after recording a skip (locally) or a failure (in CI).
inline std::unique_ptr<OffscreenContext> contextOrSkip(GlBackend backend, std::string& skipReason) {
    try {
        return createOffscreenContext(backend);
    } catch (const std::exception& e) {
        skipReason = std::string("no ") + backendName(backend) + " context: " + e.what();
        return nullptr;
    }
}

}  // namespace ff::test

// Use at the top of a test body: gets `ctx` for `backend` or skips (fails when CI is set).
#define FF_GL_CONTEXT_OR_SKIP(ctx, backend)                                                        \
    std::string ctx##SkipReason;                                                                   \
    auto ctx = ::ff::test::contextOrSkip(backend, ctx##SkipReason);                                \
    if (!ctx) FF_GL_SKIP(ctx##SkipReason);
