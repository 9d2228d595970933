// The libdeflate PNG encoder (engine/image/png_encoder.h) and image_io's PNG path through it.
// Files are read back with OpenImageIO, i.e. libpng, which checks every chunk's CRC and the zlib
// stream's Adler-32: a round trip that compares equal is a valid PNG with the exact pixels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <unistd.h>

#include "core/atomic_file.h"
#include "image/image_io.h"
#include "image/png_encoder.h"
#include "png_chunks.h"

namespace fs = std::filesystem;
using namespace sl;

namespace {

struct TestImage {
  std::string name;
  std::uint32_t width, height;
  int channels;
  std::vector<std::uint8_t> bytes; // tightly packed
};

TestImage noise(std::uint32_t w, std::uint32_t h, int channels) {
  TestImage t{fmt::format("noise{}x{}x{}", w, h, channels), w, h, channels, {}};
  std::uint32_t state = 12345;
  t.bytes.resize(std::size_t(w) * h * channels);
  for (std::uint8_t &b : t.bytes) b = std::uint8_t((state = state * 1664525u + 1013904223u) >> 24);
  return t;
}

// Smooth in x and y with a hard edge and a flat band: every filter has something to predict.
TestImage gradient(std::uint32_t w, std::uint32_t h, int channels) {
  TestImage t{fmt::format("gradient{}x{}x{}", w, h, channels), w, h, channels, {}};
  t.bytes.resize(std::size_t(w) * h * channels);
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        const std::uint32_t v = c == 0 ? x : c == 1 ? y : c == 2 ? (x + y) / 2 : 255 - x / 2;
        t.bytes[(std::size_t(y) * w + x) * channels + c] =
            std::uint8_t(y > h / 2 && x < w / 3 ? 77 : v);
      }
  return t;
}

std::vector<TestImage> testImages(int channels) {
  return {noise(1, 1, channels),     noise(3, 2, channels),        noise(17, 5, channels),
          noise(256, 256, channels), gradient(256, 256, channels), gradient(17, 5, channels)};
}

fs::path outputDir(const std::string &name) {
  const fs::path dir = fs::path(SHADELAB_TEST_OUTPUT_DIR) / "png_encoder" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void writeBytes(const fs::path &path, const std::vector<std::uint8_t> &bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char *>(bytes.data()), std::streamsize(bytes.size()));
}

struct Decoded {
  int width = 0, height = 0, channels = 0;
  std::string colorSpace;
  std::vector<std::uint8_t> bytes;
};

// libpng through OpenImageIO, alpha as stored (OpenImageIO would otherwise premultiply it).
Decoded decode(const fs::path &path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path.string(), &config);
  Decoded d;
  if (!in) return d;
  const OIIO::ImageSpec &spec = in->spec();
  d.width = spec.width, d.height = spec.height, d.channels = spec.nchannels;
  d.colorSpace = spec.get_string_attribute("oiio:ColorSpace");
  d.bytes.resize(std::size_t(d.width) * d.height * d.channels);
  if (!in->read_image(0, 0, 0, d.channels, OIIO::TypeDesc::UINT8, d.bytes.data())) d.bytes.clear();
  return d;
}

void expectRoundTrip(const TestImage &t, const PngOptions &options, const fs::path &dir) {
  const std::string what =
      fmt::format("{} level {} filter {}", t.name, options.level, toString(options.filter));
  Result<std::vector<std::uint8_t>> png = encodePng(
      {.bytes = t.bytes, .width = t.width, .height = t.height, .channels = t.channels}, options);
  ASSERT_TRUE(png.ok()) << what << ": " << png.error().message;
  const fs::path path = dir / (t.name + ".png");
  writeBytes(path, *png);
  const Decoded d = decode(path);
  EXPECT_EQ(d.width, int(t.width)) << what;
  EXPECT_EQ(d.height, int(t.height)) << what;
  EXPECT_EQ(d.channels, t.channels) << what;
  EXPECT_TRUE(d.bytes == t.bytes) << what;
}

