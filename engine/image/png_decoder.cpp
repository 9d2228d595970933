#include "image/png_decoder.h"

#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include <png.h>

namespace sl {

namespace {

// libpng reports a failure by calling the error callback, which must not return: it jumps back to
// the setjmp of the step that called libpng (readInfo, readRows). Everything the callbacks touch
// is trivially destructible and the jump crosses only libpng's C frames and the callbacks, so no
// destructor is skipped.
struct ReadState {
  const std::uint8_t *data = nullptr;
  std::size_t size = 0, offset = 0;
  char message[256] = {}; // libpng's reason, set by onError
};

void onError(png_structp png, png_const_charp message) {
  auto *state = static_cast<ReadState *>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s",
                message && *message ? message : "unknown error");
  png_longjmp(png, 1);
}

// Warnings are about what libpng skips (an ancillary chunk with a bad CRC, an unknown sRGB
// profile): the image is whole, and one that loads prints nothing. Without this callback libpng's
// default would print them to stderr.
void onWarning(png_structp, png_const_charp) {}

void onRead(png_structp png, png_bytep out, png_size_t count) {
  auto *state = static_cast<ReadState *>(png_get_io_ptr(png));
  if (state->size - state->offset < count) png_error(png, "unexpected end of file");
  std::memcpy(out, state->data + state->offset, count);
  state->offset += count;
}

// libpng's two structs for one read, destroyed however the read ends.
struct Reader {
  explicit Reader(std::span<const std::uint8_t> bytes) {
    state.data = bytes.data();
    state.size = bytes.size();
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, onError, onWarning);
    if (png) info = png_create_info_struct(png);
    if (info) png_set_read_fn(png, &state, onRead);
  }
  ~Reader() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  }
  Reader(const Reader &) = delete;
  Reader &operator=(const Reader &) = delete;

  ReadState state;
  png_structp png = nullptr;
  png_infop info = nullptr;
};

Error failure(const Reader &r) {
  if (!r.info) return Error{"libpng: cannot create a reader (out of memory?)"};
  return Error{std::string("libpng: ") + r.state.message};
}

// The header, and the transformations that make the rows what PngHeader says (those OpenImageIO
// asks for). False when libpng failed: r.state.message says why.
bool readInfo(Reader &r, PngHeader &header) {
  if (!r.info) return false;
  if (setjmp(png_jmpbuf(r.png))) return false;
  png_read_info(r.png, r.info);
  png_set_expand(r.png); // palette -> RGB, grey 1/2/4 bits -> 8, tRNS -> alpha
  if constexpr (std::endian::native == std::endian::little) png_set_swap(r.png); // 16-bit samples
  png_set_interlace_handling(r.png);
  png_read_update_info(r.png, r.info);
  header.width = png_get_image_width(r.png, r.info);
  header.height = png_get_image_height(r.png, r.info);
  header.channels = png_get_channels(r.png, r.info);
  header.bitDepth = png_get_bit_depth(r.png, r.info);
  int intent = 0;
  header.srgb = png_get_sRGB(r.png, r.info, &intent) != 0;
  double gamma = 0;
  header.gamma = png_get_gAMA(r.png, r.info, &gamma) ? gamma : 0.0;
  return true;
}

// Every row (de-interlaced), then the chunks after the image up to IEND, each CRC checked.
bool readRows(Reader &r, png_bytepp rows) {
  if (setjmp(png_jmpbuf(r.png))) return false;
  png_read_image(r.png, rows);
  png_read_end(r.png, nullptr);
  return true;
}

} // namespace

bool hasPngSignature(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= 8 && png_sig_cmp(bytes.data(), 0, 8) == 0;
}

std::optional<std::vector<std::uint8_t>> readIfPng(const std::filesystem::path &path) {
  std::ifstream in(path, std::ios::binary);
  std::uint8_t signature[8] = {};
  if (!in.read(reinterpret_cast<char *>(signature), sizeof signature) ||
      !hasPngSignature(signature))
    return std::nullopt;
  std::vector<std::uint8_t> bytes(std::begin(signature), std::end(signature));
  bytes.insert(bytes.end(), std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return bytes; // a read error leaves the file short: decoding then says where it ends
}

Result<PngHeader> readPngHeader(std::span<const std::uint8_t> bytes) {
  Reader r(bytes);
  PngHeader header;
  if (!readInfo(r, header)) return failure(r);
  return header;
}

Result<std::vector<PngTextChunk>> readPngText(std::span<const std::uint8_t> bytes) {
  Reader r(bytes);
  PngHeader header;
  if (!readInfo(r, header)) return failure(r);
  png_textp text = nullptr;
  const int count = png_get_text(r.png, r.info, &text, nullptr);
  std::vector<PngTextChunk> chunks;
  for (int i = 0; i < count; ++i) {
    const std::size_t length = text[i].compression >= PNG_ITXT_COMPRESSION_NONE
                                   ? text[i].itxt_length
                                   : text[i].text_length;
    chunks.push_back({text[i].key, std::string(text[i].text ? text[i].text : "", length)});
  }
  return chunks;
}

Result<PngImage> decodePng(std::span<const std::uint8_t> bytes, const PngHeaderCheck &check) {
  Reader r(bytes);
  PngImage image;
  if (!readInfo(r, image.header)) return failure(r);
  const PngHeader &h = image.header;
  if (check)
    if (Result<void> accepted = check(h); !accepted) return accepted.error();
  const std::size_t rowSamples = std::size_t(h.width) * std::size_t(h.channels);
  if ((h.bitDepth != 8 && h.bitDepth != 16) ||
      png_get_rowbytes(r.png, r.info) != rowSamples * std::size_t(h.bitDepth / 8))
    return Error{"libpng: unexpected row layout after expansion"}; // a libpng we do not know
  std::vector<png_bytep> rows(h.height);
  if (h.bitDepth == 16) {
    image.samples16.resize(rowSamples * h.height);
    for (std::uint32_t y = 0; y < h.height; ++y)
      rows[y] = reinterpret_cast<png_bytep>(image.samples16.data() + y * rowSamples);
  } else {
    image.samples8.resize(rowSamples * h.height);
    for (std::uint32_t y = 0; y < h.height; ++y) rows[y] = image.samples8.data() + y * rowSamples;
  }
  if (!readRows(r, rows.data())) return failure(r);
  return image;
}

} // namespace sl
