// mrac-bench-loop: execs /usr/bin/python3 bench_loop.py --bin <this folder> --root <repo> ...
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "mrac/common/version.hpp"
#include "mrac/service/guarded_main.hpp"

namespace {

int run(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--version") == 0) {
      std::printf("mrac-bench-loop %.*s\n", static_cast<int>(mrac::build_version().size()),
                  mrac::build_version().data());
      return 0;
    }
  }
  std::error_code error;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::string bin = error ? std::string(".") : self.parent_path().string();
  std::vector<std::string> args = {"/usr/bin/python3", MRAC_BENCH_SCRIPT, "--bin", bin,
                                   "--root",           MRAC_SOURCE_DIR};
  for (int i = 1; i < argc; ++i) {
    args.emplace_back(argv[i]);
  }
  std::vector<char*> c_args;
  for (auto& a : args) {
    c_args.push_back(a.data());
  }
  c_args.push_back(nullptr);
  execv(c_args[0], c_args.data());
  std::fprintf(stderr, "mrac-bench-loop: cannot run /usr/bin/python3: %s\n", std::strerror(errno));
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::guarded_main("mrac-bench-loop", argc, argv, run);
}
