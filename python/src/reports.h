#pragma once
// shadelab.reference, compare and check: the engine's exact CPU reference, `compare`'s metrics
// (image/compare_report.h, the keys of `compare --json`) and the checker's per-pipeline results
// (check/check_report.h, the objects of `check --json`).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "scene_input.h"

namespace sl::py {

// The exact reference (reference/exact_reference.h) of a scene file or dict, spp a perfect square.
pybind11::array_t<float> reference(const pybind11::handle &scene, unsigned spp,
                                   const pybind11::handle &size, const pybind11::handle &overrides,
                                   unsigned threads);

// `compare --json` of two images (arrays or paths), as a dict.
pybind11::object compare(const pybind11::handle &a, const pybind11::handle &b,
                         const std::string &mask, double peak, const pybind11::handle &maxError);

// `check --json`'s object for one scene: {scene, passed, methods: [...]}, as a dict.
pybind11::object check(const pybind11::handle &scene, const pybind11::handle &shading,
                       const pybind11::handle &tolerance, const pybind11::handle &device,
                       const pybind11::handle &overrides, const pybind11::handle &validation);

// A JSON value as the Python value json.loads makes of it.
pybind11::object pythonValue(const std::string &json);

} // namespace sl::py
