#include "raster/gl/item_buffer_renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "core/polygon.h"
#include "ff_shaders.h"

namespace ff {

namespace {

using Clock = std::chrono::steady_clock;

void check(const gl::Functions& gl, const char* what) {
    const GLenum e = gl.GetError();
    if (e != GL_NO_ERROR) throw std::runtime_error(std::string(what) + " failed: GL error " + std::to_string(e));
}

GLuint compile(const gl::Functions& gl, GLenum type, const char* source, const char* name) {
    const GLuint s = gl.CreateShader(type);
    gl.ShaderSource(s, 1, &source, nullptr);
    gl.CompileShader(s);
    GLint ok = 0;
    gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
        gl.DeleteShader(s);
        throw std::runtime_error(std::string("compiling ") + name + ": " + log);
    }
    return s;
}

// The item-buffer vertex shader with `fragment`, linked.
GLuint link(const gl::Functions& gl, const char* fragment, const char* fragmentName) {
    const GLuint vs = compile(gl, GL_VERTEX_SHADER, shaders::kItemBufferVert, "shaders/item_buffer.vert");
    const GLuint fs = compile(gl, GL_FRAGMENT_SHADER, fragment, fragmentName);
    const GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.LinkProgram(program);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint linked = 0;
    gl.GetProgramiv(program, GL_LINK_STATUS, &linked);
    if (!linked) {
        char log[2048] = {};
        gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
        gl.DeleteProgram(program);
        throw std::runtime_error(std::string("linking the item-buffer program with ") + fragmentName + ": " + log);
    }
    return program;
}

// Spreads the low 21 bits of v over every third bit (Morton order).
uint64_t spread(uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

using Mat4 = std::array<double, 16>;  // column-major, as GL wants

Mat4 multiply(const Mat4& a, const Mat4& b) {
    Mat4 r{};
    for (int c = 0; c < 4; ++c)
        for (int rr = 0; rr < 4; ++rr) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a[k * 4 + rr] * b[c * 4 + k];
            r[c * 4 + rr] = s;
        }
    return r;
}

// Triangles per culling cluster: fine enough that small scenes cull, coarse enough that the per-face
// CPU test stays far below the draw cost of big ones.
size_t clusterSize(size_t triangles) { return std::clamp<size_t>(triangles / 256, 1, 64); }

}  // namespace

