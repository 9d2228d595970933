#pragma once
// Files written whole or not at all: the bytes go to a temporary file beside the destination,
// which is then renamed (or linked) into place, so that a failure or a crash never leaves a partial
// file and a reader sees either the old file or the complete new one.
#include <filesystem>
#include <string_view>

#include "core/result.h"

namespace sl {

// The temporary name beside `path` that a write goes to first: ".NAME.tmp-PID" in its folder.
std::filesystem::path temporaryPathBeside(const std::filesystem::path &path);

enum class ExistingFile { Replace, Keep };

// Writes `bytes` to `path`. ExistingFile::Keep never replaces a file already there (the check and
// the placing are one step, a hard link); the error then says it exists. Errors are one line:
// "PATH: cannot write: REASON".
Result<void> writeFileAtomically(const std::filesystem::path &path, std::string_view bytes,
                                 ExistingFile existing = ExistingFile::Replace);

} // namespace sl
