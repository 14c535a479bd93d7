// SPDX-License-Identifier: Apache-2.0
#include "hk/common/security_files.hpp"

#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace hk::common {
namespace {

constexpr const char* kAuthPlugin = "dds.sec.auth.plugin";
constexpr const char* kPkiDh = "dds.sec.auth.builtin.PKI-DH.";
constexpr const char* kPermissions = "dds.sec.access.builtin.Access-Permissions.";

std::string env_or(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? value : fallback;
}

bool is_readable_file(const std::string& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error) && ::access(path.c_str(), R_OK) == 0;
}

}  // namespace

std::string security_dir() { return env_or("HK_SECURITY_DIR", "/etc/homeokinesis-dds/security"); }

std::string security_identity(const std::string& own, const std::string& robot,
                              const std::string& dir) {
  if (const char* value = std::getenv("HK_IDENTITY"); value != nullptr && *value != '\0') {
    return value;
  }
  if (!robot.empty() && robot.find('/') == std::string::npos &&
      is_readable_file(dir + "/" + own + "-" + robot + "/cert.pem")) {
    return own + "-" + robot;
  }
  return own;
}

bool enables_security(const std::map<std::string, std::string>& profile_properties) {
  return profile_properties.count(kAuthPlugin) != 0;
}

std::vector<SecurityProperty> security_file_properties(
    const std::map<std::string, std::string>& profile_properties, const std::string& dir,
    const std::string& identity) {
  std::vector<SecurityProperty> added;
  if (!enables_security(profile_properties)) return added;
  if (identity.empty()) {
    throw std::runtime_error(
        "the profile enables DDS Security but this participant has no identity: set HK_IDENTITY "
        "(plant, controller, monitor or operator)");
  }
  if (identity.find('/') != std::string::npos || identity == "." || identity == "..") {
    throw std::runtime_error("security identity '" + identity + "' is not a plain name");
  }
  char absolute[PATH_MAX];
  if (::realpath(dir.c_str(), absolute) == nullptr) {
    throw std::runtime_error("the profile enables DDS Security but the security directory " + dir +
                             " does not exist (make it with deploy/security/make-security.sh "
                             "--out DIR and set HK_SECURITY_DIR=DIR)");
  }
  const std::string root = absolute;
  const struct {
    std::string name;
    std::string file;
  } wanted[] = {
      {std::string(kPkiDh) + "identity_ca", root + "/ca.pem"},
      {std::string(kPkiDh) + "identity_certificate", root + "/" + identity + "/cert.pem"},
      {std::string(kPkiDh) + "private_key", root + "/" + identity + "/key.pem"},
      {std::string(kPermissions) + "permissions_ca", root + "/ca.pem"},
      {std::string(kPermissions) + "governance", root + "/governance.p7s"},
      {std::string(kPermissions) + "permissions", root + "/permissions.p7s"},
  };
  for (const auto& w : wanted) {
    if (profile_properties.count(w.name) != 0) continue;
    if (!is_readable_file(w.file)) {
      throw std::runtime_error("DDS Security: no file " + w.file + " for identity '" + identity +
                               "' (" + w.name + "); deploy/security/make-security.sh makes it");
    }
    added.push_back({w.name, "file://" + w.file});
  }
  return added;
}

}  // namespace hk::common
