#pragma once
// What the accuracy bench writes (accuracy_bench.h): results.json, results.csv, the effects
// section's effects_*.csv, report.md and, through scripts/plot_bench.py (copied beside the
// executable), the PNG plots.
#include <filesystem>

#include "accuracy/accuracy_bench.h"

namespace sl {

// Into `dir`, which exists. Without python3 and matplotlib the plots are left out with a warning
// and report.md does not show them.
Result<void> writeBenchOutputs(const BenchReport &report, const std::filesystem::path &dir);

} // namespace sl
