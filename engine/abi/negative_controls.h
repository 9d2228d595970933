#pragma once
// The negative-control bits of shaders/include/controls/negative_controls.h (test-only: the
// hard-case checker's deliberately unguarded variants, docs/robustness.md), seen from C++ as
// sl::gpu::kNaive* and sl::gpu::kSpecNaive. Kept out of shared_types.h: production code has no
// use for them beyond passing a key's bits to the control shaders.
#include "abi/shared_types.h"

namespace sl::gpu {
#include "controls/negative_controls.h"
} // namespace sl::gpu
