#pragma once
// PNG bytes -> pixels through libpng, whose errors come back in the Result and never reach
// stderr. Every PNG that shadelab reads (textures, `compare` inputs, the batch's resume check)
// comes here; other formats go through OpenImageIO.
//
// Why not OpenImageIO for PNG too: its PNG reader's error callback records libpng's message and
// returns, and libpng then calls its default handler, which prints "libpng error: ..." to stderr
// before jumping back. So a corrupt PNG printed a stray line before shadelab's own error, and the
// reason was in OpenImageIO's text twice more (OpenImageIO 2.4.7; still so upstream), with no
// option to stop it. Here png_set_error_fn installs a callback that keeps the message and jumps
// at once, so the reason appears once, in the error.
//
// Decoded as OpenImageIO decodes PNG: palette, grey below 8 bits and tRNS expanded
// (png_set_expand), so 1 (grey), 2 (grey, alpha), 3 (RGB) or 4 (RGBA) channels of 8 or 16 bits,
// rows top to bottom, interlaced files de-interlaced, alpha straight (as stored), no gamma applied.
// Warnings (an ancillary chunk with a bad CRC, which libpng skips) are dropped, as OpenImageIO
// dropped them. Critical chunks must pass their CRC.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"

namespace sl {

struct PngHeader {
  std::uint32_t width = 0, height = 0;
  int channels = 0;  // after expansion: 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  int bitDepth = 0;  // after expansion: 8 or 16
  bool srgb = false; // the file has an sRGB chunk
  double gamma = 0;  // the gAMA chunk's file gamma (0.45455 for 1/2.2); 0 without one
};

struct PngImage {
  PngHeader header;
  // width × height × channels samples, rows top to bottom; the one that bitDepth names is filled.
  std::vector<std::uint8_t> samples8;
  std::vector<std::uint16_t> samples16;
};

// Starts with the 8-byte PNG signature.
bool hasPngSignature(std::span<const std::uint8_t> bytes);

// The whole file when it starts with the PNG signature; std::nullopt when it does not or cannot
// be opened (the caller's other reader then says why).
std::optional<std::vector<std::uint8_t>> readIfPng(const std::filesystem::path &path);

// Errors are one line, without a file name (the caller adds it): "libpng: IDAT: CRC error",
// "libpng: unexpected end of file".
Result<PngHeader> readPngHeader(std::span<const std::uint8_t> bytes);

// Called with the header before any pixel memory is allocated; an error refuses the image (a size
// limit) and decodePng returns that error as it is.
using PngHeaderCheck = std::function<Result<void>(const PngHeader &)>;

// A text chunk (tEXt, zTXt or iTXt): keyword and text as stored (Latin-1 for tEXt and zTXt,
// UTF-8 for iTXt).
struct PngTextChunk {
  std::string keyword;
  std::string text;
};

// The text chunks before the first IDAT (where shadelab writes its own, image/provenance.h), in
// file order; the pixels are not decoded. Errors as readPngHeader's.
Result<std::vector<PngTextChunk>> readPngText(std::span<const std::uint8_t> bytes);

Result<PngImage> decodePng(std::span<const std::uint8_t> bytes, const PngHeaderCheck &check = {});

} // namespace sl
