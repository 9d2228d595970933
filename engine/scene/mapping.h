#pragma once
// Two-stage texture mapping on the CPU, per vertex (lecture: S-mapping onto a proxy surface, then
// O-mapping from the proxy to the object). The S-mapping formulas themselves live in
// shaders/include/shadelab/mapping.h, shared with the per-fragment shader path; they are compiled
// here as C++ in float (sl::mapping: the arithmetic the shaders do) and in double (sl::mappingd).
// Conventions, methods and the seam policy: docs/texture-mapping.md.
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

#include "scene/mesh.h"
#include "scene/scene.h"

namespace sl {

// The proxy's canonical frame, the space every function of shaders/include/shadelab/mapping.h
// works in: q = S·R·(p − center) for an object-space point p. R is the minimal rotation that
// carries the unit axis onto +y (the identity when axis = +y; a half turn about x when axis = −y;
// a zero or non-finite axis counts as +y), so u = 0 lies in the direction R⁻¹·(+x). S makes the
// proxy canonical: cylinder diag(1/radius, 1/height, 1/radius), sphere 1/radius, plane
// diag(1/size.x, 1, 1/size.y) (size.x along x, size.y along z), box diag(1/size.x, 1/size.y,
// 1/size.x) (a size.x × size.y × size.x box, size.y along the axis, so every side face shows the
// texture once over size.x across and size.y up). Extents that are not positive count as 1.
// The per-fragment path uploads this matrix (object -> canonical) and calls centroidUv.
glm::mat4 proxyFromObject(const Mapping &mapping);
glm::dmat4 proxyFromObjectDouble(const Mapping &mapping); // the same, as the CPU path uses it

// The generated UV of one object-space point p with normal n (any length; no seam handling), by
// the mapping's method, evaluated in double:
//   centroid:      centroidUv of the shared header (the ray from the centre through p);
//   object normal: the ray p + t·n, t of either sign, meets the proxy; the hit with the smallest
//                  |t| is S-mapped. A ray that misses (parallel to the plane, along the cylinder's
//                  axis, past the sphere or box, n = 0) falls back to the centroid method;
//   proxy normal:  the proxy point whose normal passes through p: the plane's orthogonal
//                  projection, the cylinder's radial one (same angle and height), the sphere's
//                  radial one from its centre, the box's projection onto the face of p's dominant
//                  canonical component.
// Finite for every finite input; u = 0 exactly on the axis and at the poles (undefined angle).
glm::vec2 mappingUv(const Mapping &mapping, glm::vec3 p, glm::vec3 n);

// Replaces every vertex's UV by the mapping's, in the mesh's object space; positions, normals and
// triangle order are unchanged, and the indices stay a valid triangle list. Per triangle:
//   - cylinder, sphere: the corners' u are cut round the circle at their widest gap, i.e. a
//     triangle across the seam gets its small-u corners at u + 1 (u may exceed 1: samplers
//     repeat), or, where that would put its mean u at 1 or above (a corner a rounding error
//     below u = 1), its large-u corners at u − 1; a corner whose angle is undefined (on the
//     axis, at a pole: ρ ≤ 1e-5·|q|) takes the mean u of the triangle's other corners;
//   - box: one face for the whole triangle (the dominant face of its corners' mean proxy point),
//     so a triangle never mixes two faces' coordinates.
// A vertex that two triangles need with different UVs is duplicated (appended at the end); the
// first UV it is given keeps the original vertex, so a mesh that already has seam vertices
// (makeSphere, makeCylinder) grows only where the mapping needs more. Every generated UV is finite.
// Always per vertex: `perFragment` is the renderer's choice to skip this and call centroidUv in
// the shader instead.
void applyMapping(Mesh &mesh, const Mapping &mapping);

} // namespace sl

// The shared S-mapping formulas, in float and in double.
#define SL_FN inline

namespace sl::mapping {
using real = float;
#include "abi/glsl_prelude.h"
#include "shadelab/mapping.h"
} // namespace sl::mapping

#undef SHADELAB_MAPPING_H
namespace sl::mappingd {
using real = double;
#include "abi/glsl_prelude.h"
#include "shadelab/mapping.h"
} // namespace sl::mappingd

#undef SL_FN
