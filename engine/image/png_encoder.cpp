#include "image/png_encoder.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <memory>

#include <fmt/format.h>
#include <libdeflate.h>

namespace sl {

namespace {

using Byte = std::uint8_t;

constexpr std::uint32_t kMaxDimension = 0x7fffffffu; // PNG stores sizes as 31-bit integers
constexpr std::size_t kMaxChunkLength = 0x7fffffffu; // and chunk lengths too
constexpr int kFilterTypes = 5;                      // None, Sub, Up, Average, Paeth

// ---- row filters ----------------------------------------------------------------------------
// Each writes n filtered bytes of `row` to `out`; `above` is the previous unfiltered row (zeros
// for the first). They read only unfiltered bytes, never their own output, so every loop is an
// element-wise map with no loop-carried dependency that GCC vectorises (check with
// -fopt-info-vec; engine/CMakeLists.txt builds this file at -O3, since GCC 12's -O2 cost model
// turns down loops of unknown length). The first `bpp` bytes have no left neighbour (taken as 0).

void filterNone(const Byte *__restrict row, const Byte *__restrict, Byte *__restrict out,
                std::size_t n, std::size_t) {
  std::memcpy(out, row, n);
}

void filterSub(const Byte *__restrict row, const Byte *__restrict, Byte *__restrict out,
               std::size_t n, std::size_t bpp) {
  for (std::size_t i = 0; i < bpp; ++i) out[i] = row[i];
  for (std::size_t i = bpp; i < n; ++i) out[i] = Byte(row[i] - row[i - bpp]);
}

void filterUp(const Byte *__restrict row, const Byte *__restrict above, Byte *__restrict out,
              std::size_t n, std::size_t) {
  for (std::size_t i = 0; i < n; ++i) out[i] = Byte(row[i] - above[i]);
}

void filterAverage(const Byte *__restrict row, const Byte *__restrict above, Byte *__restrict out,
                   std::size_t n, std::size_t bpp) {
  for (std::size_t i = 0; i < bpp; ++i) out[i] = Byte(row[i] - (above[i] >> 1));
  // The sum in 16 bits: x86 has no byte shift, but a 16-bit one in every SIMD generation.
  for (std::size_t i = bpp; i < n; ++i)
    out[i] = Byte(row[i] - std::uint16_t(std::uint16_t(row[i - bpp] + above[i]) >> 1));
}

// The Paeth predictor in branch-free form (selects, not jumps) so that it vectorises too; 16-bit
// lanes hold every intermediate (|a + b - 2c| ≤ 510), and |x| is max(x, -x) because SSE2 has a
// 16-bit max but no abs.
std::int16_t absolute(std::int16_t x) { return std::max(x, std::int16_t(-x)); }

void filterPaeth(const Byte *__restrict row, const Byte *__restrict above, Byte *__restrict out,
                 std::size_t n, std::size_t bpp) {
  // With no left neighbour a = c = 0, and the predictor is always the byte above.
  for (std::size_t i = 0; i < bpp; ++i) out[i] = Byte(row[i] - above[i]);
  for (std::size_t i = bpp; i < n; ++i) {
    const std::int16_t a = row[i - bpp], b = above[i], c = above[i - bpp];
    const std::int16_t pa = absolute(std::int16_t(b - c)), pb = absolute(std::int16_t(a - c)),
                       pc = absolute(std::int16_t(a + b - 2 * c));
    const std::int16_t bc = pb <= pc ? b : c;
    const std::int16_t predicted = (pa <= pb) & (pa <= pc) ? a : bc;
    out[i] = Byte(row[i] - predicted);
  }
}

using RowFilter = void (*)(const Byte *, const Byte *, Byte *, std::size_t, std::size_t);
// Indexed by the PNG filter type byte.
constexpr std::array<RowFilter, kFilterTypes> kRowFilters = {filterNone, filterSub, filterUp,
                                                             filterAverage, filterPaeth};

// libpng's heuristic: the filtered bytes read as signed, the smaller their absolute sum the more
// zeros and small values deflate sees. |int8(x)| == min(x, 256 - x), written on bytes so that it
// vectorises as a byte min and a widening sum. The sum is 32-bit (vectors have no cheap 64-bit
// one) over blocks short enough that it cannot overflow (2^24 × 128 < 2^32).
std::uint64_t rowCost(const Byte *filtered, std::size_t n) {
  std::uint64_t total = 0;
  for (std::size_t start = 0; start < n; start += std::size_t(1) << 24) {
    const std::size_t end = std::min(n, start + (std::size_t(1) << 24));
    std::uint32_t sum = 0;
    for (std::size_t i = start; i < end; ++i) sum += std::min(filtered[i], Byte(-filtered[i]));
    total += sum;
  }
  return total;
}

// ---- per-thread state ---------------------------------------------------------------------------

struct CompressorDeleter {
  void operator()(libdeflate_compressor *c) const { libdeflate_free_compressor(c); }
};

// One compressor per libdeflate level for the thread's life, instead of one per frame: each holds
// its match-finder tables (libdeflate 1.14: 200 KB at level 1, 650 KB at 6-9, 8.8 MB at 12).
libdeflate_compressor *compressorFor(int level) {
  thread_local std::array<std::unique_ptr<libdeflate_compressor, CompressorDeleter>, 13> cache;
  auto &c = cache[std::size_t(level)];
  if (!c) c.reset(libdeflate_alloc_compressor(level));
  return c.get();
}

// Buffers reused from frame to frame, so that a frame allocates only its output: the filtered
// rows and the zlib stream are each about the frame's size (2.7 MB at 1280x720), and a fresh block
// that large can be fresh pages for the kernel to zero and fault in.
struct Scratch {
  std::vector<Byte> filtered;   // height × (filter byte + row), the zlib stream's input
  std::vector<Byte> compressed; // the zlib stream
  std::vector<Byte> zeros;      // the row "above" the first row
  std::vector<Byte> candidates; // kFilterTypes filtered copies of one row (Adaptive)
  std::vector<Byte> rows[2];    // dropAlpha: this row and the one above, as RGB
};

Scratch &threadScratch() {
  thread_local Scratch s;
  return s;
}

// ---- the container ------------------------------------------------------------------------------

void storeBigEndian32(Byte *p, std::uint32_t v) {
  p[0] = Byte(v >> 24), p[1] = Byte(v >> 16), p[2] = Byte(v >> 8), p[3] = Byte(v);
}

// Length, type, data, CRC-32 of type and data (PNG specification §5.3).
void putChunk(std::vector<Byte> &out, const char (&type)[5], const Byte *data, std::size_t size) {
  Byte length[4];
  storeBigEndian32(length, std::uint32_t(size));
  out.insert(out.end(), length, length + 4);
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  if (size > 0) out.insert(out.end(), data, data + size);
  Byte crc[4];
  storeBigEndian32(crc, libdeflate_crc32(0, out.data() + start, out.size() - start));
  out.insert(out.end(), crc, crc + 4);
}

void putChunk32s(std::vector<Byte> &out, const char (&type)[5],
                 std::initializer_list<std::uint32_t> values) {
  Byte data[32];
  Byte *p = data;
  for (std::uint32_t v : values) storeBigEndian32(p, v), p += 4;
  putChunk(out, type, data, std::size_t(p - data));
}

void putHeader(std::vector<Byte> &out, std::uint32_t width, std::uint32_t height, int channels) {
  Byte h[13];
  storeBigEndian32(h, width);
  storeBigEndian32(h + 4, height);
  h[8] = 8;                     // bits per channel
  h[9] = channels == 4 ? 6 : 2; // colour type: RGBA or RGB
  h[10] = h[11] = h[12] = 0;    // deflate, adaptive filtering, not interlaced
  putChunk(out, "IHDR", h, sizeof h);
}

// The colour chunks OpenImageIO 2.4 (libpng's png_set_sRGB_gAMA_and_cHRM) wrote for our sRGB
// files, byte for byte: sRGB with the absolute-colorimetric intent, and the gAMA (1/2.2) and cHRM
// (BT.709 primaries, D65 white) that the PNG specification recommends beside it for readers that
// do not know sRGB. Values are in units of 1/100000.
void putSrgbChunks(std::vector<Byte> &out) {
  putChunk32s(out, "gAMA", {45455});
  const Byte absoluteColorimetric = 3;
  putChunk(out, "sRGB", &absoluteColorimetric, 1);
  putChunk32s(out, "cHRM", {31270, 32900, 64000, 33000, 30000, 60000, 15000, 6000});
}

// PNG §11.3.4.2: 1-79 printable Latin-1 bytes, spaces only single and inside.
Result<void> checkKeyword(std::string_view k) {
  const auto printable = [](unsigned char c) { return (c >= 32 && c <= 126) || c >= 161; };
  if (k.empty() || k.size() > 79)
    return Error{fmt::format("text keyword '{}': must be 1 to 79 bytes, not {}", k, k.size())};
  if (!std::all_of(k.begin(), k.end(), printable))
    return Error{fmt::format("text keyword '{}': only printable Latin-1 characters", k)};
  if (k.front() == ' ' || k.back() == ' ' || k.find("  ") != std::string_view::npos)
    return Error{fmt::format("text keyword '{}': no leading, trailing or double spaces", k)};
  return {};
}

Result<void> checkText(std::span<const PngText> text) {
  for (const PngText &t : text) {
    if (Result<void> ok = checkKeyword(t.keyword); !ok) return ok;
    if (t.text.find('\0') != std::string_view::npos)
      return Error{fmt::format("text '{}': holds a NUL byte", t.keyword)};
    if (t.keyword.size() + t.text.size() + 5 > kMaxChunkLength)
      return Error{fmt::format("text '{}': longer than a chunk holds", t.keyword)};
  }
  return {};
}

// tEXt: keyword, NUL, Latin-1 text. iTXt: keyword, NUL, compression flag 0 and method 0, an empty
// language tag and translated keyword (each NUL-ended), UTF-8 text.
void putText(std::vector<Byte> &out, const PngText &t) {
  const bool ascii = std::all_of(t.text.begin(), t.text.end(),
                                 [](char c) { return static_cast<unsigned char>(c) < 0x80; });
  std::vector<Byte> data(t.keyword.begin(), t.keyword.end());
  data.push_back(0);
  if (!ascii) data.insert(data.end(), {0, 0, 0, 0});
  data.insert(data.end(), t.text.begin(), t.text.end());
  putChunk(out, ascii ? "tEXt" : "iTXt", data.data(), data.size());
}

int clampLevel(int zlibLevel) { return zlibLevel < 0 ? 6 : std::min(zlibLevel, 9); }

Result<void> checkPixels(const PngPixels &p, std::size_t rowBytes, std::size_t stride) {
  if (p.width == 0 || p.height == 0 || p.width > kMaxDimension || p.height > kMaxDimension)
    return Error{fmt::format("a {}x{} image cannot be a PNG (1 to 2^31-1 pixels a side)", p.width,
                             p.height)};
  if (p.channels != 3 && p.channels != 4)
    return Error{fmt::format("{} channels: PNG is written as RGB (3) or RGBA (4)", p.channels)};
  if (stride < rowBytes)
    return Error{fmt::format("row stride {} is shorter than a row ({} bytes)", stride, rowBytes)};
  // bytes.size() >= stride × (height - 1) + rowBytes, written without overflowing.
  if (p.bytes.size() < rowBytes || (p.bytes.size() - rowBytes) / stride < p.height - 1)
    return Error{fmt::format("{} bytes for a {}x{} image of {} channels", p.bytes.size(), p.width,
                             p.height, p.channels)};
  return {};
}

// RGBA -> RGB for one row of `width` pixels.
void dropAlphaRow(const Byte *rgba, std::uint32_t width, Byte *rgb) {
  for (std::uint32_t x = 0; x < width; ++x, rgba += 4, rgb += 3) {
    rgb[0] = rgba[0];
    rgb[1] = rgba[1];
    rgb[2] = rgba[2];
  }
}

// Filters every row into s.filtered, each prefixed with its filter type byte. rowBytes and bpp
// are the written image's (RGB when dropping alpha), stride the given one's.
void filterRows(const PngPixels &p, std::size_t rowBytes, std::size_t stride, PngFilter filter,
                Scratch &s) {
  const std::size_t bpp = p.dropAlpha ? 3 : std::size_t(p.channels);
  if (p.dropAlpha)
    for (std::vector<Byte> &r : s.rows) r.resize(rowBytes);
  s.filtered.resize(std::size_t(p.height) * (1 + rowBytes));
  s.zeros.resize(rowBytes); // never written: stays zero
  if (filter == PngFilter::Adaptive) s.candidates.resize(kFilterTypes * rowBytes);
  Byte *out = s.filtered.data();
  const Byte *above = s.zeros.data();
  for (std::uint32_t y = 0; y < p.height; ++y, out += 1 + rowBytes) {
    const Byte *row = p.bytes.data() + std::size_t(y) * stride;
    if (p.dropAlpha) {
      Byte *rgb = s.rows[y & 1u].data(); // the other one still holds the row above
      dropAlphaRow(row, p.width, rgb);
      row = rgb;
    }
    int type = int(filter) - int(PngFilter::None);
    if (filter == PngFilter::Adaptive) {
      std::uint64_t best = UINT64_MAX;
      for (int t = 0; t < kFilterTypes; ++t) {
        Byte *candidate = s.candidates.data() + std::size_t(t) * rowBytes;
        kRowFilters[std::size_t(t)](row, above, candidate, rowBytes, bpp);
        if (const std::uint64_t cost = rowCost(candidate, rowBytes); cost < best)
          best = cost, type = t;
      }
      std::memcpy(out + 1, s.candidates.data() + std::size_t(type) * rowBytes, rowBytes);
    } else {
      kRowFilters[std::size_t(type)](row, above, out + 1, rowBytes, bpp);
    }
    out[0] = Byte(type);
    above = row;
  }
}

} // namespace

// zlib level N -> libdeflate level N. libdeflate's levels 1..9 follow zlib's (speed falling, ratio
// rising) and each is faster than zlib's at a ratio as good or better, so the numbers keep their
// meaning; 0 is stored blocks in both. libdeflate's 10..12 (near-optimal parsing) are out of reach
// on purpose: on a 1280x720 default-scene frame level 12 took 940 ms against level 9's 41 ms for
// 8 % less, too slow to be what any zlib level means.
int libdeflateLevel(int zlibLevel) { return clampLevel(zlibLevel); }

// Measured with benchmarks/perf_png_encode.cpp on 1280x720 frames (renders of the default,
// shadows, environment and tiling scenes and of a textured glTF cube, and the benchmark's
// synthetic frame of gradients with ±1 noise), every filter at every level.
// Levels 0-1 (speed first): no filter. Unfiltered, a flat run is one long distance-3 match, which
// libdeflate finds fast; a filter turns it into residuals with more, shorter matches and literals.
// At level 1 no filter took 4.4-6.4 ms on the untextured renders, against 7.1-10.5 ms for the fixed
// filters and 9-12 ms adaptive, and its files were still 8-22 % smaller than OpenImageIO's level-1
// files (unfiltered zlib); the textured cube is the exception, 0.8 % larger.
// Levels 2-9: the per-row choice. No filter stays smaller on flat renders (up to 16 % at level 6)
// but is larger where there is texture or noise (9 % on the cube, 22 % on the synthetic frame);
// per row, files stay within -3..+9 % of libpng's at the same level (+0.3 % over all six at 6), in
// a third to a half of the time.
PngFilter pngFilterForLevel(int zlibLevel) {
  return clampLevel(zlibLevel) <= 1 ? PngFilter::None : PngFilter::Adaptive;
}

std::string_view toString(PngFilter filter) {
  switch (filter) {
  case PngFilter::ByLevel:
    return "by level";
  case PngFilter::None:
    return "none";
  case PngFilter::Sub:
    return "sub";
  case PngFilter::Up:
    return "up";
  case PngFilter::Average:
    return "average";
  case PngFilter::Paeth:
    return "paeth";
  case PngFilter::Adaptive:
    return "adaptive";
  }
  return "?";
}

Result<std::vector<std::uint8_t>> encodePng(const PngPixels &pixels, const PngOptions &options) {
  const std::size_t givenRowBytes =
      std::size_t(pixels.width) * std::size_t(std::max(pixels.channels, 0));
  const std::size_t stride = pixels.rowStride != 0 ? pixels.rowStride : givenRowBytes;
  if (Result<void> ok = checkPixels(pixels, givenRowBytes, stride); !ok) return ok.error();
  if (Result<void> ok = checkText(options.text); !ok) return ok.error();
  if (pixels.dropAlpha && pixels.channels != 4)
    return Error{fmt::format("dropping alpha needs 4 channels, not {}", pixels.channels)};
  const int channels = pixels.dropAlpha ? 3 : pixels.channels; // as written
  const std::size_t rowBytes = std::size_t(pixels.width) * std::size_t(channels);

  const int level = clampLevel(options.level);
  const PngFilter filter =
      options.filter == PngFilter::ByLevel ? pngFilterForLevel(level) : options.filter;
  Scratch &s = threadScratch();
  filterRows(pixels, rowBytes, stride, filter, s);

  libdeflate_compressor *compressor = compressorFor(libdeflateLevel(level));
  if (!compressor) return Error{"out of memory for a compressor"};
  s.compressed.resize(libdeflate_zlib_compress_bound(compressor, s.filtered.size()));
  const std::size_t compressed = libdeflate_zlib_compress(
      compressor, s.filtered.data(), s.filtered.size(), s.compressed.data(), s.compressed.size());
  if (compressed == 0) return Error{"compression failed"}; // cannot happen with the bound

  std::vector<Byte> png;
  const std::size_t idatChunks = compressed / kMaxChunkLength + 1;
  std::size_t textBytes = 0;
  for (const PngText &t : options.text) textBytes += 12 + t.keyword.size() + 5 + t.text.size();
  png.reserve(8 + 25 + 3 * 12 + 4 + 1 + 32 + textBytes + 12 * idatChunks + compressed + 12);
  const Byte signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  png.insert(png.end(), signature, signature + 8);
  putHeader(png, pixels.width, pixels.height, channels);
  if (options.colorSpace == PngColorSpace::Srgb) putSrgbChunks(png);
  for (const PngText &t : options.text) putText(png, t);
  // One zlib stream, split only where a chunk would pass PNG's 2^31 - 1 byte limit.
  for (std::size_t at = 0; at < compressed; at += kMaxChunkLength)
    putChunk(png, "IDAT", s.compressed.data() + at, std::min(kMaxChunkLength, compressed - at));
  putChunk(png, "IEND", nullptr, 0);
  return png;
}

} // namespace sl
