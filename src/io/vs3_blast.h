// The corners of an F 3a (BLAST) surface of a .vs3 file, as NREL/View3D-3.2 src/getdat.c GetVS3Da
// computes them (in double precision; View3D stores them as float): a point (u, v) of the surface's
// plane, whose origin is `origin`, whose front normal points at `azimuth` degrees clockwise from +y
// (north) and is tilted `tilt` degrees from +z (0 faces up, 90 is vertical, 180 faces down), is at
//   origin + (-u cos a - v cos t sin a,  u sin a - v cos t cos a,  v sin t).
// u runs along the plane's bottom edge to the right seen from the front, v up the plane.
#pragma once
#include <array>
#include <span>
#include <vector>

#include "core/vec.h"

namespace ff {

using BlastPoint = std::array<double, 2>;  // (u, v) in the plane

std::vector<Vec3> blastCorners(const Vec3& origin, double azimuth, double tilt, std::span<const BlastPoint> points);

// Shape R: the rectangle width × height from its lower left corner (the origin), as View3D lists it:
// (0, h) (0, 0) (w, 0) (w, h).
std::vector<BlastPoint> blastRectangle(double width, double height);

}  // namespace ff
