#pragma once
// Headless Chromium, started once and early, that prints a page to PDF (isu report --pdf).
// It is driven through its DevTools pipe (--remote-debugging-pipe: commands on its descriptor 3,
// answers on 4, each a JSON message ended by a NUL byte): the browser starts while isu computes
// the report, and printing the finished page then costs only the page's own time. The page's
// CSS @page rules give the paper, the margins and the page numbers (preferCSSPageSize).
// Chromium runs under a keeper (reports/child_process.h): when the printer is destroyed, every
// process Chromium started has ended.
#include <memory>
#include <string>

#include "reports/child_process.h"

namespace isu {

class ChromiumPrinter {
 public:
  // Starts `chromium` with a throwaway profile in `profile_dir`, its output to `log_path`.
  ChromiumPrinter(const std::string& chromium, const std::string& profile_dir, const std::string& log_path);
  ChromiumPrinter(const ChromiumPrinter&) = delete;
  ChromiumPrinter& operator=(const ChromiumPrinter&) = delete;
  ~ChromiumPrinter();  // closes the browser and waits for every process it started
  // Prints the HTML file `html_path` to `pdf_path`. std::runtime_error naming what Chromium said
  // (its log) when it cannot, or when it has not answered within `timeout_s`.
  void print(const std::string& html_path, const std::string& pdf_path, double timeout_s = 120.0);

 private:
  // Sends a command; its id, for await().
  int send(const std::string& method, const std::string& params_json, const std::string& session = "");
  std::string await(int id, double timeout_s);
  std::string log_path_;
  int to_chromium_ = -1, from_chromium_ = -1;
  int next_id_ = 1;
  int create_target_ = 0;  // the id of the constructor's Target.createTarget
  std::string buffer_;  // answers read but not yet taken
  std::unique_ptr<ChildProcess> process_;
};

}  // namespace isu
