// From the patches' radiosity to a linear image: each sample shows the radiosity of the patch it sees,
// flat (the patch's value) or smooth (values at the patch's vertices, averaged over the neighbouring
// patches, interpolated across it by mean value coordinates), and each pixel averages its samples.
// Radiosity is the radiance of a diffuse surface times π, so the image is proportional to radiance.
#pragma once
#include <span>
#include <vector>

#include "core/scene.h"
#include "render/camera.h"
#include "render/materials.h"
#include "render/rasterizer.h"

namespace ff {

struct LinearImage {
    int width = 0, height = 0;
    std::vector<Rgb> pixels;      // row-major from the top row, linear; 0 where nothing is seen
    std::vector<float> coverage;  // per pixel: the fraction of its S² <= 64 samples that see a patch (float ample)
};

// Smooth shading's corner values: for each patch, per vertex, the area-weighted mean radiosity of the
// patches of the same surface that share the vertex's position (within 1e-9 of the scene's size) and
// whose planes are within kSmoothingAngle degrees of its own. Creases and surface boundaries (a red wall
// on a white floor, a light in its ceiling) stay sharp.
inline constexpr double kSmoothingAngle = 30.0;
std::vector<std::vector<Rgb>> vertexRadiosity(const Scene& scene, std::span<const Rgb> radiosity);

// Mean value coordinates (Floater 2003) of `point` in the planar polygon with unit normal `normal`:
// weights that sum to 1, reproduce linear functions, are the barycentric coordinates on a triangle and
// the linear interpolation along an edge; defined for convex and concave polygons. Resized to the
// polygon's vertex count.
void meanValueWeights(std::span<const Vec3> polygon, const Vec3& normal, const Vec3& point,
                      std::vector<double>& weights);

// The image of the samples. corners: vertexRadiosity's, for smooth shading; empty: flat.
LinearImage shadeImage(const Scene& scene, const CameraFrame& camera, const SampleBuffer& samples,
                       std::span<const Rgb> radiosity, const std::vector<std::vector<Rgb>>& corners);

}  // namespace ff
