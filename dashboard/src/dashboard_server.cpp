// SPDX-License-Identifier: Apache-2.0
#define ASIO_STANDALONE
#include "hk/dashboard/dashboard_server.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include <nlohmann/json.hpp>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "hk/common/library_log.hpp"
#include "hk/common/rate_limited_log.hpp"
#include "hk/common/robot_name.hpp"

namespace hk::dashboard {
namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using websocketpp::connection_hdl;
namespace status = websocketpp::http::status_code;

std::int64_t now_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void info_sink(void*, const char* line) {
  hk::common::library_log(hk::common::LogLevel::kInfo, "%s", line);
}

struct PageFile {
  std::string content_type;
  std::string body;
};

std::string read_whole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error("dashboard: cannot read " + path +
                             " (the page's files; uPlot comes with deploy/install-deps.sh)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// URL path -> file, read once. Nothing else is served.
std::map<std::string, PageFile> load_page(const std::string& root) {
  const std::string html = "text/html; charset=utf-8", js = "text/javascript; charset=utf-8",
                    css = "text/css; charset=utf-8";
  const std::string uplot = root + "/node_modules/uplot/dist/";
  std::map<std::string, PageFile> files;
  files["/"] = {html, read_whole(root + "/index.html")};
  files["/index.html"] = files["/"];
  files["/dashboard.js"] = {js, read_whole(root + "/dashboard.js")};
  files["/dashboard.css"] = {css, read_whole(root + "/dashboard.css")};
  files["/uPlot.iife.min.js"] = {js, read_whole(uplot + "uPlot.iife.min.js")};
  files["/uPlot.min.css"] = {css, read_whole(uplot + "uPlot.min.css")};
  return files;
}

// {"type": "hello", "control": BOOL, "terrain": {"basin_curvature", "rim_radius_m"} or null}.
std::string hello_json(const DashboardServerConfig& c) {
  nlohmann::json hello = {{"type", "hello"}, {"control", c.accept_commands}, {"terrain", nullptr}};
  if (c.basin_curvature > 0) {
    hello["terrain"] = {{"basin_curvature", c.basin_curvature}, {"rim_radius_m", c.basin_rim_m}};
  }
  return hello.dump();
}

}  // namespace

class DashboardServer::Impl {
 public:
  explicit Impl(const DashboardServerConfig& config)
      : config_(config), files_(load_page(config.web_root)) {
    server_.clear_access_channels(websocketpp::log::alevel::all);
    server_.clear_error_channels(websocketpp::log::elevel::all);
    server_.init_asio();
    server_.set_reuse_addr(true);
    server_.set_max_message_size(config_.max_message_bytes);
    server_.set_max_http_body_size(config_.max_message_bytes);
    server_.set_open_handshake_timeout(5000);
    server_.set_close_handshake_timeout(1000);
    server_.set_http_handler([this](connection_hdl h) { serve_page(h); });
    server_.set_validate_handler([this](connection_hdl h) { return admit(h); });
    server_.set_open_handler([this](connection_hdl h) { opened(h); });
    server_.set_close_handler([this](connection_hdl h) { closed(h); });
    server_.set_fail_handler([this](connection_hdl h) { closed(h); });
    server_.set_tcp_pre_init_handler([this](connection_hdl h) { connection_accepted(h); });
    server_.set_ping_handler([this](connection_hdl h, std::string) { return ping(h); });
    server_.set_message_handler(
        [this](connection_hdl h, Server::message_ptr message) { received(h, message); });
    asio::error_code ec;
    const asio::ip::tcp::endpoint endpoint(asio::ip::make_address(config_.listen.host, ec),
                                           static_cast<unsigned short>(config_.listen.port));
    if (!ec) server_.listen(endpoint, ec);
    if (ec) {
      throw std::runtime_error("dashboard: cannot listen on " + config_.listen.host + ":" +
                               std::to_string(config_.listen.port) + ": " + ec.message());
    }
    const auto local = server_.get_local_endpoint(ec);
    listen_ = config_.listen;
    if (!ec) listen_.port = local.port();
    server_.start_accept();
    stall_timer_ = std::make_unique<asio::steady_timer>(server_.get_io_service());
    check_stalled();
    thread_ = std::thread([this] { server_.run(); });
  }

