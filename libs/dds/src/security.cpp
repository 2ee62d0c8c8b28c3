#include "mrac/dds/security.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace mrac::dds {

Result<Protection> parse_protection(std::string_view text) {
  std::string upper(text);
  std::transform(upper.begin(), upper.end(), upper.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  if (upper == "NONE") {
    return Protection::kNone;
  }
  if (upper == "SIGN") {
    return Protection::kSign;
  }
  if (upper == "ENCRYPT") {
    return Protection::kEncrypt;
  }
  return fail("'" + std::string(text) + "' is not one of NONE, SIGN, ENCRYPT");
}

const char* protection_name(Protection protection) {
  switch (protection) {
    case Protection::kNone:
      return "NONE";
    case Protection::kSign:
      return "SIGN";
    case Protection::kEncrypt:
      return "ENCRYPT";
  }
  return "?";
}

Result<SecurityFiles> security_files(const std::string& dir, const std::string& role,
                                     Protection protection) {
  namespace fs = std::filesystem;
  if (role.empty()) {
    return fail("DDS Security: no role given for the files in '" + dir + "'");
  }
  std::error_code ec;
  const fs::path base = fs::absolute(dir, ec).lexically_normal();
  std::string governance = "governance_" + std::string(protection_name(protection)) + ".p7s";
  std::transform(governance.begin(), governance.end(), governance.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const fs::path role_dir = base / "roles" / role;
  SecurityFiles files{role,
                      (base / "identity_ca.pem").string(),
                      (role_dir / "cert.pem").string(),
                      (role_dir / "key.pem").string(),
                      (base / "permissions_ca.pem").string(),
                      (base / governance).string(),
                      (role_dir / "permissions.p7s").string()};
  for (const std::string* path :
       {&files.identity_ca, &files.identity_certificate, &files.private_key, &files.permissions_ca,
        &files.governance, &files.permissions}) {
    if (access(path->c_str(), R_OK) != 0) {
      return fail("DDS Security role '" + role + "': " + *path +
                  " is missing or unreadable (make it with deploy/security/make-pki " + dir + ")");
    }
  }
  return files;
}

}  // namespace mrac::dds
