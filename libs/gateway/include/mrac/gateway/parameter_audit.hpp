#pragma once
/// Reads the drives' safety-relevant parameters back over SDO, one at a time, round robin, and
/// compares each with what bring-up wrote (0x6007, 0x605A, 0x1016, 0x1017), the PDO mappings
/// and the identity (0x1018) learned at bring-up. A drive whose parameters were changed behind
/// the gateway's back (another SDO client, a reboot) is found within one round. Pure: the
/// caller sends the requests and feeds the responses; time comes in as an argument.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "mrac/drive/sdo_client.hpp"
#include "mrac/safety/safety_types.hpp"

namespace mrac::gateway {

struct AuditEntry {
  std::uint8_t node_id = 0;
  std::uint16_t index = 0;
  std::uint8_t sub_index = 0;
  std::uint32_t expected = 0;
  /// What a mismatch means: kDriveParameter, or kDriveRebooted for the identity.
  safety::Reason reason = safety::Reason::kDriveParameter;
};

enum class AuditEvent : std::uint8_t { kNone, kMatched, kMismatch, kNoAnswer };

struct AuditFinding {
  AuditEvent event = AuditEvent::kNone;
  AuditEntry entry{};
  std::uint32_t value = 0;  ///< what the drive answered (kMismatch)
};

class ParameterAudit {
 public:
  static constexpr std::size_t kMaxEntries = 96;
  /// Consecutive unanswered reads of one entry before that is a finding.
  static constexpr int kMaxMisses = 3;

  /// One read every `interval_ns`; a read unanswered for `timeout_ns` is a miss.
  ParameterAudit(std::int64_t interval_ns, std::int64_t timeout_ns) noexcept
      : interval_ns_(interval_ns), timeout_ns_(timeout_ns) {}

  /// Set-up. False when the table is full.
  bool add(const AuditEntry& entry) noexcept;
  /// Set-up: forgets the entries of `node_id` (before its bring-up adds them again).
  void remove_node(std::uint8_t node_id) noexcept;
  std::size_t size() const noexcept { return size_; }

  /// The SDO upload request to send now, if one is due. Real-time: no allocation.
  std::optional<drive::CanFrame> next_request(std::int64_t now_ns) noexcept;
  /// An SDO response from the bus: the finding for the entry being read. Real-time.
  AuditFinding on_response(const drive::CanFrame& frame) noexcept;
  /// A read unanswered for kMaxMisses timeouts in a row is kNoAnswer. Real-time.
  AuditFinding tick(std::int64_t now_ns) noexcept;

  std::uint64_t reads_matched() const noexcept { return matched_; }
  /// Full passes over every entry with every read matched.
  std::uint64_t rounds() const noexcept { return rounds_; }

 private:
  AuditFinding finish(AuditEvent event, std::uint32_t value) noexcept;

  std::int64_t interval_ns_;
  std::int64_t timeout_ns_;
  std::array<AuditEntry, kMaxEntries> entries_{};
  std::size_t size_ = 0;
  std::size_t next_ = 0;
  std::optional<drive::SdoClient> client_;
  std::int64_t next_due_ns_ = 0;
  int misses_ = 0;
  std::uint64_t matched_ = 0, rounds_ = 0;
};

}  // namespace mrac::gateway
