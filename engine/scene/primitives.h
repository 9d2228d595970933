#pragma once
// Procedural meshes with analytic normals and UVs (conventions in mesh.h). All are centred on the
// origin; y is up.
//   sphere:    radius, `segments` around y, `rings` from +y pole (v = 0) to −y pole (v = 1);
//              u = φ/2π with position (r·sinθ·cosφ, r·cosθ, −r·sinθ·sinφ).
//   icosphere: radius, `subdivisions` (level 0 = icosahedron, 20 triangles; each level ×4).
//   plane:     in the XZ plane facing +y, extent planeSize, planeSubdivisions quads.
//   cube:      edge `size`, 24 vertices (4 per face, face normals).
//   cylinder:  radius, height along y, `segments`, with caps (separate cap vertices).
//   cone:      radius at y = −height/2, apex at +height/2, `segments`, with a base cap; the apex is
//              one vertex per segment with the side normal at the segment's middle angle.
//   torus:     ring `radius` around y, `tube` radius, `segments` around y, `rings` around the tube.
#include "scene/mesh.h"
#include "scene/scene.h"

namespace sl {

Mesh makeSphere(float radius, std::uint32_t segments, std::uint32_t rings);
Mesh makeIcosphere(float radius, std::uint32_t subdivisions);
Mesh makePlane(glm::vec2 size, glm::uvec2 subdivisions);
Mesh makeCube(float size);
Mesh makeCylinder(float radius, float height, std::uint32_t segments);
Mesh makeCone(float radius, float height, std::uint32_t segments);
Mesh makeTorus(float radius, float tube, std::uint32_t segments, std::uint32_t rings);

// Builds the mesh a validated MeshDesc describes.
Mesh buildMesh(const MeshDesc &desc);

} // namespace sl
