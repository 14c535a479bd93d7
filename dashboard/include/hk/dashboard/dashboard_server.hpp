// SPDX-License-Identifier: Apache-2.0
#pragma once
// The dashboard's server: one port for the page (HTTP GET of a fixed set of files, read once at
// start-up: index.html, dashboard.js, dashboard.css and uPlot's script and style; no request
// path ever reaches the file system) and for its live stream (WebSocket at /live: every frame
// given to publish() goes to every client).
// Built on websocketpp (Debian's libwebsocketpp-dev) over standalone Asio, on a thread of its
// own: publish() only hands a frame over, so neither the server nor a browser can slow the
// caller. A client is greeted with {"type": "hello", "control": true|false}.
// Bounds, each counted and logged (rate-limited) when reached:
//   - frames handed over but not yet sent: max_pending_frames (then publish() drops);
//   - per client, bytes queued for its socket: client_backlog_bytes. A client above it (a slow or
//     stalled browser) misses frames, and the next frame it gets is preceded by
//     {"type": "client", "dropped": N}, its total so far, which the page shows;
//   - clients: max_clients, counting handshakes under way (further handshakes get 503); a client
//     that stays above its backlog for stall_close_s is closed (it holds a slot otherwise);
//   - connections of any kind at once (open TCP connections, handshakes, page requests):
//     max_connections (a further one is closed at once); a handshake has 5 s to finish;
//   - pings from a client: ping_burst at once, then ping_rate a second (each answered with a
//     pong in the client's send queue); a client over it is closed;
//   - messages from a client: max_message_bytes (a longer one closes its connection). They are
//     commands (parameter requests) only when accept_commands is set, and then at most
//     max_pending_commands wait for take_commands(); otherwise each one is counted and ignored;
//   - Host and Origin: only the listen address's own names (listen_address.hpp), else 403.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hk/dashboard/listen_address.hpp"

namespace hk::dashboard {

struct DashboardServerConfig {
  ListenAddress listen;  // port 0: any free port (see port())
  std::string web_root;  // index.html, dashboard.js, dashboard.css, node_modules/uplot
  std::size_t max_clients = 8;
  std::size_t client_backlog_bytes = 1u << 20;
  std::size_t max_pending_frames = 64;
  std::size_t max_message_bytes = 4096;
  std::size_t max_connections = 64;
  double stall_close_s = 10.0;
  double ping_burst = 16, ping_rate = 4;
  bool accept_commands = false;  // the page's parameter control: a write path, off by default
  std::size_t max_pending_commands = 16;
};

struct DashboardCounters {
  std::uint64_t clients_now = 0, clients_served = 0, clients_refused = 0;
  std::uint64_t connections_refused = 0, clients_closed_stalled = 0, clients_closed_pinging = 0;
  std::uint64_t frames_published = 0, frames_not_handed_over = 0;
  std::uint64_t frames_sent = 0, frames_dropped_for_clients = 0;
  std::uint64_t pages_served = 0, bad_requests = 0, client_messages = 0;
  std::uint64_t commands_taken = 0, commands_dropped = 0;
};

class DashboardServer {
 public:
  // Reads the page's files and listens. Throws std::runtime_error when a file is missing
  // (naming it) or the address cannot be bound.
  explicit DashboardServer(const DashboardServerConfig& config);
  ~DashboardServer();  // closes every connection and joins the thread
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  int port() const;         // the bound port
  std::string url() const;  // http://HOST:PORT
  // Any thread. Hands one frame (a JSON text) to the server's thread; false when dropped.
  bool publish(std::string frame);
  DashboardCounters counters() const;
  // Any thread. The clients' commands (message texts, unparsed) since the last call, oldest
  // first; empty unless accept_commands.
  std::vector<std::string> take_commands();

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace hk::dashboard
