#pragma once
// The monitor's live browser view: a read-only HTTP server on one address (loopback unless the
// operator names another) that serves one page (monitor/web/index.html, compiled in; no external
// fetches) and pushes the monitor's state to it as Server-Sent Events. The monitor's thread
// hands each new state over with update(); the server's threads only copy it out, so the fleet
// view itself is never touched off the monitor's thread.
//
//   GET /        the page
//   GET /state   the current state (live_state.hpp), once
//   GET /events  text/event-stream: the current state at once, then each new one; a comment
//                line every second when nothing changed, so a viewer that went away is noticed
//                and its connection closed
//
// A reloaded page or a second viewer simply connects again. cpp-httplib (Debian
// libcpp-httplib-dev) was chosen for being one header with a thread pool and chunked responses:
// Server-Sent Events need no WebSocket upgrade and a browser's EventSource reconnects by itself.
// Each open viewer holds one of the library's pool threads (8 on this machine).

#include <cstdint>
#include <memory>
#include <string>

#include "dodge/core/error.hpp"

namespace dodge::monitor {

// "PORT" (then 127.0.0.1) or "ADDR:PORT"; throws UsageError naming --http otherwise.
struct HttpAddress {
  std::string host = "127.0.0.1";
  int port = 0;
};
HttpAddress parseHttpAddress(const std::string& text);

class HttpView {
 public:
  // Binds and starts serving; throws dodge::Error naming the address when it cannot bind.
  explicit HttpView(const HttpAddress& address);
  ~HttpView();  // stops serving: open event streams end
  HttpView(const HttpView&) = delete;
  HttpView& operator=(const HttpView&) = delete;

  // The state the page shows from now on (a JSON document).
  void update(std::string state_json);
  // The port bound (the one asked for, or the one the system chose for port 0).
  int port() const;
  // Event streams open now.
  int viewers() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dodge::monitor