  ~Impl() {
    asio::post(server_.get_io_service(), [this] {
      stopping_ = true;
      stall_timer_->cancel();
      asio::error_code ec;
      server_.stop_listening(ec);
      for (auto& [h, client] : clients_) {
        server_.close(h, websocketpp::close::status::going_away, "monitor stopping", ec);
      }
    });
    // Connections that do not answer their close within the handshake timeout are cut.
    stop_timer_ = std::make_unique<asio::steady_timer>(server_.get_io_service());
    stop_timer_->expires_after(std::chrono::milliseconds(1500));
    stop_timer_->async_wait([this](const asio::error_code&) { server_.stop(); });
    thread_.join();
  }

  int port() const { return listen_.port; }
  std::string url() const { return "http://" + listen_.host + ":" + std::to_string(listen_.port); }
  std::string foxglove_url() const {
    return "ws://" + listen_.host + ":" + std::to_string(listen_.port);
  }

  bool publish(std::string frame) {
    ++counters_.frames_published;
    if (!hand_over(frame.size())) {
      ++counters_.frames_not_handed_over;
      return false;
    }
    auto text = std::make_shared<const std::string>(std::move(frame));
    asio::post(server_.get_io_service(), [this, text] {
      handed_over(text->size());
      broadcast(*text);
    });
    return true;
  }

  std::uint32_t advertise(FoxgloveChannel channel) {
    std::uint32_t id = next_channel_.load();
    while (id < config_.max_channels && !next_channel_.compare_exchange_weak(id, id + 1)) {
    }
    ++id;  // the id taken, or max_channels + 1 when there is none left
    if (id > config_.max_channels) {
      ++counters_.channels_refused;
      events_.event(now_ns(), "Foxglove channel not advertised", "%s: %zu channels already",
                    hk::common::log_excerpt(channel.topic).c_str(), config_.max_channels);
      return 0;
    }
    channel.id = id;
    ++counters_.channels_advertised;
    auto shared = std::make_shared<const FoxgloveChannel>(std::move(channel));
    asio::post(server_.get_io_service(), [this, shared] { advertised(*shared); });
    return id;
  }

  bool subscribed(std::uint32_t id) const {
    return id >= 1 && id <= config_.max_channels && subscribers_[id].load() > 0;
  }

  bool publish_message(std::uint32_t id, std::uint64_t receive_time_ns, std::string payload) {
    if (!subscribed(id)) return false;
    if (!hand_over(payload.size())) {
      ++counters_.foxglove_messages_dropped;
      return false;
    }
    auto bytes = std::make_shared<const std::string>(std::move(payload));
    asio::post(server_.get_io_service(), [this, id, receive_time_ns, bytes] {
      handed_over(bytes->size());
      deliver(id, receive_time_ns, *bytes);
    });
    return true;
  }

  std::vector<DashboardServer::Command> take_commands() {
    std::vector<DashboardServer::Command> out;
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    for (auto& waiting : inbox_) {
      taken_.push_back(waiting.handle);
      out.push_back({waiting.client, std::move(waiting.text)});
    }
    inbox_.clear();
    counters_.commands_taken += out.size();
    return out;
  }

  void reply(std::uint64_t client, std::string text) {
    if (!hand_over(text.size())) return;
    auto shared = std::make_shared<const std::string>(std::move(text));
    asio::post(server_.get_io_service(), [this, client, shared] {
      handed_over(shared->size());
      for (auto& [h, c] : clients_) {
        if (c.id != client) continue;
        Server::connection_ptr con = open_connection(h);
        if (con && con->get_buffered_amount() <= config_.client_backlog_bytes) {
          con->send(*shared, websocketpp::frame::opcode::text);
        }
        return;
      }
    });
  }

