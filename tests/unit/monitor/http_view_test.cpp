// The browser view's server: the page, the state, the event stream to several viewers, a viewer
// that goes away, and addresses it refuses. Loopback only, on a port the system picks.

#include "dodge/monitor/http_view.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include <httplib.h>

namespace dodge::monitor {
namespace {

using namespace std::chrono_literals;

TEST(HttpView, ServesThePageAndTheState) {
  HttpView view({"127.0.0.1", 0});
  ASSERT_GT(view.port(), 0);
  view.update(R"({"verdict":{"words":"running: 1.0% driven"}})");
  httplib::Client client("127.0.0.1", view.port());
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("new EventSource(\"/events\")"), std::string::npos);
  // Nothing fetched from elsewhere: no remote scripts, styles, images or requests.
  for (const char* remote : {"src=\"http", "href=\"http", "url(http", "@import", "fetch(", "XMLHttpRequest", "https://"}) {
    EXPECT_EQ(page->body.find(remote), std::string::npos) << remote;
  }
  const auto state = client.Get("/state");
  ASSERT_TRUE(state);
  EXPECT_EQ(state->body, R"({"verdict":{"words":"running: 1.0% driven"}})");
  EXPECT_EQ(client.Get("/nothing-here")->status, 404);
}

// Reads an event stream until `count` states have come (or 5 s), then drops the connection.
std::vector<std::string> readStates(int port, int count) {
  std::vector<std::string> states;
  std::string buffer;
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(5, 0);
  client.Get("/events", [&](const char* data, std::size_t length) {
    buffer.append(data, length);
    for (auto end = buffer.find("\n\n"); end != std::string::npos; end = buffer.find("\n\n")) {
      const std::string message = buffer.substr(0, end);
      buffer.erase(0, end + 2);
      if (message.rfind("data: ", 0) == 0) states.push_back(message.substr(6));
    }
    return static_cast<int>(states.size()) < count;
  });
  return states;
}

TEST(HttpView, StreamsEachNewStateToEveryViewerAndLetsViewersGo) {
  HttpView view({"127.0.0.1", 0});
  view.update("{\"n\":0}");
  std::vector<std::string> first, second;
  std::thread a([&] { first = readStates(view.port(), 3); });
  std::thread b([&] { second = readStates(view.port(), 3); });
  // Both get the current state at once; then each update.
  for (int k = 0; k < 100 && view.viewers() < 2; ++k) std::this_thread::sleep_for(20ms);
  ASSERT_EQ(view.viewers(), 2);
  std::this_thread::sleep_for(100ms);
  view.update("{\"n\":1}");
  std::this_thread::sleep_for(100ms);
  view.update("{\"n\":2}");
  a.join();
  b.join();
  EXPECT_EQ(first, (std::vector<std::string>{"{\"n\":0}", "{\"n\":1}", "{\"n\":2}"}));
  EXPECT_EQ(second, first);
  // The viewers went away: the server notices at its next write (a comment line a second).
  for (int k = 0; k < 150 && view.viewers() > 0; ++k) std::this_thread::sleep_for(20ms);
  EXPECT_EQ(view.viewers(), 0);
  // A reloaded page connects again and gets the latest state.
  EXPECT_EQ(readStates(view.port(), 1), std::vector<std::string>{"{\"n\":2}"});
}

TEST(HttpView, AddressesAreParsedAndBadOnesNamed) {
  EXPECT_EQ(parseHttpAddress("8080").host, "127.0.0.1");
  EXPECT_EQ(parseHttpAddress("8080").port, 8080);
  EXPECT_EQ(parseHttpAddress("127.0.0.2:99").host, "127.0.0.2");
  for (const char* bad : {"", "x", "127.0.0.1:", ":80", "127.0.0.1:70000", "80a"}) {
    try {
      parseHttpAddress(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--http: expected PORT or ADDR:PORT"), std::string::npos) << e.what();
    }
  }
  HttpView taken({"127.0.0.1", 0});
  EXPECT_THROW(HttpView({"127.0.0.1", taken.port()}), Error);
}

}  // namespace
}  // namespace dodge::monitor
