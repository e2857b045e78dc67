#include "kestrel/telemetry/client_messages.hpp"

#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace kestrel::telemetry {
namespace {
using J = nlohmann::json;

// Ids are uint32 on the wire. nlohmann converts any number to uint32_t
// unchecked (a negative one wraps, 1e20 is undefined behaviour), so a
// client's id is taken only when it is a whole number in range.
uint32_t id_at(const J& o, const char* key) {
  const J& v = o.at(key);
  if (!v.is_number_unsigned() || v.get<uint64_t>() > std::numeric_limits<uint32_t>::max())
    throw std::invalid_argument(std::string("'") + key + "' must be an integer from 0 to 4294967295, got " + v.dump());
  return static_cast<uint32_t>(v.get<uint64_t>());
}
uint32_t id_of(const J& v, const char* what) {
  if (!v.is_number_unsigned() || v.get<uint64_t>() > std::numeric_limits<uint32_t>::max())
    throw std::invalid_argument(std::string(what) + " must be integers from 0 to 4294967295, got " + v.dump());
  return static_cast<uint32_t>(v.get<uint64_t>());
}
const J& list_at(const J& o, const char* key) {
  const J& v = o.at(key);
  if (!v.is_array()) throw std::invalid_argument(std::string("'") + key + "' must be a list");
  return v;
}

void subscribe(ClientState& c, const J& m, size_t channel_count, ClientReply& r) {
  for (const J& s : list_at(m, "subscriptions")) {
    const uint32_t id = id_at(s, "id"), ch = id_at(s, "channelId");
    if (ch >= channel_count) {
      r.status.push_back({1, "subscribe: no channel " + std::to_string(ch)});
      continue;
    }
    if (c.sub_to_channel.count(id) || c.channel_to_sub.count(ch)) {
      r.status.push_back({1, "subscribe: subscription " + std::to_string(id) + " or channel " + std::to_string(ch) + " in use"});
      continue;
    }
    c.sub_to_channel[id] = ch;
    c.channel_to_sub[ch] = id;
    r.subscribed.push_back({id, ch});
  }
}

void unsubscribe(ClientState& c, const J& m) {
  for (const J& s : list_at(m, "subscriptionIds")) {
    auto it = c.sub_to_channel.find(id_of(s, "subscriptionIds"));
    if (it == c.sub_to_channel.end()) continue;
    c.channel_to_sub.erase(it->second);
    c.sub_to_channel.erase(it);
  }
}

// Optional string fields: absent is "", another type is an error (value()
// would throw a less telling type_error).
std::string text_or_empty(const J& o, const char* key) {
  if (!o.contains(key)) return "";
  if (!o[key].is_string()) throw std::invalid_argument(std::string("'") + key + "' must be a string");
  return o[key].get<std::string>();
}

void advertise(ClientState& c, const J& m) {
  for (const J& ch : list_at(m, "channels")) {
    if (!ch.is_object()) throw std::invalid_argument("each channel must be an object");
    const J& topic = ch.at("topic");
    if (!topic.is_string()) throw std::invalid_argument("'topic' must be a string");
    c.published[id_at(ch, "id")] = {topic.get<std::string>(), text_or_empty(ch, "encoding"), text_or_empty(ch, "schemaName")};
  }
}

void unadvertise(ClientState& c, const J& m) {
  for (const J& id : list_at(m, "channelIds")) c.published.erase(id_of(id, "channelIds"));
}
}  // namespace

ClientReply handle_client_text(ClientState& c, const std::string& text, size_t channel_count) {
  ClientReply r;
  J m;
  try {
    m = J::parse(text);
  } catch (const std::exception& e) {
    r.status.push_back({2, std::string("not JSON: ") + e.what()});
    return r;
  }
  // Before this check a message that was JSON but no object ("5", or an
  // "op" that is no string) threw out of the message handler and stopped
  // the server's thread: the console died for every client.
  if (!m.is_object() || !m.contains("op") || !m["op"].is_string()) {
    r.status.push_back({2, "malformed message: expected a JSON object with a string 'op'"});
    return r;
  }
  const std::string op = m["op"].get<std::string>();
  // On an error part way through a list, what came before it stays applied,
  // as before this was taken out of the server.
  try {
    if (op == "subscribe") subscribe(c, m, channel_count, r);
    else if (op == "unsubscribe") unsubscribe(c, m);
    else if (op == "advertise") advertise(c, m);
    else if (op == "unadvertise") unadvertise(c, m);
    else r.status.push_back({1, "unsupported operation '" + op + "'"});
  } catch (const std::exception& e) {
    r.status.push_back({2, "malformed '" + op + "': " + e.what()});
  }
  return r;
}

ClientReply handle_client_binary(const ClientState& c, const std::string& b) {
  ClientReply r;
  if (b.size() < 5 || static_cast<uint8_t>(b[0]) != 0x01) {
    r.status.push_back({1, "unsupported binary message"});
    return r;
  }
  uint32_t channel = 0;
  for (size_t i = 0; i < 4; ++i) channel |= static_cast<uint32_t>(static_cast<uint8_t>(b[1 + i])) << (8 * i);
  auto it = c.published.find(channel);
  if (it == c.published.end()) {
    r.status.push_back({2, "message on a channel the client did not advertise"});
    return r;
  }
  if (it->second.encoding != "json") {
    r.status.push_back({2, "client messages must be JSON, got '" + it->second.encoding + "'"});
    return r;
  }
  r.publish = ClientReply::Publish{it->second.topic, it->second.schema_name, b.substr(5)};
  return r;
}

}  // namespace kestrel::telemetry
