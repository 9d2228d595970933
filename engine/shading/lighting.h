#pragma once
// The reflection model of shaders/include/shadelab/lighting.h, compiled as C++ for the CPU
// references: sl::shading::shadeLights (float, the same arithmetic the shaders do) and
// sl::shadingd::shadeLights (double, for the exact reference). Also the shared object-to-world
// helpers of shaders/include/shadelab/surface.h.
#include <glm/glm.hpp>

#include "shading/shared_types.h"

#define SL_FN inline
#define SL_LIGHTS_PARAMS , const GpuFrame &frame
#define SL_LIGHT(i) frame.lights[i]
#define SL_NUM_AMBIENT frame.lightCounts.x
#define SL_NUM_DIRECTIONAL frame.lightCounts.y
#define SL_NUM_POINT frame.lightCounts.z
#define SL_NUM_SPOT frame.lightCounts.w
#define SL_AMBIENT_SUM vec3(frame.ambientSum)
#define SL_SPECULAR_MODEL(m) uint(m.diffuse.w)
#define SL_NAIVE 0u // the CPU reference is always the guarded model
#define SL_LIGHTS_ARGS , frame
#define SL_ENVIRONMENT frame.environment
// The same condition the renderer turns into the pipeline's specialization constant.
#define SL_ENVIRONMENT_ON(m)                                                                       \
  (frame.environment.horizon.w > real(0.5) && (m.effects.x > real(0) || m.effects.y > real(0)))

namespace sl::shading {
using namespace sl::gpu;
using real = float;
using glm::clamp, glm::dot, glm::inversesqrt, glm::max, glm::min, glm::mix, glm::pow, glm::reflect,
    glm::refract;
#include "shadelab/lighting.h"
#include "shadelab/surface.h"
#include "shadelab/environment.h"
} // namespace sl::shading

#undef SHADELAB_LIGHTING_H
#undef SHADELAB_SURFACE_H
#undef SHADELAB_ENVIRONMENT_H
namespace sl::shadingd {
using namespace sl::gpud;
using real = double;
using glm::clamp, glm::dot, glm::inversesqrt, glm::max, glm::min, glm::mix, glm::pow, glm::reflect,
    glm::refract;
#include "shadelab/lighting.h"
#include "shadelab/surface.h"
#include "shadelab/environment.h"
} // namespace sl::shadingd

#undef SL_FN
#undef SL_LIGHTS_PARAMS
#undef SL_LIGHT
#undef SL_NUM_AMBIENT
#undef SL_NUM_DIRECTIONAL
#undef SL_NUM_POINT
#undef SL_NUM_SPOT
#undef SL_AMBIENT_SUM
#undef SL_SPECULAR_MODEL
#undef SL_NAIVE
#undef SL_LIGHTS_ARGS
#undef SL_ENVIRONMENT
#undef SL_ENVIRONMENT_ON
