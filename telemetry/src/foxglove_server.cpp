#include "kestrel/telemetry/foxglove_server.hpp"

#include "kestrel/telemetry/client_messages.hpp"

#include <atomic>
#include <chrono>
#include <deque>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace kestrel::telemetry {
namespace {
using J = nlohmann::json;
using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
constexpr char kSubprotocol[] = "foxglove.websocket.v1";

template <class T>
void le(std::string& b, T v) {
  for (size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xff));
}
}  // namespace

struct FoxgloveServer::Impl {
  struct Pending {
    uint32_t sub;
    uint64_t ns;
    std::shared_ptr<const std::string> payload;
  };
  struct Client {
    ClientState state;
    std::deque<Pending> queue;
    size_t queued_bytes = 0;
    uint64_t sent_time = 0;
  };

  std::vector<ChannelSpec> channels;
  std::map<std::string, uint32_t> by_topic;
  ServerOptions opts;
  ClientMessageHandler on_client;
  WsServer ws;
  std::map<Hdl, Client, std::owner_less<Hdl>> clients;  // server thread only
  std::map<uint32_t, std::pair<uint64_t, std::shared_ptr<const std::string>>> latched;  // last message per channel
  std::atomic<uint64_t> dropped{0};
  uint64_t latest_ns = 0;
  uint16_t bound_port = 0;
  std::unique_ptr<boost::asio::steady_timer> timer;
  std::thread thread;
  std::string session = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());

  void send_text(Hdl h, const J& j) {
    websocketpp::lib::error_code ec;
    ws.send(h, j.dump(), websocketpp::frame::opcode::text, ec);
  }
  void status(Hdl h, int level, const std::string& msg) { send_text(h, {{"op", "status"}, {"level", level}, {"message", msg}}); }

  void on_open(Hdl h) {
    clients[h] = Client();
    send_text(h, {{"op", "serverInfo"},
                  {"name", "kestrel"},
                  {"capabilities", {"clientPublish", "time"}},
                  {"supportedEncodings", {"json"}},
                  {"metadata", J::object()},
                  {"sessionId", session}});
    J adv = J::array();
    for (uint32_t id = 0; id < channels.size(); ++id)
      adv.push_back({{"id", id}, {"topic", channels[id].topic}, {"encoding", "json"},
                     {"schemaName", channels[id].schema_name}, {"schema", channels[id].schema},
                     {"schemaEncoding", "jsonschema"}});
    send_text(h, {{"op", "advertise"}, {"channels", adv}});
  }

  // The parsing is client_messages.cpp's; here its reply goes out.
  void on_message(Hdl h, Client& c, const std::string& payload, bool text) {
    const ClientReply r = text ? handle_client_text(c.state, payload, channels.size())
                               : handle_client_binary(c.state, payload);
    for (const auto& [level, message] : r.status) status(h, level, message);
    for (const auto& [id, ch] : r.subscribed) {
      // A late subscriber sees the channel's last message at once (the map, the plan, the geofence).
      auto it = latched.find(ch);
      if (it != latched.end()) enqueue(c, {id, it->second.first, it->second.second});
    }
    if (!r.subscribed.empty()) pump(h, c);
    if (r.publish) on_client(r.publish->topic, r.publish->schema_name, r.publish->payload);
  }

  void enqueue(Client& c, Pending p) {
    c.queued_bytes += p.payload->size();
    c.queue.push_back(std::move(p));
    while (c.queued_bytes > opts.client_queue_bytes && c.queue.size() > 1) {
      c.queued_bytes -= c.queue.front().payload->size();
      c.queue.pop_front();
      ++dropped;
    }
  }

  void pump(Hdl h, Client& c) {
    auto con = ws.get_con_from_hdl(h);
    while (!c.queue.empty() && con->get_buffered_amount() < opts.socket_high_water) {
      const Pending& p = c.queue.front();
      std::string frame;
      frame.reserve(13 + p.payload->size());
      frame.push_back(0x01);
      le<uint32_t>(frame, p.sub);
      le<uint64_t>(frame, p.ns);
      frame += *p.payload;
      c.queued_bytes -= p.payload->size();
      c.queue.pop_front();
      websocketpp::lib::error_code ec;
      ws.send(h, frame, websocketpp::frame::opcode::binary, ec);
      if (ec) return;
    }
    if (c.queue.empty() && latest_ns != c.sent_time && con->get_buffered_amount() < opts.socket_high_water) {
      std::string t;
      t.push_back(0x02);
      le<uint64_t>(t, latest_ns);
      websocketpp::lib::error_code ec;
      ws.send(h, t, websocketpp::frame::opcode::binary, ec);
      c.sent_time = latest_ns;
    }
  }

  void deliver(uint32_t ch, uint64_t ns, std::shared_ptr<const std::string> payload) {
    latched[ch] = {ns, payload};
    latest_ns = std::max(latest_ns, ns);
    for (auto& [h, c] : clients) {
      auto it = c.state.channel_to_sub.find(ch);
      if (it == c.state.channel_to_sub.end()) continue;
      enqueue(c, {it->second, ns, payload});
      pump(h, c);
    }
  }

  // Sockets drain without telling: look again now and then.
  void tick() {
    for (auto& [h, c] : clients) pump(h, c);
    timer->expires_after(std::chrono::milliseconds(10));
    timer->async_wait([this](const boost::system::error_code& ec) {
      if (!ec) tick();
    });
  }
};

