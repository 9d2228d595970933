#pragma once
// The sRGB transfer function in single precision: what the 8-bit image writers encode with and
// what the readback of an sRGB target decodes with. (The texture layer's double-precision pair,
// texture/texture_image.h srgbToLinear and texture/texture_sampler.h linearToSrgb, is what the
// references and the texture decoder use; the two are kept apart so that no call changes
// precision by overload.)

namespace sl {

float linearToSrgb(float linear); // exact sRGB transfer function, input clamped to [0,1]
float srgbToLinear(float encoded);

} // namespace sl
