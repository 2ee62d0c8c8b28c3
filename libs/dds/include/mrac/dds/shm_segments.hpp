#pragma once
/// Fast DDS's shared-memory files in /dev/shm, and removing those of dead participants.
///
/// Fast DDS 2.9.1 keeps, per participant, a segment `fastrtps_<16 hex>` and per SHM port
/// `fastrtps_port<N>` (plus `sem.fastrtps_port<N>_mutex`), each beside a lock file `<name>_el`
/// (ports also `<name>_sl`) that its owner holds with flock(2) while it lives. A SIGKILLed
/// participant leaves them behind. This is `fastdds shm clean`'s rule, in our code: a lock
/// file that nobody holds belongs to a dead owner. It never touches a file whose lock is held,
/// and leaves lock files younger than `min_age` alone (a starting participant creates its lock
/// file a moment before it takes the lock), so it is safe next to other live systems.
/// No Fast DDS headers: the launcher and the test harness use it without a participant.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "mrac/common/error.hpp"

namespace mrac::dds {

inline constexpr const char* kShmDir = "/dev/shm";

struct ShmCleanResult {
  int segments_removed = 0;  ///< dead participants' segments
  int ports_removed = 0;     ///< dead ports (a port is removed when no listener holds it)
  int in_use = 0;            ///< segments and ports left because their lock is held (or new)
};

/// Removes the Fast DDS segments and ports in `dir` whose lock file nobody holds and which is
/// at least `min_age` old. An error only when `dir` cannot be listed.
Result<ShmCleanResult> remove_dead_shm_segments(
    const std::string& dir = kShmDir, std::chrono::seconds min_age = std::chrono::seconds(5));

/// The Fast DDS lock files (`fastrtps_*_el` / `_sl`, full paths) in `dir` that process `pid`
/// holds now, from /proc/locks: the files a live participant of that process owns.
std::vector<std::string> shm_lock_files_held_by(pid_t pid, const std::string& dir = kShmDir);

/// The files that belong with a lock file: the lock itself, its segment, and for a port the
/// other lock and the `sem.*_mutex` file.
std::vector<std::string> shm_files_of_lock(const std::string& lock_path);

}  // namespace mrac::dds
