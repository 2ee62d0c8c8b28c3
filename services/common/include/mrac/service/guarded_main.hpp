#pragma once
/// The top of every executable: nothing escapes main() as an abort. Each main.cpp is
///   int main(int argc, char** argv) { return service::guarded_main("mrac-joint", argc, argv, run);
///   }
namespace mrac::service {

/// Runs `body(argc, argv)` and returns its exit code. An exception escaping `body` (a
/// std::exception or anything else) becomes one message on stderr naming `program`, e.g.
///   mrac-joint: fatal: uncaught exception: bad_function_call
/// and exit code 1.
int guarded_main(const char* program, int argc, char** argv, int (*body)(int, char**)) noexcept;

}  // namespace mrac::service
