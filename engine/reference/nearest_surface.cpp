#include "reference/nearest_surface.h"

#include <algorithm>
#include <cmath>

namespace sl {
namespace {

using glm::dvec2;
using glm::dvec3;

// The unit vector along v, or `fallback` where v has no direction.
dvec3 unitOr(const dvec3 &v, const dvec3 &fallback) {
  const double l = glm::length(v);
  return l > 0.0 ? v / l : fallback;
}

SurfacePoint onSphere(double radius, const dvec3 &p) {
  const dvec3 n = unitOr(p, dvec3(0, 1, 0));
  return {radius * n, n};
}

// The box [−h, h]³: the face of the hint's largest component, else the face the point is
// nearest to; the point clamped into the box and put on that face.
SurfacePoint onCube(double h, const dvec3 &p, const dvec3 &hint) {
  const dvec3 c = glm::clamp(p, dvec3(-h), dvec3(h));
  const dvec3 &by = hint != dvec3(0.0) ? hint : c;
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(by[a]) > std::abs(by[axis])) axis = a;
  dvec3 q = c, n(0.0);
  q[axis] = std::copysign(h, by[axis]);
  n[axis] = std::copysign(1.0, by[axis]);
  return {q, n};
}

// Whether the hint (if any) says the point is on a side rather than a cap: mostly horizontal.
bool onSideByHint(const dvec3 &hint, bool nearerSide) {
  if (hint == dvec3(0.0)) return nearerSide;
  return std::abs(hint.y) < glm::length(hint) * 0.7071;
}

// Side x² + z² = r² for |y| ≤ h, caps y = ±h for ρ ≤ r: whichever is nearer.
SurfacePoint onCylinder(double radius, double h, const dvec3 &p, const dvec3 &hint) {
  const double rho = std::sqrt(p.x * p.x + p.z * p.z);
  const dvec3 radial = rho > 0.0 ? dvec3(p.x / rho, 0, p.z / rho) : dvec3(1, 0, 0);
  const double toSide = std::abs(radius - rho), toCap = std::abs(h - std::abs(p.y));
  if (onSideByHint(hint, toSide <= toCap))
    return {dvec3(radius * radial.x, std::clamp(p.y, -h, h), radius * radial.z), radial};
  const double y = std::copysign(h, p.y), r = std::min(rho, radius);
  return {dvec3(r * radial.x, y, r * radial.z), dvec3(0, std::copysign(1.0, p.y), 0)};
}

// Side from the base rim (ρ = r, y = −h/2) to the apex (0, h/2), base disc y = −h/2.
SurfacePoint onCone(double radius, double height, const dvec3 &p, const dvec3 &hint) {
  const double half = 0.5 * height;
  const double rho = std::sqrt(p.x * p.x + p.z * p.z);
  const dvec3 radial = rho > 0.0 ? dvec3(p.x / rho, 0, p.z / rho) : dvec3(1, 0, 0);
  // In the half-plane (ρ, y): the nearest point of the slant segment a → b.
  const dvec2 a(radius, -half), b(0.0, half), q(rho, p.y);
  const double s = std::clamp(glm::dot(q - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
  const dvec2 onSlant = a + s * (b - a);
  const double toSide = glm::length(q - onSlant), toBase = std::abs(p.y + half);
  // The base faces −y; the side's normals all point up (by radius/slant), so a hint that points
  // down is the base's.
  const bool side = hint == dvec3(0.0) ? toSide <= toBase : hint.y > -0.5 * glm::length(hint);
  if (side && s < 1.0) {
    // The slant's outward normal in (ρ, y) is (height, radius), normalised.
    const dvec2 n = glm::normalize(dvec2(height, radius));
    return {dvec3(onSlant.x * radial.x, onSlant.y, onSlant.x * radial.z),
            dvec3(n.x * radial.x, n.y, n.x * radial.z)};
  }
  if (side) return {dvec3(0, half, 0), dvec3(0, 1, 0)}; // the apex
  const double r = std::min(rho, radius);
  return {dvec3(r * radial.x, -half, r * radial.z), dvec3(0, -1, 0)};
}

// Ring radius R around y, tube radius r: from the nearest point of the ring circle outwards.
SurfacePoint onTorus(double ring, double tube, const dvec3 &p) {
  const double rho = std::sqrt(p.x * p.x + p.z * p.z);
  const dvec3 radial = rho > 0.0 ? dvec3(p.x / rho, 0, p.z / rho) : dvec3(1, 0, 0);
  const dvec3 centre = ring * radial;
  const dvec3 n = unitOr(p - centre, dvec3(0, 1, 0));
  return {centre + tube * n, n};
}

} // namespace

SurfacePoint nearestSurfacePoint(const MeshDesc &mesh, const dvec3 &p, const dvec3 &hint) {
  switch (mesh.type) {
  case MeshType::Sphere:
  case MeshType::Icosphere:
    return onSphere(mesh.radius, p);
  case MeshType::Plane: {
    const dvec2 half = 0.5 * dvec2(mesh.planeSize);
    return {dvec3(std::clamp(p.x, -half.x, half.x), 0.0, std::clamp(p.z, -half.y, half.y)),
            dvec3(0, 1, 0)};
  }
  case MeshType::Cube:
    return onCube(0.5 * double(mesh.size), p, hint);
  case MeshType::Cylinder:
    return onCylinder(mesh.radius, 0.5 * double(mesh.height), p, hint);
  case MeshType::Cone:
    return onCone(mesh.radius, mesh.height, p, hint);
  case MeshType::Torus:
    return onTorus(mesh.radius, mesh.tube, p);
  case MeshType::Triangles:
    break;
  }
  return {p, dvec3(0, 1, 0)};
}

} // namespace sl
