// The CPU references' shadow rays on tessellated meshes (reference/nearest_surface.h,
// exact_reference.h makeMeshShadowRays): the points the raster reference shades lie on the
// meshes, inside the analytic surfaces by up to the tessellation's sag, and a shadow ray from
// there must not meet its own object (it did: `shadelab check data/scenes/shadows.json` drew the
// jade sphere and the steel torus almost black, issue 16), nor a surface the point merely
// touches (a box's bottom edge standing on a floor was shadowed by the floor).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include "reference/exact_reference.h"
#include "reference/nearest_surface.h"
#include "reference/raster_reference.h"
#include "scene/mesh.h"
#include "scene/primitives.h"
#include "scene/transform.h"

namespace sl {
namespace {

MeshDesc desc(MeshType type) {
  MeshDesc d;
  d.type = type;
  d.radius = 0.75f;
  d.tube = 0.2f;
  d.height = 1.5f;
  d.size = 1.2f;
  d.planeSize = {3.0f, 2.0f};
  d.segments = 12;
  d.rings = 6;
  d.subdivisions = 1;
  return d;
}

const MeshType kPrimitives[] = {MeshType::Sphere, MeshType::Icosphere, MeshType::Plane,
                                MeshType::Cube,   MeshType::Cylinder,  MeshType::Cone,
                                MeshType::Torus};

// Every primitive's vertices lie on its analytic surface by construction (primitives.cpp places
// them there with its own formulas): each maps to itself, and, given its own normal as the hint,
// gets that normal back (the cone's apex aside). Triangle centroids lie inside by at most the sag
// of a coarse 12-segment mesh and move outwards.
TEST(NearestSurface, MeshVerticesStayAndCentroidsMoveOntoTheSurface) {
  for (MeshType type : kPrimitives) {
    const MeshDesc d = desc(type);
    const Mesh mesh = buildMesh(d);
    double worstMove = 0.0, worstNormal = 1.0;
    for (const Vertex &v : mesh.vertices) {
      // Without a hint, by distance alone (a vertex on an edge has several surface normals, one
      // per face, and is given one of them); with its own normal as the hint, on its own face.
      const SurfacePoint s = nearestSurfacePoint(d, glm::dvec3(v.position));
      worstMove = std::max(worstMove, glm::length(s.point - glm::dvec3(v.position)));
      const SurfacePoint hinted =
          nearestSurfacePoint(d, glm::dvec3(v.position), glm::dvec3(v.normal));
      worstMove = std::max(worstMove, glm::length(hinted.point - glm::dvec3(v.position)));
      // The apex of the cone is a point where no single normal holds.
      if (type == MeshType::Cone && v.position.y > 0.5f * d.height - 1e-4f) continue;
      worstNormal =
          std::min(worstNormal, glm::dot(hinted.normal, glm::normalize(glm::dvec3(v.normal))));
    }
    EXPECT_LT(worstMove, 2e-6) << toString(type) << ": a vertex moved";
    EXPECT_GT(worstNormal, 0.97) << toString(type) << ": a normal disagrees with the mesh's";
    double largestSag = 0.0;
    for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t) {
      glm::dvec3 c(0.0);
      for (int k = 0; k < 3; ++k)
        c += glm::dvec3(mesh.vertices[mesh.indices[3 * t + k]].position) / 3.0;
      const SurfacePoint s = nearestSurfacePoint(d, c);
      const double move = glm::length(s.point - c);
      largestSag = std::max(largestSag, move);
      // The centroid lies inside (or on) the surface: it moves along the outward normal.
      if (move > 1e-9) {
        EXPECT_GT(glm::dot(s.point - c, s.normal) / move, 0.99) << toString(type) << " " << t;
      }
      // Nearest means no farther than a vertex of the triangle itself.
      for (int k = 0; k < 3; ++k)
        EXPECT_LE(move,
                  glm::length(glm::dvec3(mesh.vertices[mesh.indices[3 * t + k]].position) - c) +
                      1e-9);
    }
    // A chord of angle π/6 (12 segments) on radius 0.75 sags by 0.75·(1 − cos(π/12)) = 0.0256
    // at its middle; a triangle's centroid lies within that of the surface, not on it (but the
    // plane's and the cube's, which are flat).
    if (type == MeshType::Plane || type == MeshType::Cube)
      EXPECT_LT(largestSag, 1e-6) << toString(type);
    else
      EXPECT_GT(largestSag, 1e-3) << toString(type) << ": the test shows nothing";
  }
}

// Exact values: the sphere's nearest point is radial, the torus's lies on the tube circle's
// normal, the cylinder's side or cap is whichever is closer.
TEST(NearestSurface, ClosedForms) {
  const MeshDesc sphere = desc(MeshType::Sphere);
  SurfacePoint s = nearestSurfacePoint(sphere, {0.3, 0.4, 0.0}); // |p| = 0.5
  EXPECT_NEAR(glm::length(s.point - glm::dvec3(0.45, 0.6, 0.0)), 0.0, 1e-12);
  const MeshDesc torus = desc(MeshType::Torus);    // ring 0.75, tube 0.2
  s = nearestSurfacePoint(torus, {0.0, 0.1, 0.8}); // 0.05 out, 0.1 up from the ring at (0, 0, 0.75)
  const glm::dvec3 ring(0.0, 0.0, double(torus.radius));
  const glm::dvec3 dir = glm::normalize(glm::dvec3(0.0, 0.1, 0.8) - ring);
  EXPECT_NEAR(glm::length(s.point - (ring + double(torus.tube) * dir)), 0.0, 1e-12);
  const MeshDesc cylinder = desc(MeshType::Cylinder); // radius 0.75, half height 0.75
  s = nearestSurfacePoint(cylinder, {0.7, 0.1, 0.0});
  EXPECT_NEAR(glm::length(s.point - glm::dvec3(0.75, 0.1, 0.0)), 0.0, 1e-12);
  s = nearestSurfacePoint(cylinder, {0.1, 0.7, 0.0});
  EXPECT_NEAR(glm::length(s.point - glm::dvec3(0.1, 0.75, 0.0)), 0.0, 1e-12);
  EXPECT_EQ(s.normal, glm::dvec3(0, 1, 0));
}

Light sun(glm::vec3 direction) {
  Light l;
  l.type = LightType::Directional;
  l.direction = glm::normalize(direction);
  l.diffuse = glm::vec3(0.8f);
  l.specular = glm::vec3(0.3f);
  l.shadows.enabled = true;
  return l;
}

Scene litScene(MeshDesc mesh) {
  Scene s;
  s.camera.position = {0.4f, 1.2f, 3.0f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  s.output.width = 96;
  s.output.height = 96;
  Material m;
  m.ambient = glm::vec3(0.1f);
  m.diffuse = glm::vec3(0.7f, 0.5f, 0.3f);
  m.specular = glm::vec3(0.5f);
  m.shininess = 24.0f;
  s.materials = {m};
  Object o;
  o.mesh = mesh;
  s.objects = {o};
  s.lights = {sun({-0.5f, -1.0f, -0.6f})};
  return s;
}

// A convex object alone under a light that casts shadows looks as it does without them, under
// every pipeline: its lit side faces the light with nothing in between. The comparison leaves out
// the shadow band (the terminator, where mesh and surface face the light differently), which must
// stay a small part of the object.
TEST(RasterShadows, ATessellatedConvexObjectDoesNotShadowItself) {
  for (MeshType type :
       {MeshType::Sphere, MeshType::Cylinder, MeshType::Cone, MeshType::Icosphere}) {
    for (ShadingMethod method : kAllShadingMethods) {
      // Fine enough that the terminator's triangles are a small part of the object, and still
      // sagging by 0.75·(1 − cos(π/48)) = 1.6e-3, far more than a shadow ray's lift.
      MeshDesc mesh = desc(type);
      mesh.segments = 48;
      mesh.rings = 24;
      mesh.subdivisions = 3;
      Scene s = litScene(mesh);
      const RasterReferenceResult shadowed =
          rasterReference(s, {.shading = method, .shadowBand = true});
      ASSERT_TRUE(shadowed.shadowsTraced);
      s.lights[0].shadows.enabled = false;
      const ImageF open = renderRasterReference(s, {.shading = method});
      std::size_t covered = 0, band = 0, differ = 0;
      for (std::size_t i = 0; i < open.pixels.size(); ++i) {
        if (open.pixels[i].a == 0.0f) continue;
        ++covered;
        if (shadowed.shadowBand[i]) {
          ++band;
          continue;
        }
        differ += glm::vec3(open.pixels[i]) != glm::vec3(shadowed.image.pixels[i]);
      }
      EXPECT_EQ(differ, 0u) << toString(type) << " " << toString(method) << ": of " << covered;
      EXPECT_GT(covered, 1000u);
      // Flat and Gouraud mask whole triangles: a 12-segment mesh's terminator triangles are big.
      EXPECT_LT(band, covered / (method == ShadingMethod::Phong ? 8 : 4))
          << toString(type) << " " << toString(method) << ": the band hides the object";
    }
  }
}

// The bottom edge of a box standing on a floor touches the floor, which must not shadow it; the
// floor beside the box is lit on the light's side and shadowed on the other, and under it dark.
TEST(RasterShadows, ABoxStandingOnAFloorIsLitAtItsBase) {
  Scene s = litScene(desc(MeshType::Plane));
  s.objects[0].mesh.planeSize = {4.0f, 4.0f};
  Object box;
  box.mesh = desc(MeshType::Cube); // edge 1.2
  box.transform.position = {0.0f, 0.6f, 0.0f};
  s.objects.push_back(box);
  s.lights = {sun({-1.0f, -1.0f, 0.0f})}; // from +x, 45° up
  const std::unique_ptr<MeshShadowRays> rays = makeMeshShadowRays(s);
  ASSERT_TRUE(rays);
  const glm::dvec3 l = glm::normalize(glm::dvec3(1.0, 1.0, 0.0)); // towards the light
  // The lit face x = +0.6: its bottom corner and a point along its bottom edge.
  for (const glm::dvec3 p : {glm::dvec3(0.6, 0.0, 0.6), glm::dvec3(0.6, 0.0, 0.1)})
    EXPECT_EQ(rays->forObject(1).visibility(0, p, {1, 0, 0}, l, 0.0), 1.0) << p.z;
  // The floor at x = 1 (lit side) and x = −1 (in the box's shadow, which reaches x = −1.8).
  EXPECT_EQ(rays->forObject(0).visibility(0, {1.0, 0.0, 0.0}, {0, 1, 0}, l, 0.0), 1.0);
  EXPECT_EQ(rays->forObject(0).visibility(0, {-1.0, 0.0, 0.0}, {0, 1, 0}, l, 0.0), 0.0);
  EXPECT_EQ(rays->forObject(0).visibility(0, {-1.9, 0.0, 0.0}, {0, 1, 0}, l, 0.0), 1.0);
  // Under the box: the ray starts inside it and leaves through its top, which blocks it as the
  // shadow pass's map does (box_on_plane.json's Gouraud floor vertices under the box were lit).
  EXPECT_EQ(rays->forObject(0).visibility(0, {0.1, 0.0, 0.2}, {0, 1, 0}, l, 0.0), 0.0);
}

// The torus is not convex: its inner ring shadows the far side of the tube under a low light, and
// moving points onto the surface keeps that (the shadowed fraction of the torus's pixels is the
// same, within the band, as the exact reference's).
TEST(RasterShadows, ATorusStillShadowsItself) {
  MeshDesc torus = desc(MeshType::Torus);
  torus.segments = 64;
  torus.rings = 24;
  Scene s = litScene(torus);
  s.camera.position = {0.0f, 2.0f, 1.5f};
  s.lights = {sun({-1.0f, -0.09f, 0.0f})}; // 5° up: the near tube shadows the far one's inside
  const RasterReferenceResult raster =
      rasterReference(s, {.shading = ShadingMethod::Phong, .shadowBand = true});
  const ExactReferenceResult exact = renderExactReference(s, {.shadowBandTexels = 1.0});
  Scene open = s;
  open.lights[0].shadows.enabled = false;
  const ImageF unshadowed = renderRasterReference(open, {.shading = ShadingMethod::Phong});
  std::size_t shadowedRaster = 0, compared = 0, disagree = 0;
  for (std::size_t i = 0; i < unshadowed.pixels.size(); ++i) {
    if (unshadowed.pixels[i].a == 0.0f || raster.image.pixels[i].a == 0.0f ||
        exact.image.pixels[i].a == 0.0f || raster.shadowBand[i] || exact.shadowBand[i])
      continue;
    ++compared;
    const bool darkRaster =
        glm::length(glm::vec3(unshadowed.pixels[i] - raster.image.pixels[i])) > 0.02f;
    shadowedRaster += darkRaster;
    const bool darkExact =
        glm::length(glm::vec3(raster.image.pixels[i] - exact.image.pixels[i])) > 0.05f;
    disagree += darkExact;
  }
  EXPECT_GT(shadowedRaster, compared / 50) << "no self-shadow to see: the test shows nothing";
  EXPECT_LT(disagree, compared / 100) << "of " << compared;
}

} // namespace
} // namespace sl
