// SPDX-License-Identifier: Apache-2.0
#pragma once
// The address the dashboard listens on, from a flag: "HOST:PORT", HOST an IPv4 address in dotted
// decimal (or "localhost", meaning 127.0.0.1), PORT 0 to 65535 (0: any free port, logged). The
// default binds to loopback only; another address is taken only when asked for.

#include <string>

namespace hk::dashboard {

struct ListenAddress {
  std::string host = "127.0.0.1";
  int port = 8080;
};

// Empty when `text` is a valid address (then *out holds it), else what is wrong with it.
std::string parse_listen_address(const std::string& text, ListenAddress* out);

// The names a browser may use for this server (its Host header): "HOST:PORT" of the listen
// address, and "localhost:PORT" / "127.0.0.1:PORT" when it listens on loopback. Requests with
// any other Host are refused: a hostile site rebinding its own name to 127.0.0.1 (DNS
// rebinding) reaches the server with its name in Host.
bool host_allowed(const std::string& host_header, const ListenAddress& listen);

// Whether a page from `origin` (the Origin header; empty for clients that send none, such as
// command-line tools) may open the live stream: only the dashboard's own page may, so that
// another site open in the same browser cannot read the stream (or write, where control is on).
bool origin_allowed(const std::string& origin, const ListenAddress& listen);

// Whether a request's resource ("/live?token=T", "/?token=T") carries `token` as its token
// parameter (compared in constant time); true for any resource when `token` is empty.
bool resource_has_token(const std::string& resource, const std::string& token);

// Empty when `text` is an origin another page may be allowed from (hk-monitor --http-origin,
// such as https://app.foxglove.dev): "http://" or "https://", a host name of lower-case letters,
// digits, dots and dashes, an optional ":PORT", nothing after; or "file://", the Origin of a
// desktop app's page (Electron: Foxglove's and Lichtblick's desktop apps); else what is wrong.
std::string origin_problem(const std::string& text);

}  // namespace hk::dashboard