  DashboardCounters counters() const {
    DashboardCounters c;
    c.clients_now = counters_.clients_now;
    c.clients_served = counters_.clients_served;
    c.clients_refused = counters_.clients_refused;
    c.frames_published = counters_.frames_published;
    c.frames_not_handed_over = counters_.frames_not_handed_over;
    c.frames_sent = counters_.frames_sent;
    c.frames_dropped_for_clients = counters_.frames_dropped_for_clients;
    c.pages_served = counters_.pages_served;
    c.bad_requests = counters_.bad_requests;
    c.client_messages = counters_.client_messages;
    c.connections_refused = counters_.connections_refused;
    c.clients_closed_stalled = counters_.clients_closed_stalled;
    c.clients_closed_pinging = counters_.clients_closed_pinging;
    c.commands_taken = counters_.commands_taken;
    c.commands_dropped = counters_.commands_dropped;
    c.foxglove_clients_served = counters_.foxglove_clients_served;
    c.foxglove_messages_sent = counters_.foxglove_messages_sent;
    c.foxglove_messages_dropped = counters_.foxglove_messages_dropped;
    c.foxglove_requests_refused = counters_.foxglove_requests_refused;
    c.channels_advertised = counters_.channels_advertised;
    c.channels_refused = counters_.channels_refused;
    c.foxglove_statuses_not_sent = counters_.foxglove_statuses_not_sent;
    c.streams_without_token = counters_.streams_without_token;
    return c;
  }

 private:
  struct Client {
    std::uint64_t dropped = 0;
    bool owes_notice = false;
    std::int64_t stalled_since_ns = 0;  // above its backlog since then (0: it is not)
    double ping_tokens = 0;
    std::int64_t ping_refill_ns = 0;
    std::size_t commands_waiting = 0;  // in the inbox, not yet taken
    std::uint64_t id = 0;              // 1, 2, ...: who sent a command
    bool foxglove = false;
    std::map<std::uint32_t, std::uint32_t> subscriptions;  // Foxglove: subscription -> channel
    std::map<std::uint32_t, std::uint32_t> by_channel;     // channel -> subscription
  };

  // A frame or message of `bytes` may wait for the server's thread (the pending bounds).
  bool hand_over(std::size_t bytes) {
    if (pending_.load() >= config_.max_pending_frames ||
        pending_bytes_.load() + bytes > config_.max_pending_bytes) {
      events_.event(now_ns(), "dashboard frames not handed over",
                    "%zu frames of %zu bytes wait for the server's thread already", pending_.load(),
                    pending_bytes_.load());
      return false;
    }
    ++pending_;
    pending_bytes_ += bytes;
    return true;
  }
  void handed_over(std::size_t bytes) {
    --pending_;
    pending_bytes_ -= bytes;
  }

  static void sweep(std::vector<connection_hdl>& handles) {
    handles.erase(std::remove_if(handles.begin(), handles.end(),
                                 [](const connection_hdl& c) { return c.expired(); }),
                  handles.end());
  }

  // Every accepted TCP connection, while its connection object lives (expired handles are swept
  // out on the next accept): at most max_connections; a further one is closed at once.
  void connection_accepted(connection_hdl h) {
    sweep(connections_);
    if (connections_.size() >= config_.max_connections) {
      ++counters_.connections_refused;
      events_.event(now_ns(), "dashboard connection refused", "already %zu connections",
                    connections_.size());
      asio::error_code ec;
      server_.get_con_from_hdl(h)->get_raw_socket().close(ec);
      return;
    }
    connections_.push_back(h);
  }

