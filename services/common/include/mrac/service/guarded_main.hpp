#pragma once
/// Nothing escapes main() as an abort. Every main.cpp uses run_main() (run_main.hpp), which
/// guards its body the same way; this is the guard alone, for a main without the skeleton.
namespace mrac::service {

/// Runs `body(argc, argv)` and returns its exit code. An exception escaping `body` (a
/// std::exception or anything else) becomes one message on stderr naming `program`, e.g.
///   mrac-joint: fatal: uncaught exception: bad_function_call
/// and exit code 1.
int guarded_main(const char* program, int argc, char** argv, int (*body)(int, char**)) noexcept;

}  // namespace mrac::service
