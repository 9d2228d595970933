#pragma once
// Images between the engine (core/float_image.h ImageF: linear RGBA floats, rows top to bottom,
// alpha = coverage) and numpy (float32 arrays of shape (height, width, 4), the same layout).
#include <pybind11/numpy.h>

#include "core/float_image.h"
#include "image/image_io.h"

namespace sl::py {

// The image as an array that owns its pixels (moved, not copied).
pybind11::array_t<float> toArray(ImageF &&image);

// An (H, W, 4) or (H, W, 3) array of any real type, or a path to an image file (read as
// `compare` reads it), as an image and whether it has coverage: an RGB array, like a file without
// alpha, has none (alpha 1 is then a placeholder). `what` names the argument in errors.
ImageFile imageArgument(const pybind11::handle &image, const char *what);

} // namespace sl::py