  // A ping is answered (websocketpp queues a pong) within the client's token bucket only.
  bool ping(connection_hdl h) {
    const auto found = clients_.find(h);
    if (found == clients_.end()) return false;
    Client& c = found->second;
    // A client that does not read gets no pong (each one would wait in its send queue).
    const Server::connection_ptr con = open_connection(h);
    if (!con || con->get_buffered_amount() > config_.client_backlog_bytes) return false;
    const std::int64_t now = now_ns();
    c.ping_tokens = std::min(config_.ping_burst,
                             c.ping_tokens + (now - c.ping_refill_ns) * 1e-9 * config_.ping_rate);
    c.ping_refill_ns = now;
    if (c.ping_tokens < 1) {
      ++counters_.clients_closed_pinging;
      events_.event(now, "dashboard client closed", "pings beyond %g a second", config_.ping_rate);
      asio::error_code ec;
      server_.close(h, websocketpp::close::status::policy_violation, "too many pings", ec);
      return false;
    }
    c.ping_tokens -= 1;
    return true;
  }
  struct Counters {
    std::atomic<std::uint64_t> clients_now{0}, clients_served{0}, clients_refused{0};
    std::atomic<std::uint64_t> frames_published{0}, frames_not_handed_over{0};
    std::atomic<std::uint64_t> frames_sent{0}, frames_dropped_for_clients{0};
    std::atomic<std::uint64_t> pages_served{0}, bad_requests{0}, client_messages{0};
    std::atomic<std::uint64_t> commands_taken{0}, commands_dropped{0};
    std::atomic<std::uint64_t> connections_refused{0}, clients_closed_stalled{0};
    std::atomic<std::uint64_t> clients_closed_pinging{0};
    std::atomic<std::uint64_t> foxglove_clients_served{0}, foxglove_messages_sent{0};
    std::atomic<std::uint64_t> foxglove_messages_dropped{0}, foxglove_requests_refused{0};
    std::atomic<std::uint64_t> channels_advertised{0}, channels_refused{0};
    std::atomic<std::uint64_t> foxglove_statuses_not_sent{0}, streams_without_token{0};
  };

  void refuse(Server::connection_ptr con, websocketpp::http::status_code::value code,
              const char* kind, const std::string& detail) {
    ++counters_.bad_requests;
    con->set_status(code);
    con->set_body("");
    events_.event(now_ns(), kind, "%s from %s", detail.c_str(), con->get_remote_endpoint().c_str());
  }

  void serve_page(connection_hdl h) {
    Server::connection_ptr con = server_.get_con_from_hdl(h);
    const auto& request = con->get_request();
    if (!host_allowed(request.get_header("Host"), listen_)) {
      refuse(con, status::forbidden, "dashboard request for another host", "a page request");
      return;
    }
    std::string path = con->get_resource();
    path = path.substr(0, path.find('?'));
    const auto file = files_.find(path);
    if (request.get_method() != "GET" || file == files_.end()) {
      refuse(con, status::not_found, "dashboard request for no page", "a request");
      return;
    }
    ++counters_.pages_served;
    con->set_status(status::ok);
    con->append_header("Content-Type", file->second.content_type);
    con->append_header("Cache-Control", "no-store");
    con->append_header("X-Content-Type-Options", "nosniff");
    con->append_header("Content-Security-Policy",
                       "default-src 'self'; connect-src 'self'; img-src 'self' data:; "
                       "frame-ancestors 'none'");
    con->set_body(file->second.body);
  }

