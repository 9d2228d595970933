#pragma once
// 8-bit RGB / RGBA -> a complete PNG file in memory, compressed with libdeflate.
//
// Why hand-written: libpng (and so OpenImageIO) can only compress through zlib, and no Debian
// library pairs PNG with libdeflate, which on our frames compresses 1.6-3x faster than zlib at the
// same level with files as small or smaller (17 % smaller at level 1) — and PNG encoding is what
// limits `shadelab batch` on small machines. The container itself is ~100 lines: signature,
// IHDR, colour chunks, one zlib stream in IDAT, IEND, a CRC-32 on each chunk.
//
// The zlib-style level keeps image_io.h's meaning: -1 = default (6), 0 = stored (no compression),
// 1 (fastest) .. 9 (smallest); see libdeflateLevel for how they map onto libdeflate's 0..12.
// Each thread keeps one libdeflate compressor per level and its scratch buffers (about twice the
// frame's raw size) for its lifetime, so that a batch allocates only each frame's output.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "core/result.h"

namespace sl {

// Row filters (PNG specification §9.2): each row is stored as the difference from a prediction,
// which turns smooth gradients and flat areas into runs of small numbers that deflate finds.
enum class PngFilter {
  ByLevel,  // the measured best trade-off for the level (pngFilterForLevel)
  None,     // rows as they are
  Sub,      // minus the byte one pixel to the left
  Up,       // minus the byte above
  Average,  // minus the mean of left and above
  Paeth,    // minus whichever of left, above, upper-left is nearest left + above - upper-left
  Adaptive, // per row, the filter with the smallest sum of |signed byte| (libpng's heuristic)
};

enum class PngColorSpace {
  Srgb,     // sRGB chunk with gAMA and cHRM for older readers: what OpenImageIO writes for sRGB
  Untagged, // none, as OpenImageIO wrote for `reference --linear` (readers then assume sRGB)
};

// A view of the caller's pixels; nothing is copied until encodePng filters the rows.
struct PngPixels {
  std::span<const std::uint8_t> bytes; // row y starts at bytes[y * rowStride]
  std::uint32_t width = 0, height = 0; // both ≥ 1
  int channels = 3;                    // 3: RGB (PNG colour type 2); 4: RGBA (colour type 6)
  std::size_t rowStride = 0;           // bytes from one row to the next; 0 = width * channels
  // RGBA given (channels 4), RGB written: each row loses its alpha on the way into the filter,
  // so there is no whole-image RGB copy (the batch hands over frames as read back, RGBA).
  bool dropAlpha = false;
};

// A text chunk, written before the image data (where readers that stop at the pixels see it):
// tEXt when the text is ASCII, else iTXt, uncompressed, with the text as UTF-8 (tEXt is Latin-1,
// so UTF-8 there would read back as other characters). The keyword follows the PNG
// specification (§11.3.4.2): 1 to 79 bytes of printable Latin-1 (32-126, 161-255), no leading,
// trailing or consecutive spaces. Neither may hold a NUL byte, the chunks' separator.
struct PngText {
  std::string_view keyword;
  std::string_view text;
};

struct PngOptions {
  int level = -1; // zlib-style: -1 (any negative) = 6, 0 = stored, 1..9; above 9 = 9
  PngColorSpace colorSpace = PngColorSpace::Srgb;
  PngFilter filter = PngFilter::ByLevel;
  std::span<const PngText> text; // in this order; the caller keeps the strings alive
};

// Fails (one line, no file name: the caller adds it) when the size is 0 or above PNG's 2^31 - 1,
// channels is not 3 or 4, the stride is shorter than a row or `bytes` is too short for the image,
// or a text chunk's keyword or text breaks PngText's rules.
Result<std::vector<std::uint8_t>> encodePng(const PngPixels &pixels,
                                            const PngOptions &options = {});

int libdeflateLevel(int zlibLevel);         // -1..9 (clamped) -> libdeflate's 0..9 (of 0..12)
PngFilter pngFilterForLevel(int zlibLevel); // what ByLevel means at this level
std::string_view toString(PngFilter filter);

} // namespace sl
