// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/listen_address.hpp"

#include <arpa/inet.h>

#include <cctype>

namespace hk::dashboard {

std::string parse_listen_address(const std::string& text, ListenAddress* out) {
  if (text.size() > 64) return "an address of at most 64 characters is expected";
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos) return "expected HOST:PORT, e.g. 127.0.0.1:8080";
  std::string host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  if (port.empty() || port.size() > 5) return "the port must be a number from 0 to 65535";
  for (char c : port) {
    if (!std::isdigit(static_cast<unsigned char>(c))) {
      return "the port must be a number from 0 to 65535";
    }
  }
  const int number = std::stoi(port);
  if (number > 65535) return "the port must be a number from 0 to 65535";
  if (host == "localhost") host = "127.0.0.1";
  in_addr parsed{};
  if (::inet_pton(AF_INET, host.c_str(), &parsed) != 1) {
    return "the host must be an IPv4 address such as 127.0.0.1";
  }
  out->host = host;
  out->port = number;
  return "";
}

bool host_allowed(const std::string& host_header, const ListenAddress& listen) {
  const std::string port = ":" + std::to_string(listen.port);
  if (host_header == listen.host + port) return true;
  const bool loopback = listen.host.rfind("127.", 0) == 0;
  return loopback && (host_header == "localhost" + port || host_header == "127.0.0.1" + port);
}

bool origin_allowed(const std::string& origin, const ListenAddress& listen) {
  if (origin.empty()) return true;
  const std::string prefix = "http://";
  return origin.rfind(prefix, 0) == 0 && host_allowed(origin.substr(prefix.size()), listen);
}

bool resource_has_token(const std::string& resource, const std::string& token) {
  if (token.empty()) return true;
  const std::size_t query = resource.find('?');
  if (query == std::string::npos) return false;
  std::size_t at = query + 1;
  while (at <= resource.size()) {
    std::size_t end = resource.find('&', at);
    if (end == std::string::npos) end = resource.size();
    const std::string pair = resource.substr(at, end - at);
    if (pair.rfind("token=", 0) == 0) {
      const std::string given = pair.substr(6);
      unsigned char differ = given.size() == token.size() ? 0 : 1;
      for (std::size_t i = 0; i < token.size(); ++i) {
        differ |= static_cast<unsigned char>(token[i] ^ (i < given.size() ? given[i] : 0));
      }
      return differ == 0;
    }
    at = end + 1;
  }
  return false;
}

std::string origin_problem(const std::string& text) {
  const std::string expected =
      "expected http(s)://HOST[:PORT] in lower case, e.g. https://app.foxglove.dev, or file://";
  if (text.size() > 100) return "an origin of at most 100 characters is expected";
  if (text == "file://") return "";  // a desktop app's page (Electron)
  std::size_t at = 0;
  if (text.rfind("https://", 0) == 0) {
    at = 8;
  } else if (text.rfind("http://", 0) == 0) {
    at = 7;
  } else {
    return expected;
  }
  const std::size_t colon = text.find(':', at);
  const std::string host = text.substr(at, colon == std::string::npos ? colon : colon - at);
  if (host.empty() || host.front() == '.' || host.front() == '-') return expected;
  for (char c : host) {  // lower case: browsers send the host so, and it is compared exactly
    if (!(std::islower(static_cast<unsigned char>(c)) ||
          std::isdigit(static_cast<unsigned char>(c))) &&
        c != '.' && c != '-') {
      return expected;
    }
  }
  if (colon != std::string::npos) {
    const std::string port = text.substr(colon + 1);
    if (port.empty() || port.size() > 5) return expected;
    for (char c : port) {
      if (!std::isdigit(static_cast<unsigned char>(c))) return expected;
    }
    if (std::stoi(port) > 65535) return expected;
  }
  return "";
}

}  // namespace hk::dashboard