  bool admit(connection_hdl h) {
    Server::connection_ptr con = server_.get_con_from_hdl(h);
    const auto& asked = con->get_requested_subprotocols();
    std::string subprotocol;
    for (const char* name : {kFoxgloveSubprotocol, kFoxgloveSdkSubprotocol}) {
      if (subprotocol.empty() && std::find(asked.begin(), asked.end(), name) != asked.end()) {
        subprotocol = name;
      }
    }
    const bool foxglove = config_.foxglove && !subprotocol.empty();
    // The origins allowed beyond the page's own are for Foxglove clients (read-only) alone.
    const std::string origin = con->get_origin();
    const auto& extra = config_.allowed_origins;
    if (!host_allowed(con->get_request_header("Host"), listen_) ||
        !(origin_allowed(origin, listen_) ||
          (foxglove && std::find(extra.begin(), extra.end(), origin) != extra.end()))) {
      refuse(con, status::forbidden, "dashboard stream refused",
             "a stream from origin '" + hk::common::log_excerpt(origin) + "'");
      return false;
    }
    const std::string& resource = con->get_resource();
    if (resource.substr(0, resource.find('?')) != (foxglove ? "/" : "/live")) {
      refuse(con, status::not_found, "dashboard stream refused", "a stream of no known path");
      return false;
    }
    if (!resource_has_token(resource, config_.token)) {
      ++counters_.streams_without_token;
      refuse(con, status::unauthorized, "dashboard stream refused", "a stream without the token");
      return false;
    }
    if (foxglove) {
      websocketpp::lib::error_code ec;
      con->select_subprotocol(subprotocol, ec);
      if (ec) {
        refuse(con, status::bad_request, "dashboard stream refused", "a subprotocol not taken");
        return false;
      }
    }
    sweep(handshakes_);
    if (clients_.size() + handshakes_.size() >= config_.max_clients) {
      ++counters_.clients_refused;
      refuse(con, status::service_unavailable, "dashboard client refused",
             "already " + std::to_string(config_.max_clients) + " clients");
      return false;
    }
    handshakes_.push_back(h);  // a client from now: counted until it is open or has failed
    return true;
  }

  void forget_handshake(connection_hdl h) {
    handshakes_.erase(std::remove_if(handshakes_.begin(), handshakes_.end(),
                                     [&h](const connection_hdl& c) {
                                       return !c.owner_before(h) && !h.owner_before(c);
                                     }),
                      handshakes_.end());
  }

  void received(connection_hdl h, const Server::message_ptr& message) {
    ++counters_.client_messages;
    const auto found = clients_.find(h);
    if (found == clients_.end()) return;
    Client& client = found->second;
    if (client.foxglove) {
      foxglove_request(h, client, message);
      return;
    }
    if (!config_.accept_commands) {
      events_.event(now_ns(), "message from a dashboard client",
                    "ignored: parameter control is off (hk-monitor --http-control)");
      return;
    }
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    taken_from_inbox();
    if (inbox_.size() >= config_.max_pending_commands ||
        client.commands_waiting >= config_.max_commands_per_client) {
      ++counters_.commands_dropped;
      events_.event(now_ns(), "dashboard command dropped",
                    "%zu commands wait already (%zu of this client's)", inbox_.size(),
                    client.commands_waiting);
      return;
    }
    ++client.commands_waiting;
    inbox_.push_back({h, client.id, message->get_payload()});
  }

  // Server's thread, under inbox_mutex_: the clients whose commands were taken since.
  void taken_from_inbox() {
    for (const connection_hdl& h : taken_) {
      const auto found = clients_.find(h);
      if (found != clients_.end() && found->second.commands_waiting > 0) {
        --found->second.commands_waiting;
      }
    }
    taken_.clear();
  }

  // A status for a Foxglove client, unless its backlog is full (then it is not sent: a client
  // that sends bad requests without reading gets no growing queue of answers).
  void tell(connection_hdl h, int level, const std::string& message) {
    asio::error_code ec;
    Server::connection_ptr con = server_.get_con_from_hdl(h, ec);
    if (ec || con->get_state() != websocketpp::session::state::open) return;
    if (con->get_buffered_amount() > config_.client_backlog_bytes) {
      ++counters_.foxglove_statuses_not_sent;
      return;
    }
    con->send(foxglove_status(level, message), websocketpp::frame::opcode::text);
  }

  void refuse_request(connection_hdl h, const std::string& problem) {
    ++counters_.foxglove_requests_refused;
    events_.event(now_ns(), "Foxglove request refused", "%s", problem.c_str());
    tell(h, 2, problem);
  }

