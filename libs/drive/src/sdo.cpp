#include "mrac/drive/sdo.hpp"

#include "byte_order.hpp"

namespace mrac::drive {
namespace {

constexpr std::uint8_t kCommandMask = 0xE0;  // the 3-bit command specifier
constexpr std::uint8_t kSizeShift = 2;       // n: bytes that do not contain data

CanFrame make_sdo_frame(std::uint32_t id, std::uint8_t command, std::uint16_t index,
                        std::uint8_t sub_index) {
  CanFrame frame;
  frame.id = id;
  frame.dlc = 8;
  frame.data[0] = command;
  detail::put_u16(frame.data, 1, index);
  frame.data[3] = sub_index;
  return frame;
}

std::uint8_t expedited_flags(std::uint8_t size_bytes) {
  if (size_bytes == 0 || size_bytes > 4) {
    return sdo_cs::kExpedited;
  }
  return static_cast<std::uint8_t>(((4U - size_bytes) << kSizeShift) | sdo_cs::kExpedited |
                                   sdo_cs::kSizeIndicated);
}

std::uint32_t masked_value(std::uint32_t value, std::uint8_t size_bytes) {
  if (size_bytes == 0 || size_bytes >= 4) {
    return value;
  }
  return value & ((1U << (8U * size_bytes)) - 1U);
}

DecodeStatus check_frame(const CanFrame& frame, std::uint32_t expected_id) {
  if (!is_classic_data(frame)) {
    return DecodeStatus::kNotClassic;
  }
  if (frame.id != expected_id) {
    return DecodeStatus::kWrongId;
  }
  return frame.dlc == 8 ? DecodeStatus::kOk : DecodeStatus::kWrongDlc;
}

// Size of an expedited transfer from its command byte; 0 when the bits are not a valid
// expedited transfer. With e=1, s=0 the size is not indicated (n must then be 0): 4 bytes.
std::uint8_t expedited_size(std::uint8_t command, bool& size_indicated) {
  const bool expedited = (command & sdo_cs::kExpedited) != 0;
  size_indicated = (command & sdo_cs::kSizeIndicated) != 0;
  const auto unused = static_cast<std::uint8_t>((command >> kSizeShift) & 0x03U);
  if (!expedited || (!size_indicated && unused != 0)) {
    return 0;
  }
  return static_cast<std::uint8_t>(4U - unused);
}

}  // namespace

CanFrame encode_sdo_request(std::uint8_t node_id, const SdoRequest& request) noexcept {
  const std::uint32_t id = kSdoRequestBase + (node_id & 0x7FU);
  switch (request.type) {
    case SdoRequestType::kUpload:
      return make_sdo_frame(id, sdo_cs::kInitiateUploadRequest, request.index, request.sub_index);
    case SdoRequestType::kDownload: {
      const auto command = static_cast<std::uint8_t>(sdo_cs::kInitiateDownloadRequest |
                                                     expedited_flags(request.size_bytes));
      CanFrame frame = make_sdo_frame(id, command, request.index, request.sub_index);
      detail::put_u32(frame.data, 4, masked_value(request.value, request.size_bytes));
      return frame;
    }
    case SdoRequestType::kAbort:
      break;
  }
  return encode_sdo_abort(node_id, request.index, request.sub_index, request.abort_code, true);
}

DecodeStatus decode_sdo_request(const CanFrame& frame, std::uint8_t node_id,
                                SdoRequest& out) noexcept {
  if (const DecodeStatus status = check_frame(frame, kSdoRequestBase + node_id);
      status != DecodeStatus::kOk) {
    return status;
  }
  const std::uint8_t command = frame.data[0];
  out.index = detail::get_u16(frame.data, 1);
  out.sub_index = frame.data[3];
  out.value = 0;
  out.size_bytes = 0;
  out.abort_code = SdoAbortCode::kNone;
  switch (command & kCommandMask) {
    case sdo_cs::kInitiateUploadRequest:
      if ((command & ~kCommandMask) != 0) {
        return DecodeStatus::kBadContent;
      }
      out.type = SdoRequestType::kUpload;
      return DecodeStatus::kOk;
    case sdo_cs::kInitiateDownloadRequest: {
      bool size_indicated = false;
      const std::uint8_t size = expedited_size(command, size_indicated);
      if (size == 0 || (command & 0x10U) != 0) {
        return DecodeStatus::kBadContent;  // segmented transfer, or a reserved bit set
      }
      out.type = SdoRequestType::kDownload;
      out.size_bytes = size_indicated ? size : 0;
      out.value = masked_value(detail::get_u32(frame.data, 4), out.size_bytes);
      return DecodeStatus::kOk;
    }
    case sdo_cs::kAbort:
      if (command != sdo_cs::kAbort) {
        return DecodeStatus::kBadContent;
      }
      out.type = SdoRequestType::kAbort;
      out.abort_code = static_cast<SdoAbortCode>(detail::get_u32(frame.data, 4));
      return DecodeStatus::kOk;
    default:
      return DecodeStatus::kBadContent;
  }
}

CanFrame encode_sdo_response(std::uint8_t node_id, const SdoResponse& response) noexcept {
  const std::uint32_t id = kSdoResponseBase + (node_id & 0x7FU);
  switch (response.type) {
    case SdoResponseType::kUploadData: {
      const auto command = static_cast<std::uint8_t>(sdo_cs::kInitiateUploadResponse |
                                                     expedited_flags(response.size_bytes));
      CanFrame frame = make_sdo_frame(id, command, response.index, response.sub_index);
      detail::put_u32(frame.data, 4, masked_value(response.value, response.size_bytes));
      return frame;
    }
    case SdoResponseType::kDownloadAck:
      return make_sdo_frame(id, sdo_cs::kInitiateDownloadResponse, response.index,
                            response.sub_index);
    case SdoResponseType::kAbort:
      break;
  }
  return encode_sdo_abort(node_id, response.index, response.sub_index, response.abort_code);
}

DecodeStatus decode_sdo_response(const CanFrame& frame, std::uint8_t node_id,
                                 SdoResponse& out) noexcept {
  if (const DecodeStatus status = check_frame(frame, kSdoResponseBase + node_id);
      status != DecodeStatus::kOk) {
    return status;
  }
  const std::uint8_t command = frame.data[0];
  out.index = detail::get_u16(frame.data, 1);
  out.sub_index = frame.data[3];
  out.value = 0;
  out.size_bytes = 0;
  out.abort_code = SdoAbortCode::kNone;
  switch (command & kCommandMask) {
    case sdo_cs::kInitiateUploadResponse: {
      bool size_indicated = false;
      const std::uint8_t size = expedited_size(command, size_indicated);
      if (size == 0 || (command & 0x10U) != 0) {
        return DecodeStatus::kBadContent;
      }
      out.type = SdoResponseType::kUploadData;
      out.size_bytes = size;
      out.value = masked_value(detail::get_u32(frame.data, 4), size);
      return DecodeStatus::kOk;
    }
    case sdo_cs::kInitiateDownloadResponse:
      if (command != sdo_cs::kInitiateDownloadResponse) {
        return DecodeStatus::kBadContent;
      }
      out.type = SdoResponseType::kDownloadAck;
      return DecodeStatus::kOk;
    case sdo_cs::kAbort:
      if (command != sdo_cs::kAbort) {
        return DecodeStatus::kBadContent;
      }
      out.type = SdoResponseType::kAbort;
      out.abort_code = static_cast<SdoAbortCode>(detail::get_u32(frame.data, 4));
      return DecodeStatus::kOk;
    default:
      return DecodeStatus::kBadContent;
  }
}

CanFrame encode_sdo_abort(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub_index,
                          SdoAbortCode code, bool request_side) noexcept {
  const std::uint32_t base = request_side ? kSdoRequestBase : kSdoResponseBase;
  CanFrame frame = make_sdo_frame(base + (node_id & 0x7FU), sdo_cs::kAbort, index, sub_index);
  detail::put_u32(frame.data, 4, static_cast<std::uint32_t>(code));
  return frame;
}

}  // namespace mrac::drive
