#include "sonar/perception/http_transport.hpp"

#include <regex>
#include <thread>

#include "sonar/core/error.hpp"

// Last: a system header it pulls in defines a macro `res` that breaks Eigen's headers.
#include <httplib.h>

namespace sonar::perception {

namespace {

void setTimeouts(httplib::Client& client, int timeout_ms) {
  const time_t sec = timeout_ms / 1000, usec = (timeout_ms % 1000) * 1000;
  client.set_connection_timeout(sec, usec);
  client.set_read_timeout(sec, usec);
  client.set_write_timeout(sec, usec);
}

bool retryableStatus(int status) { return status >= 500 || status == 429; }

}  // namespace

ServiceUrl parseServiceUrl(const std::string& url, const std::string& source) {
  static const std::regex pattern(
      R"(^(https?://(?:[A-Za-z0-9.-]+|\[[0-9A-Fa-f:.]+\])(?::([0-9]{1,5}))?)(/[^\s?#]*)?$)");
  std::smatch m;
  const bool port_ok = std::regex_match(url, m, pattern) &&
                       (!m[2].matched || (std::stoi(m[2]) >= 1 && std::stoi(m[2]) <= 65535));
  if (!port_ok)
    throw core::InputError(source, "", "expected http://HOST:PORT[/PATH], got '" + url + "'");
  ServiceUrl out{m[1], m[3].matched ? std::string(m[3]) : std::string()};
  while (!out.path_prefix.empty() && out.path_prefix.back() == '/') out.path_prefix.pop_back();
  return out;
}

HttpTransport::HttpTransport(const ServiceConfig& config)
    : config_(config),
      url_(parseServiceUrl(config.url, "perception url")),
      client_(std::make_unique<httplib::Client>(url_.scheme_host_port)) {
  setTimeouts(*client_, config_.timeout_ms);
  client_->set_keep_alive(true);
  client_->set_tcp_nodelay(true);  // no Nagle stalls between request chunks
}

HttpTransport::~HttpTransport() = default;

HttpReply HttpTransport::attempt(const std::string& path, const std::string& body) {
  const auto t0 = Clock::now();
  const httplib::Result res =
      client_->Post((url_.path_prefix + path).c_str(), body, "application/json");
  HttpReply reply;
  if (!res) {
    const double elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    const bool timed_out =
        res.error() == httplib::Error::ConnectionTimeout || elapsed_ms >= 0.9 * config_.timeout_ms;
    reply.status =
        timed_out ? core::PerceptionStatus::kTimeout : core::PerceptionStatus::kUnavailable;
    reply.error = config_.url + path + ": " + httplib::to_string(res.error());
    return reply;
  }
  if (res->status != 200) {
    reply.status = retryableStatus(res->status) ? core::PerceptionStatus::kUnavailable
                                                : core::PerceptionStatus::kBadResponse;
    reply.error = config_.url + path + ": HTTP " + std::to_string(res->status);
    return reply;
  }
  reply.body = std::move(res->body);
  return reply;
}

HttpReply HttpTransport::post(const std::string& path, const std::string& body) {
  if (Clock::now() < down_until_) {
    return {core::PerceptionStatus::kUnavailable, "",
            config_.url + ": skipped, the service failed recently"};
  }
  HttpReply reply;
  for (int k = 0; k <= config_.retries; ++k) {
    if (k > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(config_.backoff_ms << (k - 1)));
    reply = attempt(path, body);
    // A reply the service meant (200 or a 4xx) is final; only transport trouble is retried.
    if (reply.status == core::PerceptionStatus::kOk ||
        reply.status == core::PerceptionStatus::kBadResponse)
      return reply;
  }
  ++failed_calls_;
  down_until_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(config_.retry_after_s));
  return reply;
}

}  // namespace sonar::perception
