// Vectors in double precision (GLM). Everything geometric in ff::core is double; the GL layer
// converts to float only after subtracting the scene's centre.
#pragma once
#include <glm/vec3.hpp>
#include <glm/geometric.hpp>

namespace ff {
using Vec3 = glm::dvec3;
using glm::cross;
using glm::dot;
using glm::length;
}  // namespace ff