  void foxglove_request(connection_hdl h, Client& client, const Server::message_ptr& message) {
    if (message->get_opcode() != websocketpp::frame::opcode::text) {
      refuse_request(h, "a binary message: this server takes none (no clientPublish)");
      return;
    }
    FoxgloveRequest request;
    const std::string problem =
        parse_foxglove_request(message->get_payload(), config_.max_subscriptions, &request);
    if (!problem.empty()) {
      refuse_request(h, problem);
      return;
    }
    if (request.op == FoxgloveRequest::Op::kUnsubscribe) {
      for (const std::uint32_t sub : request.unsubscribe) {
        const auto found = client.subscriptions.find(sub);
        if (found == client.subscriptions.end()) {
          refuse_request(h, "unsubscribe of no subscription " + std::to_string(sub));
          continue;
        }
        --subscribers_[found->second];
        client.by_channel.erase(found->second);
        client.subscriptions.erase(found);
      }
      return;
    }
    for (const auto& [sub, channel] : request.subscribe) {
      if (channels_.count(channel) == 0) {
        refuse_request(h, "subscribe to no channel " + std::to_string(channel));
      } else if (client.subscriptions.count(sub) != 0) {
        refuse_request(h, "subscription id " + std::to_string(sub) + " is in use");
      } else if (client.by_channel.count(channel) != 0) {
        refuse_request(h, "channel " + std::to_string(channel) + " is subscribed already");
      } else if (client.subscriptions.size() >= config_.max_subscriptions) {
        refuse_request(h, "at most " + std::to_string(config_.max_subscriptions) +
                              " subscriptions per client");
      } else {
        client.subscriptions[sub] = channel;
        client.by_channel[channel] = sub;
        ++subscribers_[channel];
      }
    }
  }

  void advertised(const FoxgloveChannel& channel) {
    channels_[channel.id] = channel;
    std::vector<FoxgloveChannel> all;
    for (const auto& [id, c] : channels_) all.push_back(c);
    advertise_all_ = foxglove_advertise(all);  // what a new client gets
    const std::string text = foxglove_advertise({channel});
    std::vector<Server::connection_ptr> behind;
    for (auto& [h, client] : clients_) {
      if (!client.foxglove) continue;
      Server::connection_ptr con = open_connection(h);
      if (!con) continue;
      // A client needs every channel to read on: one that is too far behind to take it is
      // closed (it reconnects and gets them all).
      if (con->get_buffered_amount() > config_.client_backlog_bytes) {
        behind.push_back(con);
        continue;
      }
      con->send(text, websocketpp::frame::opcode::text);
    }
    for (auto& con : behind) con->terminate(websocketpp::lib::error_code());
  }

  void opened(connection_hdl h) {
    forget_handshake(h);
    Client fresh;
    fresh.ping_tokens = config_.ping_burst;
    fresh.ping_refill_ns = now_ns();
    fresh.id = ++next_client_id_;
    Server::connection_ptr con = server_.get_con_from_hdl(h);
    const std::string& subprotocol = con->get_subprotocol();
    fresh.foxglove = subprotocol == kFoxgloveSubprotocol || subprotocol == kFoxgloveSdkSubprotocol;
    clients_[h] = fresh;
    asio::error_code ec;
    if (fresh.foxglove) {
      server_.send(h, foxglove_server_info("hk-monitor", session_),
                   websocketpp::frame::opcode::text, ec);
      server_.send(h, advertise_all_, websocketpp::frame::opcode::text, ec);
      ++counters_.foxglove_clients_served;
    } else {
      server_.send(h, hello_, websocketpp::frame::opcode::text, ec);
    }
    ++counters_.clients_served;
    counters_.clients_now = clients_.size();
    events_.event(now_ns(), fresh.foxglove ? "Foxglove client" : "dashboard client",
                  "opened from %s (%zu clients now)", con->get_remote_endpoint().c_str(),
                  clients_.size());
  }

