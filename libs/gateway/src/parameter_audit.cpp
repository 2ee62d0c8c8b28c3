#include "mrac/gateway/parameter_audit.hpp"

namespace mrac::gateway {

bool ParameterAudit::add(const AuditEntry& entry) noexcept {
  if (size_ == entries_.size()) {
    return false;
  }
  entries_[size_++] = entry;
  return true;
}

void ParameterAudit::remove_node(std::uint8_t node_id) noexcept {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < size_; ++i) {
    if (entries_[i].node_id != node_id) {
      entries_[kept++] = entries_[i];
    }
  }
  size_ = kept;
  next_ = 0;
  client_.reset();
  misses_ = 0;
}

std::optional<drive::CanFrame> ParameterAudit::next_request(std::int64_t now_ns) noexcept {
  if (size_ == 0 || (client_ && client_->busy()) || now_ns < next_due_ns_) {
    return std::nullopt;
  }
  next_ %= size_;
  const AuditEntry& entry = entries_[next_];
  client_.emplace(entry.node_id, timeout_ns_);
  next_due_ns_ = now_ns + interval_ns_;
  return client_->read(entry.index, entry.sub_index, now_ns);
}

AuditFinding ParameterAudit::finish(AuditEvent event, std::uint32_t value) noexcept {
  AuditFinding finding{event, entries_[next_ % size_], value};
  misses_ = 0;
  if (++next_ >= size_) {
    next_ = 0;
    ++rounds_;
  }
  return finding;
}

AuditFinding ParameterAudit::on_response(const drive::CanFrame& frame) noexcept {
  if (!client_ || !client_->busy() || client_->handle(frame) != drive::RxResult::kAccepted) {
    return {};
  }
  const AuditEntry& entry = entries_[next_ % size_];
  if (client_->status() == drive::SdoClientStatus::kDone && client_->value() == entry.expected) {
    ++matched_;
    return finish(AuditEvent::kMatched, client_->value());
  }
  // An abort (the object is gone) is as wrong as a different value.
  return finish(AuditEvent::kMismatch, client_->status() == drive::SdoClientStatus::kDone
                                           ? client_->value()
                                           : static_cast<std::uint32_t>(client_->abort_code()));
}

AuditFinding ParameterAudit::tick(std::int64_t now_ns) noexcept {
  if (!client_ || !client_->busy()) {
    return {};
  }
  if (!client_->tick(now_ns)) {
    return {};
  }
  if (++misses_ < kMaxMisses) {
    next_due_ns_ = now_ns;  // the same entry again, at once
    return {};
  }
  return finish(AuditEvent::kNoAnswer, 0);
}

}  // namespace mrac::gateway
