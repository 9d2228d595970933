#pragma once
// Image files through OpenImageIO; the extension picks the format. Float formats (.exr, .hdr,
// .pfm) hold linear values exactly as computed, unclamped, RGBA with alpha = coverage. Other
// formats (.png, .jpg, .tif, .bmp, ...) are 8-bit RGB, sRGB-encoded unless `linear`.
// Writes are atomic: a temporary file beside the output, renamed when complete, so a failure
// never leaves a partial or half-written file.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/result.h"
#include "image/image.h"

namespace sl {

bool isFloatImageFormat(const std::filesystem::path &path);

// Fails with a one-line message when `path` has no format OpenImageIO can write or its folder
// does not exist or is not writable. Checked before rendering, so no work is wasted.
Result<void> checkOutputPath(const std::filesystem::path &path);

// Linear float image -> file. 8-bit formats are clamped to [0,1] and sRGB-encoded unless linear.
Result<void> writeImage(const std::filesystem::path &path, const ImageF &image,
                        bool linear = false);

// Already-encoded 8-bit RGBA texels (e.g. read back from an RGBA8 sRGB target) -> 8-bit file (RGB).
// pngCompression: zlib level 0 (none, fastest) … 9 for PNG outputs; −1 keeps OpenImageIO's
// default (6). Level 1 encodes about 2.5× faster than 6 for files about 1.5× larger.
Result<void> writeImage8(const std::filesystem::path &path, std::uint32_t width,
                         std::uint32_t height, const std::vector<std::uint8_t> &rgba,
                         int pngCompression = -1);

// Any file OpenImageIO reads, as linear float RGBA (8-bit files are taken to be sRGB-encoded
// unless linear; a missing alpha channel becomes 1).
Result<ImageF> readImage(const std::filesystem::path &path, bool linear = false);

float linearToSrgb(float linear); // exact sRGB transfer function, input clamped to [0,1]
float srgbToLinear(float encoded);

} // namespace sl
