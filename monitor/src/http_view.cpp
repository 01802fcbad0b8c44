#include "dodge/monitor/http_view.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <sys/socket.h>

#include <httplib.h>

#include "monitor_page.hpp"

namespace dodge::monitor {

HttpAddress parseHttpAddress(const std::string& text) {
  HttpAddress a;
  const auto colon = text.rfind(':');
  const std::string port = colon == std::string::npos ? text : text.substr(colon + 1);
  if (colon != std::string::npos) a.host = text.substr(0, colon);
  int value = -1;
  try {
    std::size_t used = 0;
    value = std::stoi(port, &used);
    if (used != port.size()) value = -1;
  } catch (const std::exception&) {
    value = -1;
  }
  if (a.host.empty() || value < 0 || value > 65535) {
    throw UsageError("dodge-monitor: --http: expected PORT or ADDR:PORT (e.g. 8080 or 127.0.0.1:8080), found '" + text + "'");
  }
  a.port = value;
  return a;
}

struct HttpView::Impl {
  httplib::Server server;
  std::thread thread;
  int port = 0;
  mutable std::mutex mutex;
  std::condition_variable changed;
  std::string state = "{}";
  std::uint64_t version = 0;
  bool stopping = false;
  std::atomic<int> viewers{0};
};

HttpView::HttpView(const HttpAddress& address) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(kMonitorPage, "text/html; charset=utf-8");
  });
  d.server.Get("/state", [&d](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(d.mutex);
    res.set_header("Cache-Control", "no-store");
    res.set_content(d.state, "application/json");
  });
  d.server.Get("/events", [&d](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    ++d.viewers;
    res.set_chunked_content_provider(
        "text/event-stream",
        [&d, sent = std::uint64_t{0}](std::size_t, httplib::DataSink& sink) mutable {
          std::unique_lock lock(d.mutex);
          d.changed.wait_for(lock, std::chrono::seconds(1), [&] { return d.stopping || d.version != sent; });
          if (d.stopping) {
            sink.done();
            return false;
          }
          std::string message = ": nothing new\n\n";
          if (d.version != sent) {
            sent = d.version;
            message = "data: " + d.state + "\n\n";
          }
          lock.unlock();
          return sink.write(message.data(), message.size());  // false once the viewer has gone
        },
        [&d](bool) { --d.viewers; });
  });
  // SO_REUSEADDR only: cpp-httplib also sets SO_REUSEPORT by default, with which a second
  // monitor on the same port would bind too and take some of the viewers.
  d.server.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  d.port = address.port == 0 ? d.server.bind_to_any_port(address.host) : (d.server.bind_to_port(address.host, address.port) ? address.port : -1);
  if (d.port < 0) {
    throw Error("dodge-monitor: --http: cannot listen on " + address.host + ":" + std::to_string(address.port) +
                " (address in use, or not an address of this machine)");
  }
  d.thread = std::thread([&d] { d.server.listen_after_bind(); });
  // Serving before the constructor returns: a stop() before the loop has started would be lost
  // and the destructor would wait for ever.
  for (int k = 0; k < 5000 && !d.server.is_running(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

HttpView::~HttpView() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->changed.notify_all();
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

void HttpView::update(std::string state_json) {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->state = std::move(state_json);
    ++impl_->version;
  }
  impl_->changed.notify_all();
}

int HttpView::port() const { return impl_->port; }

int HttpView::viewers() const { return impl_->viewers.load(); }

}  // namespace dodge::monitor
