#include "core/scene_hash.h"

#include <bit>
#include <cstdio>

namespace ff {

namespace {

class Fnv1a64 {
public:
    void add(uint64_t x) {
        for (int k = 0; k < 8; ++k) {  // little-endian byte order on every host
            h_ ^= (x >> (8 * k)) & 0xffu;
            h_ *= 0x100000001b3ull;
        }
    }
    void add(double x) { add(std::bit_cast<uint64_t>(x == 0.0 ? 0.0 : x)); }
    void add(const Vec3& v) {
        add(v.x);
        add(v.y);
        add(v.z);
    }
    uint64_t value() const { return h_; }

private:
    uint64_t h_ = 0xcbf29ce484222325ull;
};

}  // namespace

uint64_t sceneHash(const Scene& scene) {
    Fnv1a64 h;
    h.add(uint64_t(scene.patches.size()));
    h.add(scene.origin);
    for (const Patch& p : scene.patches) {
        h.add(uint64_t(p.vertices.size()));
        for (const Vec3& v : p.vertices) h.add(v);
    }
    return h.value();
}

namespace {
std::string hashText(uint64_t h) {
    char text[32];
    std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
    return text;
}
}  // namespace

std::string sceneHashString(const Scene& scene) { return hashText(sceneHash(scene)); }

std::string matrixHashString(const Matrix& f) {
    Fnv1a64 h;
    h.add(uint64_t(f.n));
    for (double x : f.values) h.add(std::bit_cast<uint64_t>(x));
    return hashText(h.value());
}

}  // namespace ff
