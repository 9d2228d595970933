#ifndef SHADELAB_NEGATIVE_CONTROLS_H
#define SHADELAB_NEGATIVE_CONTROLS_H
// TEST-ONLY: the negative controls of the hard-case checker (docs/robustness.md). A pipeline made
// with one of these bits drops one guard of the model (shadelab/guards.h), so that the tests can
// prove the checker catches the failure the guard prevents. Written in the common GLSL/C++ subset
// like shadelab/config.h; C++ sees it as sl::gpu (engine/abi/negative_controls.h), GLSL through
// negative_controls.glsl, which only the control SPIR-V includes. Never used for normal rendering;
// the CPU reference is always guarded.

// The specialization constant that holds the bits (unused by every production shader).
const int kSpecNaive = 5;

const uint kNaiveUnguardedPow = 1u;    // pow(r·o, α) with no clamp, and no select for n·l ≤ 0
const uint kNaiveNoRenormalize = 2u;   // Phong: the interpolated normal used as it is
const uint kNaiveNoDistanceClamp = 4u; // attenuation: no minimum distance, no denominator clamp
const uint kNaiveHalfRangeAngle = 8u;  // per-fragment mapping: the lecture's u = acos(x/r)/2π
const uint kNaiveNoInterpolantClamp = 16u; // Gouraud: the interpolated colour as it is (may be < 0)
const uint kNaiveModelMatrixNormals = 32u; // normals by the model matrix, not its inverse-transpose
const uint kNaiveAll = 63u;                // every bit above (`shadelab check --naive` accepts these)

#endif
