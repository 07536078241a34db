#include "data_dir.h"

#include <filesystem>
#include <system_error>

namespace wbmppi::app {

namespace fs = std::filesystem;

std::string DataDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path share = exe.parent_path().parent_path() / "share" / "wbmppi";
    if (fs::is_directory(share / "configs", ec)) return share.string();
  }
  return WBMPPI_SOURCE_DIR;
}

void ResolveDataPath(std::string* path) {
  if (path->empty()) return;
  const fs::path p(*path);
  std::error_code ec;
  if (p.is_absolute() || fs::exists(p, ec)) return;
  const fs::path candidate = fs::path(DataDir()) / p;
  if (fs::exists(candidate, ec)) *path = candidate.string();
}

}  // namespace wbmppi::app
