#pragma once
// Viewer camera controls as plain maths on sl::Camera (no window, no GPU: unit-tested).
// The camera orbits `target`; distances are in scene units, drags in window pixels (x right,
// y down), angles in degrees.
//   orbit: left drag; horizontal turns about the camera's up axis, vertical tilts, stopping 1°
//          short of the poles so the view never flips.
//   pan:   right or middle drag; moves position and target together so that the point under the
//          cursor at the target's depth follows the cursor.
//   zoom:  scroll; each step scales the distance to the target by kZoomStep (up = closer).
//   fly:   WASD (QE down/up); moves position and target together, in the camera's frame.
//   frame: F; keeps the view direction and moves the target to the scene's bounding sphere's
//          centre, at the distance where the sphere fits the smaller field of view.
#include <glm/glm.hpp>

#include "scene/scene.h"

namespace sl {

inline constexpr float kOrbitDegreesPerPixel = 0.3f;
inline constexpr float kZoomStep = 0.85f; // distance factor per scroll step towards the target
inline constexpr float kMinCameraDistance = 1e-3f;

void orbitCamera(Camera &camera, float dxPixels, float dyPixels);
void panCamera(Camera &camera, float dxPixels, float dyPixels, float viewportHeightPixels);
void zoomCamera(Camera &camera, float steps);
// move: (right, up, forward) in units of the distance to the target (so the speed scales with
// the view); e.g. seconds × speed.
void flyCamera(Camera &camera, glm::vec3 move);

struct BoundingSphere {
  glm::vec3 centre{0.0f};
  float radius = 1.0f; // > 0
};
// World-space bounds of every object's mesh (built from its MeshDesc); a unit sphere at the
// origin for an empty scene.
BoundingSphere sceneBounds(const Scene &scene);
void frameCamera(Camera &camera, const BoundingSphere &bounds, float aspect);

} // namespace sl
