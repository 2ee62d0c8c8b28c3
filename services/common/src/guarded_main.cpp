#include "mrac/service/guarded_main.hpp"

#include <cstdio>
#include <exception>

namespace mrac::service {

int guarded_main(const char* program, int argc, char** argv, int (*body)(int, char**)) noexcept {
  try {
    return body(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: fatal: uncaught exception: %s\n", program, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: fatal: uncaught exception of unknown type\n", program);
  }
  std::fflush(stderr);
  return 1;
}

}  // namespace mrac::service
