// The live page's server (see live_server.hpp): cpp-httplib's Server, whose types stay here.
#include "serve/live_server.hpp"

#include <httplib.h>
#include <sys/socket.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "foresight/core/error.hpp"
#include "io/decimal_integer.hpp"
#include "io/input_file.hpp"
#include "io/shipped_files.hpp"

namespace foresight {
namespace {

/// The most a page file may hold (bytes).
constexpr std::uint64_t kMaxAssetBytes = 4u << 20;
/// How long an event stream waits for a record before it looks again (whether the client is
/// still there, whether the run has ended).
constexpr auto kStreamPoll = std::chrono::milliseconds(250);
/// A stream with nothing to send for this long sends an SSE comment (3 bytes): writing is how
/// a client gone is found (its slot is free again a write or two later).
constexpr auto kHeartbeat = std::chrono::seconds(1);
/// How long the end of a run waits for its clients to receive the last records.
constexpr auto kDrainTime = std::chrono::seconds(1);

bool dotted_quad(const std::string& host) {
  std::size_t from = 0;
  for (int part = 0; part < 4; ++part) {
    const std::size_t dot = part < 3 ? host.find('.', from) : host.size();
    if (dot == std::string::npos) return false;
    const std::string number = host.substr(from, dot - from);
    std::int64_t v = 0;
    if (number.empty() || (number.size() > 1 && number[0] == '0') ||
        !io::parse_decimal_integer(number, 0, 255, v))
      return false;
    from = dot + 1;
  }
  return true;
}

/// A file of the page, read whole.
std::string page_file(const std::string& name) {
  return io::read_whole_file(shipped_path("web/" + name), kMaxAssetBytes,
                             "the most a file of the live page may hold");
}

}  // namespace

ServeAddress parse_serve_address(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos)
    throw FieldError("serve_address",
                     "expected HOST:PORT (e.g. 127.0.0.1:8080), got '" + text + "'");
  ServeAddress a;
  a.host = colon == 0 ? "127.0.0.1" : text.substr(0, colon);
  if (a.host != "localhost" && !dotted_quad(a.host))
    throw FieldError(
        "serve_address",
        "HOST must be an IPv4 address (e.g. 127.0.0.1) or localhost, got '" + text + "'");
  const std::string port = text.substr(colon + 1);
  std::int64_t p = 0;
  if (port.empty() || port[0] == '0' || !io::parse_decimal_integer(port, 1, 65535, p))
    throw FieldError("serve_address", "PORT must be a number from 1 to 65535, got '" + text + "'");
  a.port = static_cast<int>(p);
  return a;
}

struct LiveServer::Impl {
  ServeAddress address;
  LiveServerLimits limits;
  httplib::Server server;
  std::string page, script, style;

  // The hand-over from the detector: publish() appends, the distributor thread empties.
  std::mutex pending_mutex;
  std::condition_variable pending_cv;
  std::deque<std::string> pending;
  bool stopping = false;
  std::atomic<std::size_t> dropped{0};

  // Every record of the run, in order: what each client reads from, at its own cursor.
  std::mutex history_mutex;
  std::condition_variable history_cv;
  std::vector<std::string> history;
  bool closing = false;  ///< no record will follow: streams end once they have sent all

  std::atomic<int> streams{0};
  std::atomic<bool> listened{false};  ///< the listener has returned
  std::thread distributor, listener;

  void distribute() {
    std::unique_lock<std::mutex> lock(pending_mutex);
    for (;;) {
      pending_cv.wait(lock, [&] { return !pending.empty() || stopping; });
      std::deque<std::string> taken;
      taken.swap(pending);
      const bool stop = stopping;
      lock.unlock();
      {
        const std::lock_guard<std::mutex> h(history_mutex);
        for (std::string& r : taken) history.push_back(std::move(r));
        closing = stop;
      }
      history_cv.notify_all();
      if (stop) return;
      lock.lock();
    }
  }

  /// The records from `cursor` on, as SSE events, at most limits.max_batch_bytes (at least one
  /// record); waits up to kStreamPoll for one. Sets `ended` when the run has ended and all are
  /// taken.
  std::string next_batch(std::size_t& cursor, bool& ended) {
    std::unique_lock<std::mutex> lock(history_mutex);
    history_cv.wait_for(lock, kStreamPoll, [&] { return cursor < history.size() || closing; });
    std::string batch;
    while (cursor < history.size() && batch.size() < limits.max_batch_bytes) {
      batch += "data: ";
      batch += history[cursor++];
      batch += "\n\n";
    }
    ended = closing && cursor == history.size();
    return batch;
  }

