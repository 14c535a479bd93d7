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
        [this](connection_hdl, Server::message_ptr message) { received(message->get_payload()); });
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
    thread_ = std::thread([this] { server_.run(); });
  }

  ~Impl() {
    asio::post(server_.get_io_service(), [this] {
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

  bool publish(std::string frame) {
    ++counters_.frames_published;
    if (pending_.load() >= config_.max_pending_frames) {
      ++counters_.frames_not_handed_over;
      events_.event(now_ns(), "dashboard frames not handed over",
                    "%zu frames wait for the server's thread already", config_.max_pending_frames);
      return false;
    }
    ++pending_;
    auto text = std::make_shared<const std::string>(std::move(frame));
    asio::post(server_.get_io_service(), [this, text] {
      --pending_;
      broadcast(*text);
    });
    return true;
  }

  std::vector<std::string> take_commands() {
    std::vector<std::string> out;
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    out.swap(inbox_);
    counters_.commands_taken += out.size();
    return out;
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
    return c;
  }

 private:
  struct Client {
    std::uint64_t dropped = 0;
    bool owes_notice = false;
    std::int64_t stalled_since_ns = 0;  // above its backlog since then (0: it is not)
    double ping_tokens = 0;
    std::int64_t ping_refill_ns = 0;
  };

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
    if (!host_allowed(con->get_request_header("Host"), listen_) ||
        !origin_allowed(con->get_origin(), listen_)) {
      refuse(con, status::forbidden, "dashboard stream refused",
             "a stream from origin '" + hk::common::log_excerpt(con->get_origin()) + "'");
      return false;
    }
    if (con->get_resource() != "/live") {
      refuse(con, status::not_found, "dashboard stream refused", "a stream of no known path");
      return false;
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

  void received(const std::string& text) {
    ++counters_.client_messages;
    if (!config_.accept_commands) {
      events_.event(now_ns(), "message from a dashboard client",
                    "ignored: parameter control is off (hk-monitor --http-control)");
      return;
    }
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    if (inbox_.size() >= config_.max_pending_commands) {
      ++counters_.commands_dropped;
      events_.event(now_ns(), "dashboard command dropped", "%zu commands wait already",
                    inbox_.size());
      return;
    }
    inbox_.push_back(text);
  }

  void opened(connection_hdl h) {
    forget_handshake(h);
    Client fresh;
    fresh.ping_tokens = config_.ping_burst;
    fresh.ping_refill_ns = now_ns();
    clients_[h] = fresh;
    asio::error_code ec;
    server_.send(h,
                 std::string("{\"type\":\"hello\",\"control\":") +
                     (config_.accept_commands ? "true" : "false") + "}",
                 websocketpp::frame::opcode::text, ec);
    ++counters_.clients_served;
    counters_.clients_now = clients_.size();
    events_.event(now_ns(), "dashboard client", "opened from %s (%zu now)",
                  server_.get_con_from_hdl(h)->get_remote_endpoint().c_str(), clients_.size());
  }

  void closed(connection_hdl h) {
    forget_handshake(h);
    const auto found = clients_.find(h);
    if (found == clients_.end()) return;
    events_.event(now_ns(), "dashboard client", "closed, %llu frames dropped for it",
                  static_cast<unsigned long long>(found->second.dropped));
    clients_.erase(found);
    counters_.clients_now = clients_.size();
  }

  void broadcast(const std::string& text) {
    std::vector<Server::connection_ptr> stalled;  // closed after the loop (it erases clients)
    for (auto& [h, client] : clients_) {
      asio::error_code ec;
      Server::connection_ptr con = server_.get_con_from_hdl(h, ec);
      if (ec || con->get_state() != websocketpp::session::state::open) continue;
      if (con->get_buffered_amount() > config_.client_backlog_bytes) {
        const std::int64_t now = now_ns();
        if (client.stalled_since_ns == 0) client.stalled_since_ns = now;
        if ((now - client.stalled_since_ns) * 1e-9 > config_.stall_close_s) {
          ++counters_.clients_closed_stalled;
          events_.event(now, "dashboard client closed", "%s stalled for %.0f s",
                        con->get_remote_endpoint().c_str(), config_.stall_close_s);
          stalled.push_back(con);
          continue;
        }
        ++client.dropped;
        client.owes_notice = true;
        ++counters_.frames_dropped_for_clients;
        events_.event(now_ns(), "dashboard frames dropped for a slow client",
                      "%s has %zu bytes unsent (%llu frames dropped for it)",
                      con->get_remote_endpoint().c_str(), con->get_buffered_amount(),
                      static_cast<unsigned long long>(client.dropped));
        continue;
      }
      client.stalled_since_ns = 0;
      if (client.owes_notice) {
        con->send("{\"type\":\"client\",\"dropped\":" + std::to_string(client.dropped) + "}",
                  websocketpp::frame::opcode::text);
        client.owes_notice = false;
      }
      if (!con->send(text, websocketpp::frame::opcode::text)) ++counters_.frames_sent;
    }
    for (auto& con : stalled) con->terminate(websocketpp::lib::error_code());
  }

  DashboardServerConfig config_;
  ListenAddress listen_;
  const std::map<std::string, PageFile> files_;
  Server server_;
  std::map<connection_hdl, Client, std::owner_less<connection_hdl>> clients_;  // server's thread
  std::vector<connection_hdl> connections_, handshakes_;                       // server's thread
  std::atomic<std::size_t> pending_{0};
  std::mutex inbox_mutex_;
  std::vector<std::string> inbox_;
  Counters counters_;
  hk::common::RateLimitedLog events_{"hk-monitor", {}, &info_sink};
  std::unique_ptr<asio::steady_timer> stop_timer_;
  std::thread thread_;
};

DashboardServer::DashboardServer(const DashboardServerConfig& config)
    : impl_(std::make_unique<Impl>(config)) {}
DashboardServer::~DashboardServer() = default;
int DashboardServer::port() const { return impl_->port(); }
std::string DashboardServer::url() const { return impl_->url(); }
bool DashboardServer::publish(std::string frame) { return impl_->publish(std::move(frame)); }
DashboardCounters DashboardServer::counters() const { return impl_->counters(); }
std::vector<std::string> DashboardServer::take_commands() { return impl_->take_commands(); }

}  // namespace hk::dashboard
