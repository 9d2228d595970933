#pragma once
// The nearest point of a procedural primitive's analytic surface (the shapes the exact reference
// intersects, object space) to a point near it, with the surface's outward normal there. The
// CPU references shade points of the tessellated meshes the GPU draws, which lie on chords of the
// analytic surface — up to the tessellation's sag inside it — so a shadow ray cast from such a
// point would meet its own object (a sphere would shadow its lit side). Moving the point onto
// the surface first removes that, and keeps self-shadowing where the shape really has it (the
// torus's inner ring).
#include <glm/glm.hpp>

#include "scene/scene.h"

namespace sl {

struct SurfacePoint {
  glm::dvec3 point;
  glm::dvec3 normal; // outward, unit
};

// `mesh` must be a procedural primitive (not MeshType::Triangles). Points on the surface map to
// themselves (within rounding); the point at a shape's centre, where every direction is nearest,
// maps along +y. On shapes with faces (cube, cylinder, cone) a non-zero `hint`, the normal the
// mesh has at p (object space), picks the face: a mesh vertex on an edge belongs to the face it
// was made for, and a point on a side's chord near a rim to the side, not the nearer cap.
SurfacePoint nearestSurfacePoint(const MeshDesc &mesh, const glm::dvec3 &p,
                                 const glm::dvec3 &hint = glm::dvec3(0.0));

} // namespace sl