FoxgloveServer::FoxgloveServer(std::vector<ChannelSpec> channels, ServerOptions opts, ClientMessageHandler on_client)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.channels = std::move(channels);
  for (uint32_t i = 0; i < s.channels.size(); ++i) s.by_topic[s.channels[i].topic] = i;
  s.opts = opts;
  s.on_client = std::move(on_client);
  s.ws.clear_access_channels(websocketpp::log::alevel::all);
  s.ws.clear_error_channels(websocketpp::log::elevel::all);
  s.ws.init_asio();
  s.ws.set_reuse_addr(true);
  s.ws.set_validate_handler([&s](Hdl h) {
    auto con = s.ws.get_con_from_hdl(h);
    for (const std::string& p : con->get_requested_subprotocols())
      if (p == kSubprotocol) {
        con->select_subprotocol(kSubprotocol);
        return true;
      }
    return false;  // not a Foxglove client
  });
  s.ws.set_open_handler([&s](Hdl h) { s.on_open(h); });
  s.ws.set_close_handler([&s](Hdl h) { s.clients.erase(h); });
  s.ws.set_fail_handler([&s](Hdl h) { s.clients.erase(h); });
  s.ws.set_message_handler([&s](Hdl h, WsServer::message_ptr msg) {
    auto it = s.clients.find(h);
    if (it == s.clients.end()) return;
    s.on_message(h, it->second, msg->get_payload(), msg->get_opcode() == websocketpp::frame::opcode::text);
  });
  boost::system::error_code bad;
  boost::asio::ip::tcp::endpoint ep(boost::asio::ip::make_address(opts.host, bad), opts.port);
  if (bad) throw std::runtime_error("live console: bad address '" + opts.host + "': " + bad.message());
  websocketpp::lib::error_code ec;
  s.ws.listen(ep, ec);
  if (ec) throw std::runtime_error("live console: cannot listen on " + opts.host + ":" + std::to_string(opts.port) + ": " + ec.message());
  s.ws.start_accept(ec);
  if (ec) throw std::runtime_error("live console: cannot accept connections: " + ec.message());
  s.bound_port = s.ws.get_local_endpoint(bad).port();
  s.timer = std::make_unique<boost::asio::steady_timer>(s.ws.get_io_service());
  s.tick();
  s.thread = std::thread([&s] {
    try {
      s.ws.run();
    } catch (const std::exception& e) {
      std::cerr << "kestrel: live console stopped: " << e.what() << "\n";
    }
  });
}

FoxgloveServer::~FoxgloveServer() {
  Impl& s = *impl_;
  boost::asio::post(s.ws.get_io_service(), [&s] {
    websocketpp::lib::error_code ec;
    s.ws.stop_listening(ec);
    s.timer->cancel();
    for (auto& [h, c] : s.clients) s.ws.close(h, websocketpp::close::status::going_away, "flight ended", ec);
  });
  // A client that never answers the close handshake must not keep the process alive.
  auto stopper = std::make_shared<boost::asio::steady_timer>(s.ws.get_io_service(), std::chrono::milliseconds(500));
  stopper->async_wait([&s, stopper](const boost::system::error_code&) { s.ws.stop(); });
  if (s.thread.joinable()) s.thread.join();
}

uint16_t FoxgloveServer::port() const { return impl_->bound_port; }
uint64_t FoxgloveServer::dropped() const { return impl_->dropped; }

void FoxgloveServer::publish(const std::string& topic, uint64_t log_time_ns, std::string payload) {
  auto it = impl_->by_topic.find(topic);
  if (it == impl_->by_topic.end()) return;
  const uint32_t ch = it->second;
  auto p = std::make_shared<const std::string>(std::move(payload));
  Impl* s = impl_.get();
  boost::asio::post(s->ws.get_io_service(), [s, ch, log_time_ns, p] { s->deliver(ch, log_time_ns, p); });
}

}  // namespace kestrel::telemetry