// The chunk types in file order, checking that each chunk fits the file.
std::vector<std::string> chunkTypes(const std::vector<std::uint8_t> &png) {
  std::vector<std::string> types;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::size_t length = std::size_t(png[at]) << 24 | std::size_t(png[at + 1]) << 16 |
                               std::size_t(png[at + 2]) << 8 | png[at + 3];
    types.emplace_back(reinterpret_cast<const char *>(&png[at + 4]), 4);
    at += 12 + length;
    if (at > png.size()) types.push_back("(overruns the file)");
  }
  return types;
}

std::vector<std::uint8_t> readBytes(const fs::path &path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int lineCount(const std::string &s) {
  return int(std::count(s.begin(), s.end(), '\n')) + (s.empty() || s.back() == '\n' ? 0 : 1);
}

} // namespace

TEST(PngEncoder, RgbAndRgbaRoundTripExactlyAtEveryLevel) {
  for (int channels : {3, 4})
    for (int level : {-1, 0, 1, 6, 9}) {
      const fs::path dir = outputDir(fmt::format("levels_{}_{}", channels, level));
      for (const TestImage &t : testImages(channels)) expectRoundTrip(t, {.level = level}, dir);
    }
}

TEST(PngEncoder, EveryRowFilterDecodesExactly) {
  for (int channels : {3, 4})
    for (PngFilter filter : {PngFilter::None, PngFilter::Sub, PngFilter::Up, PngFilter::Average,
                             PngFilter::Paeth, PngFilter::Adaptive})
      for (int level : {1, 6}) {
        const fs::path dir =
            outputDir(fmt::format("filter_{}_{}_{}", toString(filter), channels, level));
        for (const TestImage &t : testImages(channels))
          expectRoundTrip(t, {.level = level, .filter = filter}, dir);
      }
}

// RGBA given with dropAlpha: the same file, byte for byte, as encoding its RGB copy, for every
// filter (those that look at the row above must see the RGB row, not the RGBA one).
TEST(PngEncoder, DroppingAlphaWritesTheRgbImage) {
  for (PngFilter filter : {PngFilter::None, PngFilter::Sub, PngFilter::Up, PngFilter::Average,
                           PngFilter::Paeth, PngFilter::Adaptive})
    for (const TestImage &t : testImages(4)) {
      std::vector<std::uint8_t> rgb;
      for (std::size_t i = 0; i < t.bytes.size(); i += 4)
        rgb.insert(rgb.end(), t.bytes.begin() + std::ptrdiff_t(i),
                   t.bytes.begin() + std::ptrdiff_t(i + 3));
      const PngOptions options{.level = 6, .filter = filter};
      Result<std::vector<std::uint8_t>> fromRgba = encodePng({.bytes = t.bytes,
                                                              .width = t.width,
                                                              .height = t.height,
                                                              .channels = 4,
                                                              .dropAlpha = true},
                                                             options);
      Result<std::vector<std::uint8_t>> fromRgb =
          encodePng({.bytes = rgb, .width = t.width, .height = t.height, .channels = 3}, options);
      ASSERT_TRUE(fromRgba.ok() && fromRgb.ok());
      EXPECT_TRUE(*fromRgba == *fromRgb) << t.name << " " << toString(filter);
    }
  const std::vector<std::uint8_t> three(3 * 4 * 2, 7);
  EXPECT_FALSE(
      encodePng({.bytes = three, .width = 4, .height = 2, .channels = 3, .dropAlpha = true}).ok())
      << "dropping alpha from RGB must be an error";
}

TEST(PngEncoder, RowStrideSkipsPaddingBetweenRows) {
  const TestImage t = gradient(17, 5, 3);
  const std::size_t row = 17 * 3, stride = row + 5;
  std::vector<std::uint8_t> padded(stride * 5, 0xee);
  for (std::size_t y = 0; y < 5; ++y)
    std::copy_n(t.bytes.begin() + std::ptrdiff_t(y * row), row,
                padded.begin() + std::ptrdiff_t(y * stride));
  // The last row needs no padding after it.
  padded.resize(stride * 4 + row);
  Result<std::vector<std::uint8_t>> png =
      encodePng({.bytes = padded, .width = 17, .height = 5, .channels = 3, .rowStride = stride},
                {.level = 6, .filter = PngFilter::Paeth});
  ASSERT_TRUE(png.ok()) << png.error().message;
  const fs::path path = outputDir("stride") / "padded.png";
  writeBytes(path, *png);
  EXPECT_TRUE(decode(path).bytes == t.bytes);
}

