#include "core/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <unistd.h>

namespace sl {

namespace fs = std::filesystem;

fs::path temporaryPathBeside(const fs::path &path) {
  return path.parent_path() / fmt::format(".{}.tmp-{}", path.filename().string(), ::getpid());
}

Result<void> writeFileAtomically(const fs::path &path, std::string_view bytes,
                                 ExistingFile existing) {
  auto failed = [&](std::string_view reason) {
    return Error{fmt::format("{}: cannot write: {}", path.string(), reason)};
  };
  const fs::path tmp = temporaryPathBeside(path);
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return failed(std::strerror(errno));
    out.write(bytes.data(), std::streamsize(bytes.size()));
    if (!out.flush()) {
      const std::string reason = std::strerror(errno);
      out.close();
      fs::remove(tmp, ec);
      return failed(reason);
    }
  }
  if (existing == ExistingFile::Replace) {
    fs::rename(tmp, path, ec);
    if (ec) {
      const std::string reason = ec.message();
      fs::remove(tmp, ec);
      return failed(reason);
    }
    return {};
  }
  // link() fails with EEXIST instead of replacing, unlike rename(). On a file system without hard
  // links, a rename after a check is the best there is.
  int linked = ::link(tmp.c_str(), path.c_str());
  int linkError = errno;
  if (linked != 0 && linkError != EEXIST && !fs::exists(path, ec)) {
    fs::rename(tmp, path, ec);
    linked = ec ? -1 : 0;
    linkError = ec ? ec.value() : 0;
  }
  fs::remove(tmp, ec);
  if (linked != 0)
    return failed(linkError == EEXIST ? "the file exists" : std::strerror(linkError));
  return {};
}

} // namespace sl
