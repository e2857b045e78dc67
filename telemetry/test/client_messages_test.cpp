// What a Foxglove client sends, parsed without a socket: every malformed
// message is a status reply, nothing throws (the server's thread would stop).
#include <gtest/gtest.h>

#include "kestrel/telemetry/client_messages.hpp"

using namespace kestrel::telemetry;

namespace {
std::string only_status(const ClientReply& r) { return r.status.size() == 1 ? r.status[0].second : "?"; }
}  // namespace

TEST(ClientMessages, SubscribeUnsubscribeAdvertiseAndPublish) {
  ClientState c;
  ClientReply r = handle_client_text(c, R"({"op":"subscribe","subscriptions":[{"id":4,"channelId":1},{"id":5,"channelId":9}]})", 3);
  ASSERT_EQ(r.subscribed.size(), 1u);
  EXPECT_EQ(r.subscribed[0], std::make_pair(4u, 1u));
  EXPECT_EQ(only_status(r), "subscribe: no channel 9");
  EXPECT_TRUE(handle_client_text(c, R"({"op":"unsubscribe","subscriptionIds":[4]})", 3).status.empty());
  EXPECT_TRUE(c.sub_to_channel.empty());
  handle_client_text(c, R"({"op":"advertise","channels":[{"id":2,"topic":"/goal","encoding":"json","schemaName":"s"}]})", 3);
  r = handle_client_binary(c, std::string("\x01\x02\x00\x00\x00{}", 7));
  ASSERT_TRUE(r.publish);
  EXPECT_EQ(r.publish->topic, "/goal");
  EXPECT_EQ(r.publish->payload, "{}");
}

// Found by fuzzing's harness before its first run, by reading what it
// drives: JSON that is no object, or whose "op" is no string, threw out of
// the message handler; an id of 1e20 was converted to uint32 unchecked
// (undefined behaviour, which UBSan stops at).
TEST(ClientMessages, MalformedMessagesAreStatusRepliesNotExceptions) {
  ClientState c;
  EXPECT_EQ(only_status(handle_client_text(c, "5", 3)), "malformed message: expected a JSON object with a string 'op'");
  EXPECT_EQ(only_status(handle_client_text(c, R"({"op":5})", 3)), "malformed message: expected a JSON object with a string 'op'");
  EXPECT_EQ(only_status(handle_client_text(c, R"({"op":"subscribe","subscriptions":[{"id":1e20,"channelId":0}]})", 3)),
            "malformed 'subscribe': 'id' must be an integer from 0 to 4294967295, got 1e+20");
  EXPECT_EQ(only_status(handle_client_text(c, R"({"op":"unsubscribe","subscriptionIds":[-1]})", 3)),
            "malformed 'unsubscribe': subscriptionIds must be integers from 0 to 4294967295, got -1");
  EXPECT_EQ(only_status(handle_client_text(c, R"({"op":"advertise","channels":{"id":1}})", 3)),
            "malformed 'advertise': 'channels' must be a list");
  EXPECT_EQ(only_status(handle_client_binary(c, "\x01\x02")), "unsupported binary message");
  EXPECT_TRUE(c.sub_to_channel.empty() && c.published.empty());
}
