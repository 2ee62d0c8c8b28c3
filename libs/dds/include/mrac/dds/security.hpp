#pragma once
/// DDS Security of one participant (docs/security.md): the PKI-DH identity, the signed
/// permissions and governance made by deploy/security/make-pki, and the rtps protection the
/// governance sets. Set-up code only.
#include <string>
#include <string_view>

#include "mrac/common/error.hpp"

namespace mrac::dds {

/// The governance's rtps_protection_kind: NONE still authenticates every participant and
/// checks every writer and reader against the permissions; SIGN adds a signature (GMAC) to
/// every RTPS message, ENCRYPT encrypts them (AES-GCM).
enum class Protection { kNone, kSign, kEncrypt };

/// "NONE", "SIGN", "ENCRYPT" (any case); anything else is an error naming the value.
Result<Protection> parse_protection(std::string_view text);
/// "NONE", "SIGN", "ENCRYPT".
const char* protection_name(Protection protection);

/// The files of one role, absolute paths (Fast DDS reads them when the participant is made).
struct SecurityFiles {
  std::string role;
  std::string identity_ca;           ///< identity_ca.pem
  std::string identity_certificate;  ///< roles/<role>/cert.pem
  std::string private_key;           ///< roles/<role>/key.pem
  std::string permissions_ca;        ///< permissions_ca.pem
  std::string governance;            ///< governance_<none|sign|encrypt>.p7s
  std::string permissions;           ///< roles/<role>/permissions.p7s
};

/// The files of `role` in a make-pki folder `dir` for `protection`; an error names the role
/// and the first file that is missing or unreadable. (make-pki --check also verifies them.)
Result<SecurityFiles> security_files(const std::string& dir, const std::string& role,
                                     Protection protection);

}  // namespace mrac::dds