  void serve_events(httplib::Response& res) {
    if (streams.fetch_add(1) >= limits.max_streams) {
      streams.fetch_sub(1);
      res.status = 503;
      res.set_content("too many clients of this run's events\n", "text/plain");
      return;
    }
    // The slot is freed when httplib lets go of the provider (the stream ended or failed).
    const std::shared_ptr<void> slot(nullptr, [this](void*) { streams.fetch_sub(1); });
    res.set_header("Cache-Control", "no-cache");
    auto cursor = std::make_shared<std::size_t>(0);
    auto idle_since =
        std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, slot, cursor, idle_since](std::size_t, httplib::DataSink& sink) {
          bool ended = false;
          std::string batch = next_batch(*cursor, ended);
          const auto now = std::chrono::steady_clock::now();
          if (batch.empty() && now - *idle_since > kHeartbeat) batch = ":\n\n";
          if (!batch.empty()) {
            *idle_since = now;
            // A client that accepts nothing for the write timeout fails here and is closed.
            if (!sink.write(batch.data(), batch.size())) return false;
          }
          if (ended) sink.done();
          return true;
        });
  }

  void add_routes() {
    const auto content = [](const std::string& body, const char* type) {
      return [&body, type](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-cache");
        res.set_content(body, type);
      };
    };
    server.Get("/", content(page, "text/html; charset=utf-8"));
    server.Get("/live.js", content(script, "text/javascript; charset=utf-8"));
    server.Get("/live.css", content(style, "text/css; charset=utf-8"));
    server.Get("/events",
               [this](const httplib::Request&, httplib::Response& res) { serve_events(res); });
    // Every other path (and every other method) is not found: no file is served by its path.
    server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (res.status == 404) res.set_content("not found\n", "text/plain");
    });
  }
};

LiveServer::LiveServer(const ServeAddress& address, const LiveServerLimits& limits)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.address = address;
  s.limits = limits;
  s.page = page_file("live.html");
  s.script = page_file("live.js");
  s.style = page_file("live.css");
  s.add_routes();
  // The event streams each hold a thread while open; four more serve the page and its files.
  const std::size_t threads = static_cast<std::size_t>(limits.max_streams) + 4;
  s.server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  const auto timeout_us = static_cast<long>(limits.write_timeout_s * 1e6);
  s.server.set_write_timeout(timeout_us / 1000000, timeout_us % 1000000);
  s.server.set_read_timeout(2, 0);
  s.server.set_keep_alive_timeout(2);
  s.server.set_payload_max_length(64 * 1024);
  // SO_REUSEADDR only (a port left in TIME_WAIT by an earlier run binds again). httplib's
  // default adds SO_REUSEPORT, which would let two runs share a port in use.
  s.server.set_socket_options([](socket_t sock) {
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  errno = 0;
  if (!s.server.bind_to_port(address.host, address.port)) {
    const int e = errno;
    throw FieldError("serve_address",
                     "cannot listen on " + address.host + ":" + std::to_string(address.port) +
                         ": " + (e != 0 ? std::strerror(e) : "the address cannot be bound"));
  }
  s.distributor = std::thread([&s] { s.distribute(); });
  s.listener = std::thread([&s] {
    s.server.listen_after_bind();
    s.listened = true;
  });
  // Until it runs, httplib's stop() would not end it (and the destructor would wait forever).
  while (!s.server.is_running() && !s.listened)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

LiveServer::~LiveServer() {
  Impl& s = *impl_;
  {
    const std::lock_guard<std::mutex> lock(s.pending_mutex);
    s.stopping = true;
  }
  s.pending_cv.notify_one();
  s.distributor.join();
  const auto deadline = std::chrono::steady_clock::now() + kDrainTime;
  while (s.streams.load() > 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  s.server.stop();
  s.listener.join();
}

void LiveServer::publish(std::string record) {
  Impl& s = *impl_;
  {
    const std::lock_guard<std::mutex> lock(s.pending_mutex);
    if (s.pending.size() >= s.limits.max_pending_records) {
      s.dropped.fetch_add(1);
      return;
    }
    s.pending.push_back(std::move(record));
  }
  s.pending_cv.notify_one();
}

std::size_t LiveServer::dropped() const { return impl_->dropped.load(); }

std::string LiveServer::url() const {
  return "http://" + impl_->address.host + ":" + std::to_string(impl_->address.port) + "/";
}

}  // namespace foresight