  void closed(connection_hdl h) {
    forget_handshake(h);
    const auto found = clients_.find(h);
    if (found == clients_.end()) return;
    events_.event(now_ns(), found->second.foxglove ? "Foxglove client" : "dashboard client",
                  "closed, %llu frames dropped for it",
                  static_cast<unsigned long long>(found->second.dropped));
    for (const auto& [channel, sub] : found->second.by_channel) --subscribers_[channel];
    clients_.erase(found);
    counters_.clients_now = clients_.size();
  }

  // Whether `client` can take another frame now: false (the frame dropped for it, counted) while
  // its socket holds more than client_backlog_bytes; one stalled that long is put in `stalled`.
  bool writable(Client& client, const Server::connection_ptr& con,
                std::vector<Server::connection_ptr>* stalled) {
    if (con->get_buffered_amount() <= config_.client_backlog_bytes) {
      client.stalled_since_ns = 0;
      return true;
    }
    const std::int64_t now = now_ns();
    if (stalled_too_long(client, con, now)) {
      stalled->push_back(con);
      return false;
    }
    ++client.dropped;
    client.owes_notice = true;
    events_.event(now, "dashboard frames dropped for a slow client",
                  "%s has %zu bytes unsent (%llu frames dropped for it)",
                  con->get_remote_endpoint().c_str(), con->get_buffered_amount(),
                  static_cast<unsigned long long>(client.dropped));
    return false;
  }

  // Whether `client`, above its backlog now, has been so for longer than stall_close_s: then it
  // is to be closed (counted and logged here).
  bool stalled_too_long(Client& client, const Server::connection_ptr& con, std::int64_t now) {
    if (client.stalled_since_ns == 0) client.stalled_since_ns = now;
    if ((now - client.stalled_since_ns) * 1e-9 <= config_.stall_close_s) return false;
    ++counters_.clients_closed_stalled;
    events_.event(now, "dashboard client closed", "%s stalled for %.0f s",
                  con->get_remote_endpoint().c_str(), config_.stall_close_s);
    return true;
  }

  // Once a second: a client that stays above its backlog is closed even when no frame of its
  // goes out (a Foxglove client of quiet channels, or of none).
  void check_stalled() {
    std::vector<Server::connection_ptr> stalled;
    for (auto& [h, client] : clients_) {
      Server::connection_ptr con = open_connection(h);
      if (con && con->get_buffered_amount() > config_.client_backlog_bytes &&
          stalled_too_long(client, con, now_ns())) {
        stalled.push_back(con);
      }
    }
    for (auto& con : stalled) con->terminate(websocketpp::lib::error_code());
    stall_timer_->expires_after(std::chrono::seconds(1));
    stall_timer_->async_wait([this](const asio::error_code& ec) {
      if (!ec && !stopping_) check_stalled();
    });
  }

  // The open connection of `h`, or nullptr.
  Server::connection_ptr open_connection(connection_hdl h) {
    asio::error_code ec;
    Server::connection_ptr con = server_.get_con_from_hdl(h, ec);
    if (ec || con->get_state() != websocketpp::session::state::open) return nullptr;
    return con;
  }

  void broadcast(const std::string& text) {
    std::vector<Server::connection_ptr> stalled;  // closed after the loop (it erases clients)
    for (auto& [h, client] : clients_) {
      if (client.foxglove) continue;
      Server::connection_ptr con = open_connection(h);
      if (!con) continue;
      if (!writable(client, con, &stalled)) {
        ++counters_.frames_dropped_for_clients;
        continue;
      }
      if (client.owes_notice) {
        con->send("{\"type\":\"client\",\"dropped\":" + std::to_string(client.dropped) + "}",
                  websocketpp::frame::opcode::text);
        client.owes_notice = false;
      }
      if (!con->send(text, websocketpp::frame::opcode::text)) ++counters_.frames_sent;
    }
    for (auto& con : stalled) con->terminate(websocketpp::lib::error_code());
  }

