// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/listen_address.hpp"

#include <string>

#include <catch2/catch.hpp>

using hk::dashboard::host_allowed;
using hk::dashboard::ListenAddress;
using hk::dashboard::origin_allowed;
using hk::dashboard::parse_listen_address;

TEST_CASE("TheDashboardsAddressIsAnIpv4AddressAndAPortNothingElse", "[dashboard]") {
  ListenAddress a;
  CHECK(parse_listen_address("127.0.0.1:8080", &a).empty());
  CHECK(a.host == "127.0.0.1");
  CHECK(a.port == 8080);
  CHECK(parse_listen_address("localhost:0", &a).empty());
  CHECK(a.host == "127.0.0.1");
  CHECK(a.port == 0);
  CHECK(parse_listen_address("0.0.0.0:9000", &a).empty());  // asked for: every interface
  for (const char* bad : {"", "8080", "127.0.0.1", "127.0.0.1:", "127.0.0.1:65536", "127.0.0.1:-1",
                          "127.0.0.1:80a", "127.0.0.1: 80", "example.com:80", "127.0.0.1;id:80",
                          "[::1]:80", "127.0.0.256:80", "127.0.0.1:0080000"}) {
    ListenAddress untouched;
    INFO(bad);
    CHECK_FALSE(parse_listen_address(bad, &untouched).empty());
    CHECK(untouched.port == 8080);
  }
  CHECK_FALSE(parse_listen_address(std::string(100, '1') + ":80", &a).empty());
}

TEST_CASE("OnlyTheServersOwnNamesMayBeItsHostAndItsPagesOrigin", "[dashboard]") {
  ListenAddress loopback{"127.0.0.1", 8080};
  CHECK(host_allowed("127.0.0.1:8080", loopback));
  CHECK(host_allowed("localhost:8080", loopback));
  CHECK_FALSE(host_allowed("attacker.example:8080", loopback));  // DNS rebinding
  CHECK_FALSE(host_allowed("127.0.0.1:8081", loopback));
  CHECK_FALSE(host_allowed("", loopback));
  CHECK(origin_allowed("", loopback));  // a client that is not a browser
  CHECK(origin_allowed("http://localhost:8080", loopback));
  CHECK_FALSE(origin_allowed("http://attacker.example", loopback));
  CHECK_FALSE(origin_allowed("https://127.0.0.1:8080", loopback));
  CHECK_FALSE(origin_allowed("null", loopback));
  ListenAddress lan{"192.168.1.5", 9000};
  CHECK(host_allowed("192.168.1.5:9000", lan));
  CHECK_FALSE(host_allowed("localhost:9000", lan));
}

TEST_CASE("AnAllowedOriginIsASchemeAHostAndAPortNothingElse", "[dashboard][foxglove]") {
  using hk::dashboard::origin_problem;
  for (const char* good :
       {"https://app.foxglove.dev", "http://localhost:8080", "http://10.0.0.2", "file://"}) {
    INFO(good);
    CHECK(origin_problem(good).empty());
  }
  for (const char* bad :
       {"", "app.foxglove.dev", "https://", "https://App.Foxglove.dev", "https://a.dev/path",
        "https://a.dev:", "https://a.dev:99999", "https://a.dev:80x", "https://a b", "https://-a",
        "https://a.dev?x", "ftp://a.dev", "file:///etc", "null", "https://a.dev\"<x>"}) {
    INFO(bad);
    CHECK_FALSE(origin_problem(bad).empty());
  }
  CHECK_FALSE(origin_problem("https://" + std::string(100, 'a')).empty());
}

TEST_CASE("AStreamOpensWithItsTokenOnlyWhenOneIsSet", "[dashboard]") {
  using hk::dashboard::resource_has_token;
  CHECK(resource_has_token("/live", ""));
  CHECK(resource_has_token("/live?token=abc", ""));
  CHECK(resource_has_token("/live?token=abc", "abc"));
  CHECK(resource_has_token("/?x=1&token=abc", "abc"));
  for (const char* bad :
       {"/live", "/live?", "/live?token=", "/live?token=ab", "/live?token=abcd", "/live?token=ABC",
        "/live?tokens=abc", "/live?x=token=abc", "/live?token=abc%00", "/live#token=abc"}) {
    INFO(bad);
    CHECK_FALSE(resource_has_token(bad, "abc"));
  }
}