ItemBufferRenderer::ItemBufferRenderer(OffscreenContext& context, const Scene& scene, const ItemBufferLayout& layout,
                                       int batchCapacity)
    : context_(context),
      gl_(context.gl()),
      layout_(layout),
      batchCapacity_(std::clamp(batchCapacity, 1, std::max(1, 16384 / std::max(1, layout.width)))) {
    context_.makeCurrent();
    // Triangles in Morton order of their centroids, so consecutive runs are compact clusters.
    struct Tri {
        std::array<Vec3, 3> v;
        uint32_t id;
        uint32_t layer;
        bool coincident;  // drawn with the coincident program (core/coincidence.h)
        uint64_t key;
    };
    std::vector<Tri> tris;
    Vec3 lo{1e300}, hi{-1e300};
    for (const Vec3& v : scene.vertices) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
    }
    for (const Patch& p : scene.patches)
        for (const Vec3& v : p.vertices) {
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    sceneSize_ = std::max(length(hi - lo), 1e-300);
    for (size_t i = 0; i < scene.patches.size(); ++i) {
        const Patch& p = scene.patches[i];
        const bool coincident = !p.twins.empty() || p.base >= 0;
        for (const auto& t : triangulatePolygon(p.vertices, p.normal)) {
            Tri tri{{p.vertices[t[0]], p.vertices[t[1]], p.vertices[t[2]]}, uint32_t(i), uint32_t(p.layer), coincident, 0};
            const Vec3 c = (tri.v[0] + tri.v[1] + tri.v[2]) / 3.0;
            const Vec3 q = (c - lo) / std::max(sceneSize_, 1e-300) * double(1 << 20);
            tri.key = spread(uint64_t(q.x)) | spread(uint64_t(q.y)) << 1 | spread(uint64_t(q.z)) << 2;
            tris.push_back(tri);
        }
    }
    // The plain triangles first, then the coincident ones, each run in Morton order.
    std::stable_sort(tris.begin(), tris.end(), [](const Tri& a, const Tri& b) {
        return a.coincident != b.coincident ? b.coincident : a.key < b.key;
    });
    struct Vertex {
        float x, y, z;
        uint32_t id;
        uint32_t layer;
    };
    std::vector<Vertex> vertices;
    vertices.reserve(tris.size() * 3);
    const size_t perCluster = clusterSize(tris.size());
    for (size_t k = 0; k < tris.size();) {
        Cluster c{Vec3{1e300}, Vec3{-1e300}, GLint(3 * k), 0, tris[k].coincident};
        size_t t = k;
        for (; t < std::min(tris.size(), k + perCluster) && tris[t].coincident == c.coincident; ++t) {
            for (const Vec3& v : tris[t].v) {
                c.lo = glm::min(c.lo, v);
                c.hi = glm::max(c.hi, v);
                vertices.push_back({float(v.x), float(v.y), float(v.z), tris[t].id, tris[t].layer});
            }
            c.count += 3;
        }
        k = t;
        hasCoincident_ = hasCoincident_ || c.coincident;
        // Float positions: widen the box by their rounding so culling stays conservative.
        const Vec3 pad{1e-6 * sceneSize_};
        c.lo -= pad;
        c.hi += pad;
        clusters_.push_back(c);
    }

    // The eye offset is chosen per receiver (drawReceiver, core/eye_placement.h): 1e-3 of the distance
    // to the nearest patch in front, at most 1e-6 of the scene's size, at least the float resolution of
    // the positions there. With reversed-Z float depth the precision of depth is relative to distance
    // whatever the near plane, so the near plane sits at 1e-3 of the eye offset: at most 1e-6 of the
    // clearance, far inside the nearest patch's distance along any face's axis (≥ clearance / 14.2 for
    // the plane of half-width 10). Without clip control (GL < 4.5) a standard depth range needs the near
    // plane at half the eye offset.
    far_ = 4.0 * sceneSize_;
    reversedDepth_ = gl_.ClipControl != nullptr;
    placer_ = std::make_unique<EyePlacer>(scene, sceneSize_);

    program_ = link(gl_, shaders::kItemBufferFrag, "shaders/item_buffer.frag");
    viewProjectionLocation_ = gl_.GetUniformLocation(program_, "viewProjection");
    if (hasCoincident_) {
        coincidentProgram_ = link(gl_, shaders::kItemBufferCoincidentFrag, "shaders/item_buffer_coincident.frag");
        coincidentViewProjectionLocation_ = gl_.GetUniformLocation(coincidentProgram_, "viewProjection");
        gl_.UseProgram(coincidentProgram_);
        gl_.Uniform1i(gl_.GetUniformLocation(coincidentProgram_, "reversedDepth"), reversedDepth_ ? 1 : 0);
    }

    gl_.GenVertexArrays(1, &vao_);
    gl_.BindVertexArray(vao_);
    gl_.GenBuffers(1, &vbo_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(Vertex)), vertices.data(), GL_STATIC_DRAW);
    gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    gl_.EnableVertexAttribArray(0);
    gl_.VertexAttribIPointer(1, 1, GL_UNSIGNED_INT, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, id)));
    gl_.EnableVertexAttribArray(1);
    gl_.VertexAttribIPointer(2, 1, GL_UNSIGNED_INT, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, layer)));
    gl_.EnableVertexAttribArray(2);
    check(gl_, "uploading the scene");

    gl_.GenFramebuffers(1, &fbo_);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.GenRenderbuffers(1, &colour_);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, colour_);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_R32UI, layout_.width * batchCapacity_, layout_.height);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    gl_.GenRenderbuffers(1, &depth_);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, depth_);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, layout_.width * batchCapacity_, layout_.height);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    const GLenum status = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("item-buffer framebuffer incomplete: status " + std::to_string(status));
    const GLenum drawBuffer = GL_COLOR_ATTACHMENT0;
    gl_.DrawBuffers(1, &drawBuffer);
    gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 4);
    gl_.Enable(GL_DEPTH_TEST);
    gl_.Enable(GL_SCISSOR_TEST);
    gl_.Disable(GL_CULL_FACE);  // back faces occlude
    if (reversedDepth_) {
        gl_.ClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
        gl_.DepthFunc(GL_GREATER);
    } else {
        gl_.DepthFunc(GL_LESS);
    }
    gl_.UseProgram(program_);
    check(gl_, "setting up the item-buffer framebuffer");
}

ItemBufferRenderer::~ItemBufferRenderer() {
    context_.makeCurrent();
    if (depth_) gl_.DeleteRenderbuffers(1, &depth_);
    if (colour_) gl_.DeleteRenderbuffers(1, &colour_);
    if (fbo_) gl_.DeleteFramebuffers(1, &fbo_);
    if (vbo_) gl_.DeleteBuffers(1, &vbo_);
    if (vao_) gl_.DeleteVertexArrays(1, &vao_);
    if (program_) gl_.DeleteProgram(program_);
    if (coincidentProgram_) gl_.DeleteProgram(coincidentProgram_);
}

