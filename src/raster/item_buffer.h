// Item buffers and their layouts, shared by the GL renderers (which fill them) and the CPU code (delta
// form-factor tables, reduction, EXR dumps, golden tests), which never touches GL.
//
// Receiver frame: unit normal n and two tangents u, v with u × v = n. A face looks along `forward`;
// a pixel centre at face coordinates (s, t) sees direction forward + s·right + t·up (not normalised).
//   hemicube top:   forward n,  right -u, up  v, s ∈ [-1, 1], t ∈ [-1, 1], N × N pixels
//   hemicube sides: forward ±u, ±v; up n; right = forward × n; s ∈ [-1, 1], t ∈ [0, 1], N × N/2 pixels
//   single plane:   as the top face with s, t ∈ [-a, a] (a = half-width of the plane at distance 1)
// Atlas (one framebuffer, one readback): width N, height 3N for the hemicube:
//   rows [0, N) top; [N, 1.5N) +u; [1.5N, 2N) -u; [2N, 2.5N) +v; [2.5N, 3N) -v.
// Single plane: N × N. Rows are bottom-up (GL order): row 0 is t minimal. N must be even.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/sampling.h"
#include "core/vec.h"

namespace ff {

enum class ProjectionMethod { Hemicube, Plane };

// One reserved ID: the pixel saw nothing (clear value of the R32UI target).
inline constexpr uint32_t kNoPatch = 0xffffffffu;
// The other: the nearest surface along the pixel's ray was seen from its back. It occludes what lies
// behind it but belongs to no patch (one-sided patches: a back face receives and emits nothing).
inline constexpr uint32_t kBackFace = 0xfffffffeu;

struct FaceRect {
    int x0, y0, width, height;  // pixels in the atlas
    Vec3 forward, right, up;    // in the receiver frame (u, v, n) = x, y, z
    double tMin, tMax;          // vertical face coordinate range (s spans [-sMax, sMax])
    double sMax;
};

struct ItemBufferLayout {
    ProjectionMethod method = ProjectionMethod::Hemicube;
    int resolution = 0;        // N
    double planeHalfWidth = 0;  // a, single plane only
    int width = 0, height = 0;  // atlas size in pixels
    std::vector<FaceRect> faces;  // 5 for the hemicube (top, +u, -u, +v, -v), 1 for the plane

    static ItemBufferLayout hemicube(int n);  // n even, >= 2
    static ItemBufferLayout plane(int n, double halfWidth);
    std::string describe() const;  // e.g. "hemicube atlas 128x384: top, +u, -u, +v, -v"
};

// Face coordinates of a position x ∈ [0, width] (columns) or y ∈ [0, height] (rows) in pixels: boundary k
// at x = k, the centre of pixel i at x = i + 0.5. A range symmetric about 0 is mapped antisymmetrically
// (s(width - x) = -s(x) exactly), so that mirrored pixels get bit-identical weights.
double faceS(const FaceRect& face, double x);
double faceT(const FaceRect& face, double y);

// tangentFrame(n, u, v), the receivers' orthonormal frame, is in core/sampling.h.

}  // namespace ff