TEST(PngEncoder, LevelZeroIsStoredAndHigherLevelsCompress) {
  const TestImage t = gradient(256, 256, 3);
  const PngPixels pixels{.bytes = t.bytes, .width = 256, .height = 256, .channels = 3};
  Result<std::vector<std::uint8_t>> stored = encodePng(pixels, {.level = 0});
  Result<std::vector<std::uint8_t>> fast = encodePng(pixels, {.level = 1});
  Result<std::vector<std::uint8_t>> filtered =
      encodePng(pixels, {.level = 1, .filter = PngFilter::Up});
  ASSERT_TRUE(stored.ok() && fast.ok() && filtered.ok());
  EXPECT_GT(stored->size(), t.bytes.size()) << "stored blocks hold every byte, plus framing";
  EXPECT_LT(fast->size(), stored->size());
  EXPECT_LT(filtered->size(), t.bytes.size() / 4) << "a gradient is what row filters are for";
  const std::vector<std::uint8_t> flat(t.bytes.size(), 77);
  Result<std::vector<std::uint8_t>> flatPng =
      encodePng({.bytes = flat, .width = 256, .height = 256, .channels = 3}, {.level = 1});
  ASSERT_TRUE(flatPng.ok());
  EXPECT_LT(flatPng->size(), flat.size() / 100) << "a flat colour unfiltered is one long match";

  EXPECT_EQ(pngFilterForLevel(0), PngFilter::None);
  EXPECT_EQ(pngFilterForLevel(-1), pngFilterForLevel(6));
  EXPECT_EQ(libdeflateLevel(-1), libdeflateLevel(6));
  EXPECT_EQ(libdeflateLevel(0), 0);
  EXPECT_EQ(libdeflateLevel(42), libdeflateLevel(9)) << "clamped like zlib's";
}

// Each thread has its own compressors and buffers: threads encoding at once, at different levels,
// get exactly what one thread gets.
TEST(PngEncoder, ThreadsEncodingAtOnceGetTheSameBytes) {
  const TestImage t = noise(256, 256, 3);
  const PngPixels pixels{.bytes = t.bytes, .width = 256, .height = 256, .channels = 3};
  const int levels[3] = {1, 6, 9};
  std::vector<std::vector<std::uint8_t>> expected;
  for (int level : levels) expected.push_back(encodePng(pixels, {.level = level}).value());
  std::vector<std::vector<std::uint8_t>> got(6);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] {
      for (int k = 0; k < 3; ++k) got[i] = encodePng(pixels, {.level = levels[i % 3]}).value();
    });
  for (std::thread &th : threads) th.join();
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(got[i] == expected[i % 3]) << i;
}

