#include "reports/chromium_printer.h"

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <thread>
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "models/output_file.h"

namespace isu {
namespace {


std::string base64_decode(const std::string& in) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  out.reserve(in.size() / 4 * 3);
  unsigned acc = 0;
  int bits = 0;
  for (const char c : in) {
    const int v = value(c);
    if (v < 0) continue;  // '=' padding, line breaks
    acc = acc << 6 | unsigned(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += char(acc >> bits & 0xff);
    }
  }
  return out;
}

// An absolute path as a file: URL, every byte but the unreserved ones and '/' percent-encoded (a
// report folder may have spaces, '#' or '?' in its name).
std::string file_url(const std::string& path) {
  static const char* hex = "0123456789ABCDEF";
  std::string url = "file://";
  for (const unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      url += char(c);
    } else {
      url += '%';
      url += hex[c >> 4];
      url += hex[c & 15];
    }
  }
  return url;
}

}  // namespace

ChromiumPrinter::ChromiumPrinter(const std::string& chromium, const std::string& profile_dir, const std::string& log_path)
    : log_path_(log_path) {
  int commands[2], answers[2];
  if (pipe2(commands, O_CLOEXEC) != 0 || pipe2(answers, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("no pipe for headless Chromium: ") + std::strerror(errno));
  ChildRun run;
  run.argv = {chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
              "--disable-component-update", "--disable-sync", "--disable-breakpad", "--disable-crash-reporter",
              "--disable-extensions", "--user-data-dir=" + profile_dir, "--remote-debugging-pipe", "about:blank"};
  run.stdout_path = run.stderr_path = log_path;
  run.fds = {{3, commands[0]}, {4, answers[1]}};
  try {
    process_ = std::make_unique<ChildProcess>(run);
  } catch (...) {
    for (int fd : {commands[0], commands[1], answers[0], answers[1]}) close(fd);
    throw;
  }
  close(commands[0]);
  close(answers[1]);
  to_chromium_ = commands[1];
  from_chromium_ = answers[0];
  // Queued now; Chromium reads it when it is up, while isu computes the report.
  create_target_ = send("Target.createTarget", R"({"url":"about:blank"})");
}

ChromiumPrinter::~ChromiumPrinter() {
  if (to_chromium_ >= 0) {
    // A polite close first; the keeper ends whatever is left.
    const std::string close_msg = R"({"id":999999,"method":"Browser.close"})" + std::string(1, '\0');
    [[maybe_unused]] const ssize_t n = ::write(to_chromium_, close_msg.data(), close_msg.size());
    close(to_chromium_);
  }
  if (from_chromium_ >= 0) close(from_chromium_);
  // Chromium ends on Browser.close, or on its pipe's end; after 10 s it is killed.
  if (process_ && !process_->wait_for(10.0)) process_->terminate();
  if (process_) process_->wait();
}

int ChromiumPrinter::send(const std::string& method, const std::string& params_json, const std::string& session) {
  const int id = next_id_++;
  std::string msg = "{\"id\":" + std::to_string(id) + ",\"method\":\"" + method + "\"";
  if (!session.empty()) msg += ",\"sessionId\":\"" + session + "\"";
  if (!params_json.empty()) msg += ",\"params\":" + params_json;
  msg += "}";
  msg.push_back('\0');
  for (std::size_t done = 0; done < msg.size();) {
    const ssize_t n = ::write(to_chromium_, msg.data() + done, msg.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("headless Chromium stopped reading its commands: " + log_tail(log_path_, "Chromium"));
    done += std::size_t(n);
  }
  return id;
}

// The answer to command `id` (its JSON); the events and other answers before it are dropped.
std::string ChromiumPrinter::await(int id, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    for (std::size_t end; (end = buffer_.find('\0')) != std::string::npos;) {
      const std::string msg = buffer_.substr(0, end);
      buffer_.erase(0, end + 1);
      const auto j = nlohmann::json::parse(msg, nullptr, false);
      if (j.is_discarded()) continue;
      if (j.value("id", -1) == id) {
        if (j.contains("error")) throw std::runtime_error("headless Chromium refused: " + j["error"].dump());
        return msg;
      }
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()).count();
    if (left <= 0) throw std::runtime_error("headless Chromium did not answer within " + std::to_string(int(timeout_s)) + " s: " + log_tail(log_path_, "Chromium"));
    pollfd p{from_chromium_, POLLIN, 0};
    const int r = poll(&p, 1, int(std::min<long long>(left, 1000)));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    char buf[65536];
    const ssize_t n = ::read(from_chromium_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("headless Chromium ended before it printed the page: " + log_tail(log_path_, "Chromium"));
    buffer_.append(buf, std::size_t(n));
  }
}

void ChromiumPrinter::print(const std::string& html_path, const std::string& pdf_path, double timeout_s) {
  const auto target = nlohmann::json::parse(await(create_target_, timeout_s));
  const std::string target_id = target["result"]["targetId"].get<std::string>();
  const int attach = send("Target.attachToTarget", nlohmann::json{{"targetId", target_id}, {"flatten", true}}.dump());
  const std::string session = nlohmann::json::parse(await(attach, timeout_s))["result"]["sessionId"].get<std::string>();
  const std::string url = file_url(html_path);
  await(send("Page.navigate", nlohmann::json{{"url", url}}.dump(), session), timeout_s);
  // Loaded when the page itself says so: its document is the report's and complete (its embedded
  // charts decoded). Asked, not waited for as an event, so that about:blank's own load can never
  // be taken for it.
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const int asked = send("Runtime.evaluate",
                           R"({"expression":"location.protocol === 'file:' && document.readyState === 'complete'","returnByValue":true})", session);
    const auto state = nlohmann::json::parse(await(asked, timeout_s));
    if (state["result"]["result"].value("value", false)) break;
    if (std::chrono::steady_clock::now() > until)
      throw std::runtime_error("headless Chromium did not load the page within " + std::to_string(int(timeout_s)) + " s: " + log_tail(log_path_, "Chromium"));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const int printing = send("Page.printToPDF", R"({"preferCSSPageSize":true,"printBackground":true,"displayHeaderFooter":false})", session);
  const auto answer = nlohmann::json::parse(await(printing, timeout_s));
  const std::string pdf = base64_decode(answer["result"]["data"].get<std::string>());
  if (pdf.compare(0, 5, "%PDF-") != 0) throw std::runtime_error("headless Chromium printed no PDF: " + log_tail(log_path_, "Chromium"));
  write_output(pdf_path, pdf);
}

}  // namespace isu
