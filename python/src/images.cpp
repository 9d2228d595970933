#include "images.h"

#include <cstring>
#include <memory>

#include <fmt/format.h>

#include "image/compare_report.h"
#include "scene_input.h"

namespace sl::py {

namespace pyb = pybind11;

static_assert(sizeof(glm::vec4) == 4 * sizeof(float), "ImageF pixels are packed RGBA floats");

pyb::array_t<float> toArray(ImageF &&image) {
  auto pixels = std::make_unique<std::vector<glm::vec4>>(std::move(image.pixels));
  float *data = reinterpret_cast<float *>(pixels->data());
  pyb::capsule owner(pixels.get(),
                     [](void *p) { delete static_cast<std::vector<glm::vec4> *>(p); });
  pixels.release(); // the capsule owns it now
  const pyb::ssize_t w = image.width, h = image.height, f = sizeof(float);
  return pyb::array_t<float>({h, w, pyb::ssize_t(4)}, {w * 4 * f, 4 * f, f}, data, owner);
}

ImageFile imageArgument(const pyb::handle &image, const char *what) {
  if (pyb::isinstance<pyb::str>(image) || pyb::hasattr(image, "__fspath__")) {
    const std::string path = pyb::module_::import("os").attr("fspath")(image).cast<std::string>();
    return orRaise(readCompareInput(path));
  }
  // forcecast: any real dtype becomes float32 (a copy only where it is not already).
  const auto array =
      pyb::array_t<float, pyb::array::c_style | pyb::array::forcecast>::ensure(image);
  if (!array || array.ndim() != 3 || (array.shape(2) != 3 && array.shape(2) != 4) ||
      array.shape(0) < 1 || array.shape(1) < 1)
    throw pyb::value_error(fmt::format("{}: expected an image path or an array of shape "
                                       "(height, width, 4) or (height, width, 3)",
                                       what));
  const std::uint32_t h = std::uint32_t(array.shape(0)), w = std::uint32_t(array.shape(1));
  const std::size_t channels = std::size_t(array.shape(2));
  ImageFile file{makeImage(w, h, glm::vec4(1)), channels == 4};
  const float *src = array.data();
  for (std::size_t i = 0; i < file.image.pixels.size(); ++i)
    std::memcpy(&file.image.pixels[i], src + i * channels, channels * sizeof(float));
  return file;
}

} // namespace sl::py