// sRGB-encoded outputs carry the chunks OpenImageIO's writer put in them (sRGB, with gAMA and
// cHRM); linear ones from writeImage(..., linear = true) (`shadelab reference --linear`) carry
// none, as before.
TEST(PngEncoder, ColourSpaceChunksMatchWhatOpenImageIOWrote) {
  const fs::path dir = outputDir("colour_space");
  const TestImage t = gradient(17, 5, 4);
  ASSERT_TRUE(writeImage8(dir / "srgb.png", 17, 5, t.bytes, 1).ok());
  EXPECT_EQ(chunkTypes(readBytes(dir / "srgb.png")),
            (std::vector<std::string>{"IHDR", "gAMA", "sRGB", "cHRM", "IDAT", "IEND"}));
  EXPECT_EQ(decode(dir / "srgb.png").colorSpace, "sRGB");

  ImageF linear = makeImage(17, 5, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
  ASSERT_TRUE(writeImage(dir / "linear.png", linear, true).ok());
  EXPECT_EQ(chunkTypes(readBytes(dir / "linear.png")),
            (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  const Decoded d = decode(dir / "linear.png");
  ASSERT_EQ(d.bytes.size(), 17u * 5 * 3);
  EXPECT_EQ(d.bytes[0], 64) << "the clamped linear value, not sRGB-encoded";

  // What OpenImageIO itself writes for oiio:ColorSpace sRGB has the same colour chunks, byte for
  // byte (its own extra oFFs and tEXt chunks aside).
  const fs::path oiioPath = dir / "oiio.png";
  {
    auto out = OIIO::ImageOutput::create(oiioPath.string());
    OIIO::ImageSpec spec(17, 5, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    ASSERT_TRUE(out && out->open(oiioPath.string(), spec));
    std::vector<std::uint8_t> rgb(17 * 5 * 3);
    rgbaToRgb8(t.bytes.data(), 17 * 5, rgb.data());
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) && out->close());
  }
  const std::vector<std::uint8_t> ours = readBytes(dir / "srgb.png"), theirs = readBytes(oiioPath);
  const auto colourChunks = [](const std::vector<std::uint8_t> &png) {
    // gAMA (16 bytes), sRGB (13), cHRM (44): right after the 8-byte signature and 25-byte IHDR.
    const std::string s(png.begin(), png.end());
    const std::size_t at = s.find("gAMA");
    return at == std::string::npos ? std::string() : s.substr(at - 4, 16 + 13 + 44);
  };
  EXPECT_EQ(colourChunks(ours), colourChunks(theirs));
  EXPECT_FALSE(colourChunks(ours).empty());
}

TEST(PngEncoder, ImpossibleImagesAreErrorsNotCrashes) {
  const std::vector<std::uint8_t> bytes(64, 0);
  const auto error = [&](PngPixels p) {
    Result<std::vector<std::uint8_t>> png = encodePng(p);
    return png.ok() ? std::string("(encoded)") : png.error().message;
  };
  EXPECT_NE(error({.bytes = bytes, .width = 0, .height = 4}).find("0x4"), std::string::npos);
  EXPECT_NE(error({.bytes = bytes, .width = 4, .height = 0}).find("4x0"), std::string::npos);
  EXPECT_NE(error({.bytes = bytes, .width = 4, .height = 4, .channels = 2}).find("channels"),
            std::string::npos);
  EXPECT_NE(error({.bytes = bytes, .width = 5, .height = 5}).find("64 bytes"), std::string::npos);
  EXPECT_NE(error({.bytes = bytes, .width = 4, .height = 2, .rowStride = 5}).find("stride"),
            std::string::npos);
  EXPECT_NE(error({.bytes = {}, .width = 0x80000000u, .height = 1}).find("2^31"),
            std::string::npos);

  const fs::path dir = outputDir("impossible");
  Result<void> written = writeImageRgb8(dir / "empty.png", 0, 4, {});
  ASSERT_FALSE(written.ok());
  EXPECT_EQ(lineCount(written.error().message), 1) << written.error().message;
  EXPECT_NE(written.error().message.find("empty.png"), std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_FALSE(writeImage8(dir / "short.png", 4, 4, std::vector<std::uint8_t>(63), 1).ok())
      << "too few RGBA bytes is an error, not a read past the end";
  EXPECT_TRUE(fs::is_empty(dir));
}

// A write that fails leaves no file, neither the output nor the temporary one, and says so in one
// line that names the output.
TEST(PngEncoder, FailedWritesLeaveNoFileAndNameIt) {
  const TestImage t = gradient(17, 5, 3);
  const fs::path dir = outputDir("unwritable");

  // A folder that is not writable. root can write there anyway: then only the case below runs.
  const fs::path readOnly = dir / "read_only";
  fs::create_directories(readOnly);
  fs::permissions(readOnly, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(readOnly.c_str(), W_OK) != 0) {
    Result<void> written = writeImageRgb8(readOnly / "x.png", 17, 5, t.bytes, 1);
    ASSERT_FALSE(written.ok());
    EXPECT_EQ(lineCount(written.error().message), 1) << written.error().message;
    EXPECT_NE(written.error().message.find((readOnly / "x.png").string()), std::string::npos)
        << written.error().message;
  }
  fs::permissions(readOnly, fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(readOnly));

  // The temporary file cannot be created (a folder has its name): the encoder's own write fails
  // after the output path was checked.
  const fs::path out = dir / "blocked.png";
  fs::create_directories(temporaryPathBeside(out));
  Result<void> written = writeImageRgb8(out, 17, 5, t.bytes, 1);
  ASSERT_FALSE(written.ok());
  EXPECT_EQ(lineCount(written.error().message), 1) << written.error().message;
  EXPECT_NE(written.error().message.find(out.string() + ": cannot write"), std::string::npos)
      << written.error().message;
  EXPECT_FALSE(fs::exists(out));
  fs::remove(temporaryPathBeside(out));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1)
      << "only the read-only folder is left";
}

// Text chunks are added and nothing else changes: without them the file is, byte for byte, the
// file encoded without text (so the pixels and every other chunk are as before); each has a
// CRC that zlib agrees with, sits before the image data, and libpng (through OpenImageIO) reads
// tEXt and iTXt back as written.
TEST(PngEncoder, TextChunksAddOnlyThemselves) {
  const TestImage t = gradient(17, 5, 3);
  const PngPixels pixels{.bytes = t.bytes, .width = t.width, .height = t.height, .channels = 3};
  const std::vector<PngText> text = {{"shadelab:scene", "a b.json"},
                                     {"shadelab:camera", "na\xc3\xafve \xe2\x86\x92 UTF-8"},
                                     {"Software", "shadelab test"}};
  Result<std::vector<std::uint8_t>> with = encodePng(pixels, {.text = text});
  Result<std::vector<std::uint8_t>> without = encodePng(pixels);
  ASSERT_TRUE(with.ok() && without.ok());
  const std::string withText(with->begin(), with->end());
  EXPECT_EQ(test::withoutTextChunks(withText), std::string(without->begin(), without->end()));
  const test::PngChunks chunks = test::pngChunks(withText);
  ASSERT_TRUE(chunks.signatureOk && chunks.complete);
  std::vector<std::string> types;
  for (const test::PngChunk &c : chunks.chunks) {
    EXPECT_TRUE(c.crcOk) << c.type;
    types.push_back(c.type);
  }
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "gAMA", "sRGB", "cHRM", "tEXt", "iTXt", "tEXt",
                                             "IDAT", "IEND"}));
  const fs::path path = outputDir("text") / "text.png";
  writeBytes(path, *with);
  auto in = OIIO::ImageInput::open(path.string());
  ASSERT_TRUE(in) << OIIO::geterror();
  EXPECT_EQ(in->spec().get_string_attribute("shadelab:scene"), "a b.json");
  EXPECT_EQ(in->spec().get_string_attribute("shadelab:camera"), "na\xc3\xafve \xe2\x86\x92 UTF-8");
  EXPECT_EQ(in->spec().get_string_attribute("Software"), "shadelab test");
  EXPECT_TRUE(decode(path).bytes == t.bytes);
}

