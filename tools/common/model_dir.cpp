#include "model_dir.h"

#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

namespace hrik::tools {

namespace {

// The directory of the running executable, or "" if the kernel does not say.
std::string executableDir() {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof(path) - 1);
  if (n <= 0) return "";
  const std::string exe(path, static_cast<std::size_t>(n));
  const std::size_t slash = exe.rfind('/');
  return slash == std::string::npos ? "" : exe.substr(0, slash);
}

bool isDirectory(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

std::string shippedModelDir() {
  const std::string exe_dir = executableDir();
  if (!exe_dir.empty()) {
    const std::string installed = exe_dir + "/" + HRIK_MODELS_FROM_BINDIR;
    if (isDirectory(installed)) return installed;
  }
  return HRIK_MODEL_DIR;
}

}  // namespace hrik::tools
