// SPDX-License-Identifier: Apache-2.0
#pragma once
// The dashboard's server: one port for the page (HTTP GET of a fixed set of files, read once at
// start-up: index.html, dashboard.js, dashboard.css and uPlot's script and style; no request
// path ever reaches the file system), for its live stream (WebSocket at /live: every frame
// given to publish() goes to every page), and for Foxglove clients (a WebSocket at / asking for
// the subprotocol foxglove.websocket.v1 or its new name foxglove.sdk.v1, foxglove_protocol.hpp: the
// channels given to advertise(), and each message given to publish_message() to the clients
// subscribed to it). Built on websocketpp (Debian's libwebsocketpp-dev) over standalone Asio, on a
// thread of its own: publish() only hands a frame over, so neither the server nor a browser can
// slow the caller. A page is greeted with {"type": "hello", "control": true|false, "terrain": ...}
// (the basin its robots are in, for the path's contours, or null). Bounds, each counted and
// logged (rate-limited) when reached:
//   - frames and messages handed over but not yet sent: max_pending_frames, and
//     max_pending_bytes of them (then publish() and publish_message() drop);
//   - per client, bytes queued for its socket: client_backlog_bytes. A client above it (a slow or
//     stalled browser) misses frames, and the next frame it gets is preceded by
//     {"type": "client", "dropped": N}, its total so far, which the page shows (a Foxglove
//     client gets a status warning instead);
//   - clients: max_clients, counting handshakes under way (further handshakes get 503); a client
//     that stays above its backlog for stall_close_s is closed (it holds a slot otherwise),
//     checked once a second; it gets no pongs meanwhile;
//   - connections of any kind at once (open TCP connections, handshakes, page requests):
//     max_connections (a further one is closed at once); a handshake has 5 s to finish;
//   - pings from a client: ping_burst at once, then ping_rate a second (each answered with a
//     pong in the client's send queue); a client over it is closed;
//   - messages from a client: max_message_bytes (a longer one closes its connection). They are
//     commands (parameter requests) only when accept_commands is set, and then at most
//     max_pending_commands wait for take_commands(); otherwise each one is counted and ignored;
//   - Host and Origin: only the listen address's own names (listen_address.hpp), and for a
//     Foxglove client also the origins in allowed_origins, else 403;
//   - Foxglove: max_channels advertised; per client max_subscriptions, and requests of at most
//     max_message_bytes; a bad request gets a status error (rate-limited with the client's
//     backlog: a client that does not read gets none) and is counted.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hk/dashboard/foxglove_protocol.hpp"
#include "hk/dashboard/listen_address.hpp"

namespace hk::dashboard {

struct DashboardServerConfig {
  ListenAddress listen;  // port 0: any free port (see port())
  std::string web_root;  // index.html, dashboard.js, dashboard.css, node_modules/uplot
  std::size_t max_clients = 8;
  std::size_t client_backlog_bytes = 1u << 20;
  std::size_t max_pending_frames = 256;
  std::size_t max_pending_bytes = 16u << 20;
  std::size_t max_message_bytes = 16384;
  std::size_t max_connections = 64;
  double stall_close_s = 10.0;
  double ping_burst = 16, ping_rate = 4;
  bool accept_commands = false;  // the page's parameter control: a write path, off by default
  std::size_t max_pending_commands = 16;
  std::size_t max_commands_per_client = 4;  // of the max_pending_commands
  // Not empty: a stream (the page's or a Foxglove client's) opens only with ?token=TOKEN in its
  // URL (else 401); the page's files stay open, they hold nothing of the robots.
  std::string token;
  double basin_curvature = 0;  // > 0: the robots are in the basin z = k r^2 (terrain.hpp)
  double basin_rim_m = 5;
  bool foxglove = true;  // the Foxglove protocol (read-only) on the same port
  std::size_t max_channels = 1024;
  std::size_t max_subscriptions = 256;
  // Origins (origin_problem) a Foxglove client may come from, beyond the page's own.
  std::vector<std::string> allowed_origins;
};

struct DashboardCounters {
  std::uint64_t clients_now = 0, clients_served = 0, clients_refused = 0;
  std::uint64_t connections_refused = 0, clients_closed_stalled = 0, clients_closed_pinging = 0;
  std::uint64_t frames_published = 0, frames_not_handed_over = 0;
  std::uint64_t frames_sent = 0, frames_dropped_for_clients = 0;
  std::uint64_t pages_served = 0, bad_requests = 0, client_messages = 0;
  std::uint64_t commands_taken = 0, commands_dropped = 0;
  std::uint64_t foxglove_clients_served = 0, foxglove_messages_sent = 0;
  std::uint64_t foxglove_messages_dropped = 0, foxglove_requests_refused = 0;
  std::uint64_t channels_advertised = 0, channels_refused = 0;
  std::uint64_t foxglove_statuses_not_sent = 0;  // a client's backlog was full
  std::uint64_t streams_without_token = 0;
};

class DashboardServer {
 public:
  // Reads the page's files and listens. Throws std::runtime_error when a file is missing
  // (naming it) or the address cannot be bound.
  explicit DashboardServer(const DashboardServerConfig& config);
  ~DashboardServer();  // closes every connection and joins the thread
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  int port() const;                  // the bound port
  std::string url() const;           // http://HOST:PORT
  std::string foxglove_url() const;  // ws://HOST:PORT
  // Any thread. Hands one frame (a JSON text) to the server's thread; false when dropped.
  bool publish(std::string frame);
  DashboardCounters counters() const;
  // A client's command: its message text (unparsed) and who sent it (for reply()).
  struct Command {
    std::uint64_t client = 0;
    std::string text;
  };
  // Any thread. The clients' commands since the last call, oldest first; empty unless
  // accept_commands.
  std::vector<Command> take_commands();
  // Any thread. A text for the client that sent a command (such as why it was refused); dropped
  // when that client is gone or above its backlog.
  void reply(std::uint64_t client, std::string text);

  // Any thread. Advertises a channel to every Foxglove client, now and later (channel.id is
  // ignored): its id (1, 2, ...), or 0 when max_channels are advertised already.
  std::uint32_t advertise(FoxgloveChannel channel);
  // Any thread, cheap (an atomic load): whether a Foxglove client subscribes to channel `id`.
  bool subscribed(std::uint32_t id) const;
  // Any thread. Hands one message of channel `id` over for its subscribers; false when dropped.
  bool publish_message(std::uint32_t id, std::uint64_t receive_time_ns, std::string payload);

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace hk::dashboard
