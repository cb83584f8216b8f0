#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "sonar/core/detection.hpp"

namespace httplib {
class Client;
}

namespace sonar::perception {

/// Where a perception service is and how hard to try it (docs/perception-protocol.md, "Failure
/// handling").
struct ServiceConfig {
  std::string url;              ///< http://HOST:PORT or https://HOST:PORT, optional /PATH prefix.
  int timeout_ms = 5000;        ///< Bound on connecting and on each read and write of a request.
  int retries = 2;              ///< Extra attempts after a failed one (not after a bad reply).
  int backoff_ms = 100;         ///< Wait before retry k: backoff_ms · 2^(k−1).
  double retry_after_s = 10.0;  ///< After a failed call the service is skipped this long.
};

/// A URL split for the HTTP client: "http://host:port" and the path prefix ("" or "/x").
struct ServiceUrl {
  std::string scheme_host_port;
  std::string path_prefix;
};
/// Checks and splits a service URL; throws core::InputError naming `source` (a flag or
/// "file: key") when it is not http(s)://HOST[:PORT][/PATH].
ServiceUrl parseServiceUrl(const std::string& url, const std::string& source);

/// What one call to a service gave.
struct HttpReply {
  core::PerceptionStatus status = core::PerceptionStatus::kOk;
  std::string body;   ///< The response body when status is kOk.
  std::string error;  ///< Why not, when it is not.
};

/// JSON POSTs to one service with a per-request timeout, bounded retries with exponential
/// backoff, and a circuit breaker: after a call fails every attempt the service is reported
/// kUnavailable at once, without network traffic, until retry_after_s have passed or
/// resetBreaker() is called (the clients call it at each episode start), so a dead service
/// costs at most one full failed call (≤ (retries + 1) · timeout + backoffs) per service per
/// episode and per retry_after_s. Not thread-safe: one transport per agent.
class HttpTransport {
 public:
  explicit HttpTransport(const ServiceConfig& config);  ///< Throws InputError for a bad URL.
  ~HttpTransport();
  HttpTransport(const HttpTransport&) = delete;
  HttpTransport& operator=(const HttpTransport&) = delete;

  /// POSTs `body` (application/json) to path_prefix + path. Never throws. A connection error,
  /// timeout or 5xx/429 status is retried; any other non-200 status is kBadResponse at once.
  HttpReply post(const std::string& path, const std::string& body);
  /// Lets the next call reach the service again even if it failed recently.
  void resetBreaker() { down_until_ = {}; }
  /// Calls that needed the network and failed, since construction (for tests and logs).
  int failedCalls() const { return failed_calls_; }

 private:
  using Clock = std::chrono::steady_clock;
  HttpReply attempt(const std::string& path, const std::string& body);

  ServiceConfig config_;
  ServiceUrl url_;
  std::unique_ptr<httplib::Client> client_;
  Clock::time_point down_until_{};
  int failed_calls_ = 0;
};

}  // namespace sonar::perception
