#pragma once
/// CiA 301 expedited SDO: initiate upload/download requests (0x600 + node), their responses
/// (0x580 + node) and abort transfer. All SDO frames have DLC 8. Segmented and block transfers
/// are not supported: every object served here fits in 4 bytes.
#include <cstdint>

#include "mrac/drive/cia301.hpp"

namespace mrac::drive {

/// Standard SDO abort codes (CiA 301 table 22).
enum class SdoAbortCode : std::uint32_t {
  kNone = 0,
  kToggleBit = 0x05030000,
  kTimeout = 0x05040000,
  kCommandSpecifier = 0x05040001,  ///< command specifier not valid or unknown
  kOutOfMemory = 0x05040005,
  kUnsupportedAccess = 0x06010000,
  kWriteOnly = 0x06010001,  ///< attempt to read a write-only object
  kReadOnly = 0x06010002,   ///< attempt to write a read-only object
  kNoObject = 0x06020000,   ///< object does not exist in the object dictionary
  kNotMappable = 0x06040041,
  kHardwareError = 0x06060000,
  kLengthMismatch = 0x06070010,  ///< data type does not match, length does not match
  kLengthTooHigh = 0x06070012,
  kLengthTooLow = 0x06070013,
  kNoSubIndex = 0x06090011,
  kValueRange = 0x06090030,  ///< invalid value for parameter (download only)
  kValueTooHigh = 0x06090031,
  kValueTooLow = 0x06090032,
  kGeneral = 0x08000000,
  kLocalControl = 0x08000021,
  kDeviceState = 0x08000022,  ///< not possible in the present device state
};

/// The first byte of each expedited frame, as the CiA 301 bit definitions give it.
namespace sdo_cs {
inline constexpr std::uint8_t kInitiateDownloadRequest = 0x20;   ///< ccs = 1
inline constexpr std::uint8_t kInitiateUploadRequest = 0x40;     ///< ccs = 2
inline constexpr std::uint8_t kInitiateUploadResponse = 0x40;    ///< scs = 2
inline constexpr std::uint8_t kInitiateDownloadResponse = 0x60;  ///< scs = 3
inline constexpr std::uint8_t kAbort = 0x80;                     ///< cs = 4
inline constexpr std::uint8_t kExpedited = 0x02;                 ///< e
inline constexpr std::uint8_t kSizeIndicated = 0x01;             ///< s
}  // namespace sdo_cs

enum class SdoRequestType : std::uint8_t { kUpload, kDownload, kAbort };

/// Client -> server.
struct SdoRequest {
  SdoRequestType type = SdoRequestType::kUpload;
  std::uint16_t index = 0;
  std::uint8_t sub_index = 0;
  std::uint32_t value = 0;      ///< download: the data bytes, little-endian
  std::uint8_t size_bytes = 0;  ///< download: 1-4, or 0 when the size is not indicated
  SdoAbortCode abort_code = SdoAbortCode::kNone;  ///< abort only
};

enum class SdoResponseType : std::uint8_t { kUploadData, kDownloadAck, kAbort };

/// Server -> client.
struct SdoResponse {
  SdoResponseType type = SdoResponseType::kDownloadAck;
  std::uint16_t index = 0;
  std::uint8_t sub_index = 0;
  std::uint32_t value = 0;      ///< upload: the data bytes, little-endian
  std::uint8_t size_bytes = 0;  ///< upload: 1-4 (4 when the server did not indicate a size)
  SdoAbortCode abort_code = SdoAbortCode::kNone;  ///< abort only
};

/// size_bytes 1-4 sets e=1, s=1 and n = 4 - size; 0 sends e=1, s=0 (size not indicated).
CanFrame encode_sdo_request(std::uint8_t node_id, const SdoRequest& request) noexcept;
/// Validates id 0x600 + node_id, DLC 8 and the command byte. Segment, block and otherwise
/// unknown command specifiers give kBadContent; a server answers those with kCommandSpecifier.
/// The index and sub-index fields are filled even then, for the abort response.
DecodeStatus decode_sdo_request(const CanFrame& frame, std::uint8_t node_id,
                                SdoRequest& out) noexcept;

/// size_bytes must be 1-4 for upload data.
CanFrame encode_sdo_response(std::uint8_t node_id, const SdoResponse& response) noexcept;
/// Validates id 0x580 + node_id, DLC 8 and the command byte (a non-expedited upload response
/// is kBadContent: this client does not do segmented transfers).
DecodeStatus decode_sdo_response(const CanFrame& frame, std::uint8_t node_id,
                                 SdoResponse& out) noexcept;

/// Shorthand for an abort response (or an abort request, with `request_side`).
CanFrame encode_sdo_abort(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub_index,
                          SdoAbortCode code, bool request_side = false) noexcept;

}  // namespace mrac::drive