void ItemBufferRenderer::render(const Vec3& point, const Vec3& normal, std::vector<uint32_t>& ids,
                                std::vector<float>& depth) {
    render(point, normal, ids);
    depth.resize(ids.size());
    gl_.ReadPixels(0, 0, layout_.width, layout_.height, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
    check(gl_, "reading back depth");
    for (float& d : depth) {
        if (reversedDepth_) {  // d = near / distance, 0 = cleared
            d = d > 0.0f ? float(near_ / double(d)) : std::numeric_limits<float>::infinity();
        } else {  // window depth of a perspective frustum, 1 = cleared
            const double z = 2.0 * double(d) - 1.0;
            d = d < 1.0f ? float(2.0 * near_ * far_ / (far_ + near_ - z * (far_ - near_)))
                         : std::numeric_limits<float>::infinity();
        }
    }
}

void ItemBufferRenderer::clear(int tiles) {
    const GLuint clearValue[4] = {kNoPatch, 0, 0, 0};
    const float clearDepth = reversedDepth_ ? 0.0f : 1.0f;
    // One clear of the whole region: llvmpipe clears whole bins fast, scissored sub-rectangles slowly.
    gl_.Scissor(0, 0, layout_.width * tiles, layout_.height);
    gl_.ClearBufferuiv(GL_COLOR, 0, clearValue);
    gl_.ClearBufferfv(GL_DEPTH, 0, &clearDepth);
}

void ItemBufferRenderer::drawReceiver(const Vec3& point, const Vec3& normal, int tileX) {
    Vec3 u, v;
    tangentFrame(normal, u, v);
    last_ = placer_->place(point, normal);
    eyeStats_.add(last_);
    near_ = reversedDepth_ ? 1e-3 * last_.offset : 0.5 * last_.offset;
    const Vec3 eye = last_.eye;
    const auto toWorld = [&](const Vec3& a) { return a.x * u + a.y * v + a.z * normal; };

    // Clusters entirely behind the tangent plane (or on it) are invisible from every face.
    std::vector<char> ahead(clusters_.size());
    size_t totalVertices = 0;
    for (size_t c = 0; c < clusters_.size(); ++c) {
        const Cluster& k = clusters_[c];
        double best = -1e300;
        for (int corner = 0; corner < 8; ++corner) {
            const Vec3 q{corner & 1 ? k.hi.x : k.lo.x, corner & 2 ? k.hi.y : k.lo.y, corner & 4 ? k.hi.z : k.lo.z};
            best = std::max(best, dot(normal, q - eye));
        }
        ahead[c] = best > 0.0;
        totalVertices += size_t(k.count);
    }

    const auto t0 = Clock::now();
    for (const FaceRect& face : layout_.faces) {
        const Vec3 f = toWorld(face.forward), r = toWorld(face.right), up = toWorld(face.up);
        // View: rows right, up, -forward; eye at the origin of the view.
        Mat4 view{r.x, up.x, -f.x, 0, r.y, up.y, -f.y, 0, r.z, up.z, -f.z, 0,
                  -dot(r, eye), -dot(up, eye), dot(f, eye), 1};
        const double l = -face.sMax * near_, rr = face.sMax * near_, b = face.tMin * near_, t = face.tMax * near_;
        Mat4 proj{};
        proj[0] = 2 * near_ / (rr - l);
        proj[5] = 2 * near_ / (t - b);
        proj[8] = (rr + l) / (rr - l);
        proj[9] = (t + b) / (t - b);
        proj[11] = -1;
        if (reversedDepth_) {  // infinite far plane, depth = near / distance
            proj[10] = 0;
            proj[14] = near_;
        } else {
            proj[10] = -(far_ + near_) / (far_ - near_);
            proj[14] = -2 * far_ * near_ / (far_ - near_);
        }
        const Mat4 vp = multiply(proj, view);

        // Side planes of the face's frustum through the eye: keep a cluster unless it is wholly
        // outside one of them (or behind the eye along forward).
        const Vec3 inward[5] = {
            face.sMax * f + r,          // s >= -sMax  (left)
            face.sMax * f - r,          // s <=  sMax  (right)
            up - face.tMin * f,         // t >= tMin   (bottom)
            face.tMax * f - up,         // t <= tMax   (top)
            f,                          // in front of the eye
        };
        for (DrawRanges& group : ranges_) {
            group.firsts.clear();
            group.counts.clear();
        }
        size_t submitted = 0;
        for (size_t c = 0; c < clusters_.size(); ++c) {
            if (!ahead[c]) continue;
            const Cluster& k = clusters_[c];
            bool outside = false;
            for (const Vec3& pl : inward) {
                double best = -1e300;
                for (int corner = 0; corner < 8; ++corner) {
                    const Vec3 q{corner & 1 ? k.hi.x : k.lo.x, corner & 2 ? k.hi.y : k.lo.y,
                                 corner & 4 ? k.hi.z : k.lo.z};
                    best = std::max(best, dot(pl, q - eye));
                }
                if (best < 0.0) {
                    outside = true;
                    break;
                }
            }
            if (outside) continue;
            DrawRanges& group = ranges_[k.coincident ? 1 : 0];
            if (!group.counts.empty() && group.firsts.back() + group.counts.back() == k.first) {
                group.counts.back() += k.count;  // merge adjacent runs into one draw range
            } else {
                group.firsts.push_back(k.first);
                group.counts.push_back(k.count);
            }
            submitted += size_t(k.count);
        }
        stats_.trianglesSubmitted += submitted / 3;
        stats_.trianglesCulled += (totalVertices - submitted) / 3;
        if (ranges_[0].counts.empty() && ranges_[1].counts.empty()) {
            ++stats_.facesSkipped;
            continue;
        }
        ++stats_.facesDrawn;
        std::array<float, 16> m;
        for (int k = 0; k < 16; ++k) m[k] = float(vp[k]);
        gl_.Viewport(tileX + face.x0, face.y0, face.width, face.height);
        gl_.Scissor(tileX + face.x0, face.y0, face.width, face.height);
        for (int g = 0; g < 2; ++g) {
            const DrawRanges& group = ranges_[g];
            if (group.counts.empty()) continue;
            if (hasCoincident_) gl_.UseProgram(g == 0 ? program_ : coincidentProgram_);
            gl_.UniformMatrix4fv(g == 0 ? viewProjectionLocation_ : coincidentViewProjectionLocation_, 1, GL_FALSE,
                                 m.data());
            gl_.MultiDrawArrays(GL_TRIANGLES, group.firsts.data(), group.counts.data(), GLsizei(group.counts.size()));
        }
    }
    stats_.drawSeconds += std::chrono::duration<double>(Clock::now() - t0).count();
    ++stats_.receivers;
}

void ItemBufferRenderer::render(const Vec3& point, const Vec3& normal, std::vector<uint32_t>& ids) {
    clear(1);
    drawReceiver(point, normal, 0);
    const auto t0 = Clock::now();
    if (synchronousTiming_) gl_.Finish();
    const auto t1 = Clock::now();
    ids.resize(size_t(layout_.width) * size_t(layout_.height));
    gl_.ReadPixels(0, 0, layout_.width, layout_.height, GL_RED_INTEGER, GL_UNSIGNED_INT, ids.data());
    check(gl_, "rendering an item buffer");
    const auto t2 = Clock::now();
    stats_.drawSeconds += std::chrono::duration<double>(t1 - t0).count();
    stats_.readSeconds += std::chrono::duration<double>(t2 - t1).count();
}

void ItemBufferRenderer::renderBatch(const Vec3* points, const Vec3* normals, size_t count,
                                     std::vector<uint32_t>* ids) {
    FF_CHECK(count, <=, size_t(batchCapacity_));
    if (count == 0) return;
    clear(int(count));
    for (size_t r = 0; r < count; ++r) drawReceiver(points[r], normals[r], int(r) * layout_.width);
    const auto t0 = Clock::now();
    if (synchronousTiming_) gl_.Finish();
    const auto t1 = Clock::now();
    const size_t w = size_t(layout_.width), h = size_t(layout_.height), stride = w * count;
    staging_.resize(stride * h);
    gl_.ReadPixels(0, 0, GLsizei(stride), layout_.height, GL_RED_INTEGER, GL_UNSIGNED_INT, staging_.data());
    check(gl_, "rendering a batch of item buffers");
    for (size_t r = 0; r < count; ++r) {
        ids[r].resize(w * h);
        for (size_t y = 0; y < h; ++y)
            std::copy_n(staging_.data() + y * stride + r * w, w, ids[r].data() + y * w);
    }
    const auto t2 = Clock::now();
    stats_.drawSeconds += std::chrono::duration<double>(t1 - t0).count();
    stats_.readSeconds += std::chrono::duration<double>(t2 - t1).count();
}

}  // namespace ff
