#pragma once
// Image files through OpenImageIO, except 8-bit PNG (image/png_encoder.h); the extension picks
// the format. Float formats (.exr, .hdr, .pfm) hold linear values exactly as computed, unclamped,
// RGBA with alpha = coverage. Other formats (.png, .jpg, .tif, .bmp, ...) are 8-bit RGB,
// sRGB-encoded unless `linear`.
// Writes are atomic: a temporary file beside the output, renamed when complete, so a failure
// never leaves a partial or half-written file.
#include <cstdint>
#include <cstddef>
#include <filesystem>
#include <span>
#include <vector>

#include "core/result.h"
#include "core/float_image.h"
#include "core/srgb.h"

namespace sl {

bool isFloatImageFormat(const std::filesystem::path &path);

// Fails with a one-line message when `path` has no format OpenImageIO can write or its folder
// does not exist or is not writable. Checked before rendering, so no work is wasted.
Result<void> checkOutputPath(const std::filesystem::path &path);

// Linear float image -> file. 8-bit formats are clamped to [0,1] and sRGB-encoded unless linear.
Result<void> writeImage(const std::filesystem::path &path, const ImageF &image,
                        bool linear = false);

// Already-encoded 8-bit RGBA texels (e.g. read back from an RGBA8 sRGB target) -> 8-bit file (RGB).
// pngCompression: zlib-style level 0 (stored, fastest) … 9 for PNG outputs; −1 = the default (6).
// PNGs are written by image/png_encoder.h (libdeflate), which states the level mapping and the
// row filter each level uses (none at 0–1, adaptive per row at 2–9) and the measurements behind
// them; other formats go through OpenImageIO and ignore the level.
Result<void> writeImage8(const std::filesystem::path &path, std::uint32_t width,
                         std::uint32_t height, const std::vector<std::uint8_t> &rgba,
                         int pngCompression = -1);

// The same for tightly packed 8-bit RGB texels (width × height × 3 bytes, rows top to bottom),
// written as they are: for a caller that has already dropped alpha (the batch converts straight
// from the readback buffer, saving a copy of the frame).
Result<void> writeImageRgb8(const std::filesystem::path &path, std::uint32_t width,
                            std::uint32_t height, std::span<const std::uint8_t> rgb,
                            int pngCompression = -1);

// Drops alpha: `pixels` RGBA texels -> tightly packed RGB (rgb.size() == 3 × pixels).
void rgbaToRgb8(const std::uint8_t *rgba, std::size_t pixels, std::uint8_t *rgb);

// Any file OpenImageIO reads, as linear float RGBA (8-bit files are taken to be sRGB-encoded
// unless linear; a missing alpha channel becomes 1).
Result<ImageF> readImage(const std::filesystem::path &path, bool linear = false);

} // namespace sl
