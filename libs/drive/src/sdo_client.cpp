#include "mrac/drive/sdo_client.hpp"

namespace mrac::drive {

SdoClient::SdoClient(std::uint8_t server_node_id, std::int64_t timeout_ns) noexcept
    : node_id_(server_node_id), timeout_ns_(timeout_ns) {}

std::optional<CanFrame> SdoClient::start(const SdoRequest& request, std::int64_t now_ns) noexcept {
  if (busy()) {
    return std::nullopt;
  }
  status_ = SdoClientStatus::kBusy;
  pending_ = request.type;
  index_ = request.index;
  sub_index_ = request.sub_index;
  deadline_ns_ = now_ns + timeout_ns_;
  value_ = 0;
  size_bytes_ = 0;
  abort_code_ = SdoAbortCode::kNone;
  return encode_sdo_request(node_id_, request);
}

std::optional<CanFrame> SdoClient::read(std::uint16_t index, std::uint8_t sub_index,
                                        std::int64_t now_ns) noexcept {
  SdoRequest request;
  request.type = SdoRequestType::kUpload;
  request.index = index;
  request.sub_index = sub_index;
  return start(request, now_ns);
}

std::optional<CanFrame> SdoClient::write(std::uint16_t index, std::uint8_t sub_index,
                                         std::uint32_t value, std::uint8_t size_bytes,
                                         std::int64_t now_ns) noexcept {
  if (size_bytes < 1 || size_bytes > 4) {
    return std::nullopt;
  }
  SdoRequest request;
  request.type = SdoRequestType::kDownload;
  request.index = index;
  request.sub_index = sub_index;
  request.value = value;
  request.size_bytes = size_bytes;
  return start(request, now_ns);
}

RxResult SdoClient::handle(const CanFrame& frame) noexcept {
  SdoResponse response;
  const DecodeStatus status = decode_sdo_response(frame, node_id_, response);
  if (status != DecodeStatus::kOk) {
    return rx_.count(rx_result(status));
  }
  if (!busy()) {
    return rx_.count(RxResult::kIgnored);  // late, or a reply to another client
  }
  if (response.index != index_ || response.sub_index != sub_index_) {
    return rx_.count(RxResult::kBadContent);
  }
  switch (response.type) {
    case SdoResponseType::kAbort:
      status_ = SdoClientStatus::kAborted;
      abort_code_ = response.abort_code;
      break;
    case SdoResponseType::kUploadData:
      if (pending_ != SdoRequestType::kUpload) {
        return rx_.count(RxResult::kBadContent);
      }
      status_ = SdoClientStatus::kDone;
      value_ = response.value;
      size_bytes_ = response.size_bytes;
      break;
    case SdoResponseType::kDownloadAck:
      if (pending_ != SdoRequestType::kDownload) {
        return rx_.count(RxResult::kBadContent);
      }
      status_ = SdoClientStatus::kDone;
      break;
  }
  return rx_.count(RxResult::kAccepted);
}

std::optional<CanFrame> SdoClient::tick(std::int64_t now_ns) noexcept {
  if (!busy() || now_ns < deadline_ns_) {
    return std::nullopt;
  }
  status_ = SdoClientStatus::kTimedOut;
  abort_code_ = SdoAbortCode::kTimeout;
  return encode_sdo_abort(node_id_, index_, sub_index_, SdoAbortCode::kTimeout, true);
}

}  // namespace mrac::drive
