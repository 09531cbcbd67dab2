// A pinhole camera: where it stands and looks, its vertical field of view and the image size, and the
// rays through the image that the rasterizer and the shading share.
#pragma once
#include "core/scene.h"

namespace ff {

struct Camera {
    Vec3 eye{0.0}, target{0.0}, up{0.0, 0.0, 1.0};  // absolute coordinates; up need not be orthogonal
    double fovY = 40.0;                             // vertical field of view, degrees, in (0, 180)
    int width = 512, height = 512;                  // pixels
};

// Throws InputError::ofParameter for a camera that looks nowhere ("camera": eye on the target, up along
// the view, a coordinate not finite), a field of view outside (0, 180) degrees ("field of view"), an
// image with no pixel or more than 16384 a side ("image size").
void checkCamera(const Camera& camera);

// The camera on the ray from the centre of the scene's bounding box along `direction` (towards the eye),
// just far enough that the whole box is in view with a 3% margin. Checks the field of view and the image
// size as checkCamera does.
Camera framingCamera(const Scene& scene, const Vec3& direction, const Vec3& up, double fovY, int width, int height);

// The camera in the scene's coordinates (relative to Scene::origin), with an orthonormal frame.
struct CameraFrame {
    Vec3 eye{0.0};
    Vec3 right{1, 0, 0}, up{0, 0, 1}, forward{0, 1, 0};
    double tanHalfX = 1.0, tanHalfY = 1.0;
    int width = 1, height = 1;
    // The (unnormalised) direction through the image point (x, y) in pixels: (0, 0) the top-left corner of
    // the image, x to the right, y down; forward has length 1 along it.
    Vec3 direction(double x, double y) const {
        const double sx = (2.0 * x / width - 1.0) * tanHalfX, sy = (1.0 - 2.0 * y / height) * tanHalfY;
        return forward + sx * right + sy * up;
    }
};
CameraFrame cameraFrame(const Camera& camera, const Scene& scene);

}  // namespace ff
