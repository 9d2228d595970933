#pragma once
// Image files through OpenImageIO, except 8-bit PNG (image/png_encoder.h) and PFM (image/pfm.h);
// the extension picks the format. The float formats hold linear values, unclamped:
//   .exr  RGBA exactly as computed (32-bit float), alpha = coverage;
//   .pfm  RGB exactly as computed (32-bit float, bit for bit); no alpha channel;
//   .hdr  Radiance RGBE, RGB only: an 8-bit mantissa per channel and one shared exponent, so each
//         channel is truncated to a multiple of 2^(e-8), where 2^(e-1) <= the pixel's largest
//         channel < 2^e: an error below 2^-7 (0.8 %) of that largest channel; no negative values.
// Writing .pfm or .hdr drops alpha (coverage), with one warning through core/log.h when there was
// coverage to lose (some pixel's alpha is not 1). Other formats (.png, .jpg, .tif, .bmp, ...) are
// 8-bit RGB, sRGB-encoded unless `linear`.
// Each writer takes the image's provenance (image/provenance.h, which says where each format keeps
// it); a default Provenance records nothing.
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
#include "image/provenance.h"

namespace sl {

bool isFloatImageFormat(const std::filesystem::path &path);

// Fails with a one-line message when `path` has no format we can write (OpenImageIO's, or PFM) or
// its folder does not exist or is not writable. Checked before rendering, so no work is wasted.
Result<void> checkOutputPath(const std::filesystem::path &path);

// Linear float image -> file. 8-bit formats are clamped to [0,1] and sRGB-encoded unless linear.
Result<void> writeImage(const std::filesystem::path &path, const ImageF &image, bool linear = false,
                        const Provenance &provenance = {});

// Already-encoded 8-bit RGBA texels (e.g. read back from an RGBA8 sRGB target) -> 8-bit file (RGB).
// pngCompression: zlib-style level 0 (stored, fastest) … 9 for PNG outputs; −1 = the default (6).
// PNGs are written by image/png_encoder.h (libdeflate), which states the level mapping and the
// row filter each level uses (none at 0–1, adaptive per row at 2–9) and the measurements behind
// them; other formats go through OpenImageIO and ignore the level.
Result<void> writeImage8(const std::filesystem::path &path, std::uint32_t width,
                         std::uint32_t height, const std::vector<std::uint8_t> &rgba,
                         int pngCompression = -1, const Provenance &provenance = {});

// The same for tightly packed 8-bit RGB texels (width × height × 3 bytes, rows top to bottom),
// written as they are: for a caller that has already dropped alpha (the batch converts straight
// from the readback buffer, saving a copy of the frame).
Result<void> writeImageRgb8(const std::filesystem::path &path, std::uint32_t width,
                            std::uint32_t height, std::span<const std::uint8_t> rgb,
                            int pngCompression = -1, const Provenance &provenance = {});

// Drops alpha: `pixels` RGBA texels -> tightly packed RGB (rgb.size() == 3 × pixels).
void rgbaToRgb8(const std::uint8_t *rgba, std::size_t pixels, std::uint8_t *rgb);

// Any file OpenImageIO reads (PFM included), as linear float RGBA (8-bit files are taken to be
// sRGB-encoded unless linear; a missing alpha channel becomes 1).
Result<ImageF> readImage(const std::filesystem::path &path, bool linear = false);

// The same, and whether the file had an alpha channel (a fourth channel). Without one the alpha of
// 1 is a placeholder, not coverage: a .hdr, .pfm or 8-bit file says nothing about which pixels an
// object covers (image/metrics.h adoptCoverage).
struct ImageFile {
  ImageF image;
  bool hasAlpha = false;
};
Result<ImageFile> readImageFile(const std::filesystem::path &path, bool linear = false);

} // namespace sl
