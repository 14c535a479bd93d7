// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include "hk/common/security_files.hpp"

namespace {

using Properties = std::map<std::string, std::string>;

const Properties kSecureProfile = {{"dds.sec.auth.plugin", "builtin.PKI-DH"},
                                   {"dds.sec.access.plugin", "builtin.Access-Permissions"},
                                   {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};

void touch(const std::string& path) { std::ofstream(path) << "x\n"; }

// A security directory as make-security.sh lays it out, with the identity "plant".
std::string make_security_dir() {
  char pattern[] = "/tmp/hk-security-XXXXXX";
  const char* dir = ::mkdtemp(pattern);
  REQUIRE(dir != nullptr);
  const std::string root = dir;
  REQUIRE(::mkdir((root + "/plant").c_str(), 0755) == 0);
  for (const char* f :
       {"/ca.pem", "/governance.p7s", "/permissions.p7s", "/plant/cert.pem", "/plant/key.pem"}) {
    touch(root + f);
  }
  return root;
}

// Removes what make_security_dir() made (whatever of it is still there).
struct RemovedAtEnd {
  std::string root;
  ~RemovedAtEnd() {
    for (const char* f :
         {"/ca.pem", "/governance.p7s", "/permissions.p7s", "/plant/cert.pem", "/plant/key.pem"}) {
      ::unlink((root + f).c_str());
    }
    ::rmdir((root + "/plant").c_str());
    ::rmdir(root.c_str());
  }
};

std::map<std::string, std::string> as_map(const std::vector<hk::common::SecurityProperty>& v) {
  std::map<std::string, std::string> m;
  for (const auto& p : v) m[p.name] = p.value;
  return m;
}

}  // namespace

TEST_CASE("a profile without DDS Security gets no security files", "[security]") {
  CHECK_FALSE(hk::common::enables_security({}));
  CHECK(hk::common::security_file_properties({{"other", "x"}}, "/nonexistent", "").empty());
}

TEST_CASE("the secure profile gets the six files of its identity as absolute file:// URIs",
          "[security]") {
  const std::string root = make_security_dir();
  const RemovedAtEnd cleanup{root};
  REQUIRE(hk::common::enables_security(kSecureProfile));
  const auto added = as_map(hk::common::security_file_properties(kSecureProfile, root, "plant"));
  REQUIRE(added.size() == 6);
  const std::string pki = "dds.sec.auth.builtin.PKI-DH.";
  const std::string acl = "dds.sec.access.builtin.Access-Permissions.";
  CHECK(added.at(pki + "identity_ca") == "file://" + root + "/ca.pem");
  CHECK(added.at(pki + "identity_certificate") == "file://" + root + "/plant/cert.pem");
  CHECK(added.at(pki + "private_key") == "file://" + root + "/plant/key.pem");
  CHECK(added.at(acl + "permissions_ca") == "file://" + root + "/ca.pem");
  CHECK(added.at(acl + "governance") == "file://" + root + "/governance.p7s");
  CHECK(added.at(acl + "permissions") == "file://" + root + "/permissions.p7s");

  SECTION("a relative directory becomes absolute") {
    char cwd[4096];
    REQUIRE(::getcwd(cwd, sizeof cwd) != nullptr);
    REQUIRE(::chdir(root.c_str()) == 0);
    const auto rel = as_map(hk::common::security_file_properties(kSecureProfile, ".", "plant"));
    REQUIRE(::chdir(cwd) == 0);
    CHECK(rel.at(pki + "private_key") == "file://" + root + "/plant/key.pem");
  }
  SECTION("a file the profile names itself is kept") {
    Properties given = kSecureProfile;
    given[acl + "governance"] = "file:///etc/elsewhere/governance.p7s";
    const auto kept = as_map(hk::common::security_file_properties(given, root, "plant"));
    CHECK(kept.size() == 5);
    CHECK(kept.count(acl + "governance") == 0);
  }
}

TEST_CASE("missing security files are named in the error", "[security]") {
  const std::string root = make_security_dir();
  const RemovedAtEnd cleanup{root};
  CHECK_THROWS_WITH(hk::common::security_file_properties(kSecureProfile, root, "controller"),
                    Catch::Contains(root + "/controller/cert.pem"));
  CHECK_THROWS_WITH(hk::common::security_file_properties(kSecureProfile, root + "/nope", "plant"),
                    Catch::Contains("does not exist"));
  CHECK_THROWS_WITH(hk::common::security_file_properties(kSecureProfile, root, ""),
                    Catch::Contains("HK_IDENTITY"));
  CHECK_THROWS_WITH(hk::common::security_file_properties(kSecureProfile, root, "../plant"),
                    Catch::Contains("not a plain name"));
  REQUIRE(::unlink((root + "/permissions.p7s").c_str()) == 0);
  CHECK_THROWS_WITH(hk::common::security_file_properties(kSecureProfile, root, "plant"),
                    Catch::Contains("permissions.p7s"));
}

TEST_CASE("HK_IDENTITY and HK_SECURITY_DIR override the defaults", "[security]") {
  ::unsetenv("HK_IDENTITY");
  ::unsetenv("HK_SECURITY_DIR");
  CHECK(hk::common::security_identity("monitor") == "monitor");
  CHECK(hk::common::security_dir() == "/etc/homeokinesis-dds/security");
  ::setenv("HK_IDENTITY", "operator", 1);
  ::setenv("HK_SECURITY_DIR", "/srv/keys", 1);
  CHECK(hk::common::security_identity("monitor") == "operator");
  CHECK(hk::common::security_identity("plant", "a") == "operator");
  CHECK(hk::common::security_dir() == "/srv/keys");
  ::unsetenv("HK_IDENTITY");
  ::unsetenv("HK_SECURITY_DIR");
}

TEST_CASE("a robot's own identity is used when the directory has one", "[security]") {
  ::unsetenv("HK_IDENTITY");
  const std::string root = make_security_dir();
  RemovedAtEnd cleanup{root};
  CHECK(hk::common::security_identity("plant", "a", root) == "plant");  // no plant-a: the kind
  REQUIRE(::mkdir((root + "/plant-a").c_str(), 0755) == 0);
  touch(root + "/plant-a/cert.pem");
  CHECK(hk::common::security_identity("plant", "a", root) == "plant-a");
  CHECK(hk::common::security_identity("plant", "b", root) == "plant");
  CHECK(hk::common::security_identity("controller", "a", root) == "controller");
  CHECK(hk::common::security_identity("plant", "", root) == "plant");
  ::unlink((root + "/plant-a/cert.pem").c_str());
  ::rmdir((root + "/plant-a").c_str());
}