// The specification's keyword rules (§11.3.4.2), and no NUL in the text.
TEST(PngEncoder, BadTextKeywordsAreRefused) {
  const TestImage t = noise(3, 2, 3);
  const PngPixels pixels{.bytes = t.bytes, .width = t.width, .height = t.height, .channels = 3};
  const std::string nul("a\0b", 3);
  const std::string longest(79, 'k'), tooLong(80, 'k');
  for (const PngText &bad : std::vector<PngText>{{"", "x"},
                                                 {tooLong, "x"},
                                                 {" lead", "x"},
                                                 {"trail ", "x"},
                                                 {"two  spaces", "x"},
                                                 {"tab\there", "x"},
                                                 {"del\x7f", "x"},
                                                 {"nbsp\xa0", "x"},
                                                 {"ok", nul}}) {
    const std::vector<PngText> text = {bad};
    Result<std::vector<std::uint8_t>> png = encodePng(pixels, {.text = text});
    EXPECT_FALSE(png.ok()) << "keyword '" << bad.keyword << "' accepted";
  }
  for (const PngText &good : std::vector<PngText>{
           {longest, "x"}, {"one space", ""}, {"Latin-1 \xe9", "x"}, {"k", "line 1\nline 2"}}) {
    const std::vector<PngText> text = {good};
    Result<std::vector<std::uint8_t>> png = encodePng(pixels, {.text = text});
    EXPECT_TRUE(png.ok()) << "keyword '" << good.keyword << "': " << png.error().message;
  }
}
