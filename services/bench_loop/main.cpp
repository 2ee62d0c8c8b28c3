// mrac-bench-loop: execs /usr/bin/python3 bench_loop.py --bin <this folder> --root <repo> ...
// The script parses the command line (argparse) and keeps the exit codes of
// mrac/service/exit_codes.hpp.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "mrac/common/version.hpp"
#include "mrac/service/run_main.hpp"

namespace {

mrac::service::Outcome run(mrac::service::Main& main) {
  const std::vector<std::string> argv = main.argv();
  for (std::size_t i = 1; i < argv.size(); ++i) {
    if (argv[i] == "--version") {
      std::printf("mrac-bench-loop %.*s\n", static_cast<int>(mrac::build_version().size()),
                  mrac::build_version().data());
      return mrac::service::kExitOk;
    }
  }
  std::error_code error;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::string bin = error ? std::string(".") : self.parent_path().string();
  std::vector<std::string> args = {"/usr/bin/python3", MRAC_BENCH_SCRIPT, "--bin", bin,
                                   "--root",           MRAC_SOURCE_DIR};
  args.insert(args.end(), argv.begin() + 1, argv.end());
  std::vector<char*> c_args;
  for (auto& a : args) {
    c_args.push_back(a.data());
  }
  c_args.push_back(nullptr);
  execv(c_args[0], c_args.data());
  return mrac::service::failure(std::string("cannot run /usr/bin/python3: ") +
                                std::strerror(errno));
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main({.program = "mrac-bench-loop",
                                  .about = "mrac-bench-loop: the control loop's benchmark",
                                  .common_options = false,
                                  .logging = mrac::service::Logging::kNone,
                                  .report = mrac::service::Report::kStderr},
                                 argc, argv, run);
}
