#pragma once
/// The exit codes of every executable (docs/operations.md, "Exit codes"). A script can tell
/// "fix the input and run again" (2) from "the input was fine, the work failed" (1).

namespace mrac::service {

/// The work was done: a run ended normally, a move was done, --help or --version.
inline constexpr int kExitOk = 0;
/// A runtime failure: the bus or a DDS participant did not come up, a move was rejected, no
/// data, a FAULT or a failed child ended the run, an uncaught exception.
inline constexpr int kExitFailure = 1;
/// Bad input, found before anything started: a usage error (unknown option, value out of range,
/// missing argument) or a configuration error (a robot, control, launch or warm-start file that
/// is missing, unreadable or refused; a --root without deploy/).
inline constexpr int kExitBadInput = 2;
/// A time bound ended the run: the gateway's --lockstep-timeout-s, mrac-launch's --timeout-s.
inline constexpr int kExitTimeout = 3;

}  // namespace mrac::service