  // One message of `channel` to each Foxglove client subscribed to it.
  void deliver(std::uint32_t channel, std::uint64_t receive_time_ns, const std::string& payload) {
    std::vector<Server::connection_ptr> stalled;
    for (auto& [h, client] : clients_) {
      const auto sub = client.by_channel.find(channel);
      if (sub == client.by_channel.end()) continue;
      Server::connection_ptr con = open_connection(h);
      if (!con) continue;
      if (!writable(client, con, &stalled)) {
        ++counters_.foxglove_messages_dropped;
        continue;
      }
      if (client.owes_notice) {
        con->send(foxglove_status(1, std::to_string(client.dropped) +
                                         " messages dropped for this client so far: it reads "
                                         "more slowly than they come"),
                  websocketpp::frame::opcode::text);
        client.owes_notice = false;
      }
      foxglove_message_data(sub->second, receive_time_ns, payload, &message_scratch_);
      if (!con->send(message_scratch_.data(), message_scratch_.size(),
                     websocketpp::frame::opcode::binary)) {
        ++counters_.foxglove_messages_sent;
      }
    }
    for (auto& con : stalled) con->terminate(websocketpp::lib::error_code());
  }

  DashboardServerConfig config_;
  ListenAddress listen_;
  const std::map<std::string, PageFile> files_;
  Server server_;
  std::map<connection_hdl, Client, std::owner_less<connection_hdl>> clients_;  // server's thread
  std::vector<connection_hdl> connections_, handshakes_;                       // server's thread
  std::atomic<std::size_t> pending_{0}, pending_bytes_{0};
  std::mutex inbox_mutex_;
  struct Waiting {
    connection_hdl handle;
    std::uint64_t client;
    std::string text;
  };
  std::vector<Waiting> inbox_;                          // under inbox_mutex_
  std::uint64_t next_client_id_ = 0;                    // server's thread
  std::vector<connection_hdl> taken_;                   // under inbox_mutex_
  std::map<std::uint32_t, FoxgloveChannel> channels_;   // server's thread, by id
  std::string advertise_all_ = foxglove_advertise({});  // server's thread
  std::atomic<std::uint32_t> next_channel_{0};
  // Foxglove clients subscribed, per channel id (1..max_channels): read by subscribed().
  std::unique_ptr<std::atomic<int>[]> subscribers_ {
    new std::atomic<int>[ config_.max_channels + 1 ]()
  };
  std::string message_scratch_;  // server's thread
  const std::string hello_ = hello_json(config_);
  const std::string session_ = std::to_string(now_ns());
  Counters counters_;
  hk::common::RateLimitedLog events_{"hk-monitor", {}, &info_sink};
  std::unique_ptr<asio::steady_timer> stop_timer_, stall_timer_;
  bool stopping_ = false;  // server's thread
  std::thread thread_;
};

DashboardServer::DashboardServer(const DashboardServerConfig& config)
    : impl_(std::make_unique<Impl>(config)) {}
DashboardServer::~DashboardServer() = default;
int DashboardServer::port() const { return impl_->port(); }
std::string DashboardServer::url() const { return impl_->url(); }
bool DashboardServer::publish(std::string frame) { return impl_->publish(std::move(frame)); }
DashboardCounters DashboardServer::counters() const { return impl_->counters(); }
std::vector<DashboardServer::Command> DashboardServer::take_commands() {
  return impl_->take_commands();
}
void DashboardServer::reply(std::uint64_t client, std::string text) {
  impl_->reply(client, std::move(text));
}
std::string DashboardServer::foxglove_url() const { return impl_->foxglove_url(); }
std::uint32_t DashboardServer::advertise(FoxgloveChannel channel) {
  return impl_->advertise(std::move(channel));
}
bool DashboardServer::subscribed(std::uint32_t id) const { return impl_->subscribed(id); }
bool DashboardServer::publish_message(std::uint32_t id, std::uint64_t receive_time_ns,
                                      std::string payload) {
  return impl_->publish_message(id, receive_time_ns, std::move(payload));
}

}  // namespace hk::dashboard
