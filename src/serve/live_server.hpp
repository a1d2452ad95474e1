#pragma once
// The live page of a followed run (`detect --follow --serve HOST:PORT`): a small HTTP server
// (cpp-httplib, kept in live_server.cpp) serving the page and a Server-Sent Events stream of the
// run's records. A front end's component of its own (layer `serve`, under cli and python), so
// that the command stays flags in, one call, formatting out; it speaks fields
// (FieldError serve_address), not flags.
#include <cstddef>
#include <memory>
#include <string>

namespace foresight {

/// Where the server listens: a numeric IPv4 address (or "localhost") and a port.
struct ServeAddress {
  std::string host;  ///< e.g. "127.0.0.1"
  int port = 0;      ///< 1 to 65535
};

/// Parses an address, strictly: "HOST:PORT" with HOST a dotted IPv4 address (four numbers
/// 0-255) or "localhost", PORT a decimal number 1-65535 (no sign, no spaces, no leading zero);
/// ":PORT" means 127.0.0.1. Throws FieldError (serve_address) otherwise.
ServeAddress parse_serve_address(const std::string& text);

/// The bounds of a live server.
struct LiveServerLimits {
  int max_streams = 8;                       ///< event streams open at once; more get 503
  std::size_t max_pending_records = 4096;    ///< hand-over queue; records beyond it are dropped
  std::size_t max_batch_bytes = 256 * 1024;  ///< written to one client at a time
  double write_timeout_s = 2.0;  ///< a client that reads nothing for this long is closed
};

/// An HTTP server on its own threads: `/` the page (share/foresight/web/live.html), `/live.js`
/// and `/live.css` (read into memory at start), `/events` the records published so far, then
/// each new one, as Server-Sent Events (one `data:` line a record). Every other path gets 404;
/// no file is read after the start. Each client reads the run's history at its own pace from
/// one shared list (the only copy of the records: a client costs a cursor and one batch), and
/// a client whose socket accepts nothing for `write_timeout_s` is closed.
class LiveServer {
 public:
  /// Reads the page's files and binds `address`; throws InputError naming the file when a file
  /// is missing, FieldError (serve_address) when the address cannot be bound (a port in use, an
  /// address not on this machine).
  explicit LiveServer(const ServeAddress& address, const LiveServerLimits& limits = {});
  /// Stops serving: clients get every record published before, for up to 1 s, then are closed.
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  /// Hands one record (a JSON object on one line) to the server. Never waits on clients: the
  /// record goes into a bounded queue that the server's own thread empties; when the queue is
  /// full the record is dropped from the page (and counted: dropped()).
  void publish(std::string record);

  /// Records dropped because the hand-over queue was full.
  std::size_t dropped() const;

  /// The page's address, e.g. "http://127.0.0.1:8080/".
  std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace foresight
