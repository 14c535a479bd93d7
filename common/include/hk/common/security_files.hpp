// SPDX-License-Identifier: Apache-2.0
#pragma once
// The files of DDS Security for the `secure` profile (deploy/profiles/secure.xml). The profile
// names the builtin plugins only; which files a participant uses depends on who it is, so they are
// filled in here from a security directory made by deploy/security/make-security.sh:
//   identity_ca, permissions_ca   DIR/ca.pem
//   identity_certificate          DIR/IDENTITY/cert.pem
//   private_key                   DIR/IDENTITY/key.pem
//   governance, permissions       DIR/governance.p7s, DIR/permissions.p7s
// as file:// URIs with absolute paths (Fast DDS accepts nothing else). A property the profile sets
// itself is kept. No DDS here: properties are plain name/value pairs.

#include <map>
#include <string>
#include <vector>

namespace hk::common {

struct SecurityProperty {
  std::string name;
  std::string value;
};

// $HK_SECURITY_DIR, else /etc/homeokinesis-dds/security.
std::string security_dir();

// $HK_IDENTITY; else `own`-`robot` when `dir` holds that identity (make-security.sh --robots makes
// plant-ROBOT and controller-ROBOT, granted that robot only); else `own` (each daemon's kind:
// plant, controller, monitor; hk-param: operator).
std::string security_identity(const std::string& own, const std::string& robot = "",
                              const std::string& dir = security_dir());

// True when `profile_properties` enable DDS Security (they name dds.sec.auth.plugin).
bool enables_security(const std::map<std::string, std::string>& profile_properties);

// The file properties to add to `profile_properties` for `identity`, read from `dir`; none when the
// profile does not enable security. Throws std::runtime_error naming the missing identity, file or
// directory (Fast DDS itself only says that the participant could not be created).
std::vector<SecurityProperty> security_file_properties(
    const std::map<std::string, std::string>& profile_properties, const std::string& dir,
    const std::string& identity);

}  // namespace hk::common
