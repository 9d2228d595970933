#pragma once
// A PNG file's chunks, read as the PNG specification (§5) lays them out, independently of the
// encoder and of libpng: the signature, then length, type, data and a CRC-32 each, the CRC
// checked with zlib's crc32 (libpng only warns about a bad CRC on an ancillary chunk such as
// tEXt, and skips it, so reading a file through it proves nothing about them).
#include <cstdint>
#include <string>
#include <vector>

#include <zlib.h>

namespace sl::test {

struct PngChunk {
  std::string type; // "IHDR", "tEXt", ...
  std::string data;
  bool crcOk = false;
};

struct PngChunks {
  bool signatureOk = false;
  bool complete = false; // every chunk whole, IEND last, nothing after it
  std::vector<PngChunk> chunks;
};

inline std::uint32_t bigEndian32(const std::string &s, std::size_t at) {
  return std::uint32_t(std::uint8_t(s[at])) << 24 | std::uint32_t(std::uint8_t(s[at + 1])) << 16 |
         std::uint32_t(std::uint8_t(s[at + 2])) << 8 | std::uint32_t(std::uint8_t(s[at + 3]));
}

inline PngChunks pngChunks(const std::string &file) {
  PngChunks r;
  r.signatureOk = file.size() >= 8 && file.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
  if (!r.signatureOk) return r;
  std::size_t at = 8;
  while (file.size() - at >= 12) {
    const std::uint32_t length = bigEndian32(file, at);
    if (file.size() - at - 12 < length) return r;
    PngChunk c{file.substr(at + 4, 4), file.substr(at + 8, length), false};
    const auto *typeAndData = reinterpret_cast<const Bytef *>(file.data() + at + 4);
    c.crcOk = crc32(0L, typeAndData, uInt(length + 4)) == bigEndian32(file, at + 8 + length);
    r.chunks.push_back(std::move(c));
    at += 12 + length;
    if (r.chunks.back().type == "IEND") {
      r.complete = at == file.size();
      return r;
    }
  }
  return r;
}

// The file without its text chunks (tEXt, iTXt, zTXt): what two files of the same pixels share
// when they record different provenance.
inline std::string withoutTextChunks(const std::string &file) {
  std::string out = file.substr(0, 8);
  std::size_t at = 8;
  while (file.size() - at >= 12) {
    const std::uint32_t length = bigEndian32(file, at);
    const std::string type = file.substr(at + 4, 4);
    if (type != "tEXt" && type != "iTXt" && type != "zTXt") out += file.substr(at, 12 + length);
    at += 12 + std::size_t(length);
    if (at > file.size()) break;
  }
  return out;
}

} // namespace sl::test
