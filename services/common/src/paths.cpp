#include "mrac/service/paths.hpp"

#include <system_error>

namespace mrac::service {

namespace fs = std::filesystem;

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}

Result<fs::path> project_root(const std::string& root_override) {
  if (!root_override.empty()) {
    const fs::path root = fs::absolute(root_override);
    if (!fs::is_directory(root / "deploy")) {
      return fail("--root '" + root_override + "' has no deploy/ folder");
    }
    return root;
  }
  for (fs::path dir = executable_dir(); !dir.empty(); dir = dir.parent_path()) {
    if (fs::exists(dir / "deploy" / "dds" / "loopback.xml")) {
      return dir;
    }
    // Installed (cmake --install, the Debian package): <prefix>/bin/../share/mrac-arm/deploy.
    if (const fs::path installed = dir / "share" / "mrac-arm";
        fs::exists(installed / "deploy" / "dds" / "loopback.xml")) {
      return installed;
    }
    if (dir == dir.root_path()) {
      break;
    }
  }
  // An out-of-tree build (cmake -S . -B /elsewhere): the source tree it was built from.
  const fs::path source = MRAC_SOURCE_DIR;
  if (fs::exists(source / "deploy" / "dds" / "loopback.xml")) {
    return source;
  }
  return fail("cannot find the project's deploy/ folder above " + executable_dir().string() +
              " nor in the source tree " + source.string() + "; pass --root <repository>");
}

fs::path sibling_executable(const std::string& name) { return executable_dir() / name; }

fs::path resolve(const fs::path& root, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute() || fs::exists(p)) {
    return p;
  }
  return root / p;
}

}  // namespace mrac::service
