#include "cli/args.h"

#include <CLI/CLI.hpp>

#include <deque>
#include <memory>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr const char* kExitStatus =
    "exit status: 0 success, 1 verification failed, 2 bad input, 3 singular geometry, 4 internal error, "
    "5 an output could not be written";

// A CLI11 app for the command; its options write into `strings`, `lists` and `flags`.
struct Parser {
  CLI::App app;
  std::map<std::string, std::string> strings;
  std::map<std::string, std::vector<std::string>> lists;
  std::deque<bool> flag_storage;
  std::map<std::string, CLI::Option*> options;
  std::map<std::string, bool*> flags;

  explicit Parser(const CommandSpec& spec)
      : app(spec.usage.empty() ? spec.summary : spec.summary + "\nusage: isu " + spec.name + " " + spec.usage, "isu " + spec.name) {
    app.set_help_flag("--help,-h", "print this help (every option, its unit and its default) and exit");
    app.allow_extras(true);  // unknown options are ours to report, with a suggestion
    app.footer(kExitStatus);
    for (const auto& o : spec.options) {
      const std::string flag = "--" + o.name;
      if (o.value.empty()) {
        flag_storage.push_back(false);
        bool* b = &flag_storage.back();
        options[o.name] = app.add_flag(flag, *b, o.help);
        flags[o.name] = b;
      } else if (o.repeatable) {
        options[o.name] = app.add_option(flag, lists[o.name], o.help)
                              ->type_name(o.value)
                              ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
                              ->allow_extra_args(false);
      } else {
        options[o.name] = app.add_option(flag, strings[o.name], o.help)->type_name(o.value)->multi_option_policy(
            CLI::MultiOptionPolicy::TakeLast);
      }
    }
  }
};

}  // namespace

std::string command_help(const CommandSpec& spec) { return Parser(spec).app.help(); }

Args::Args(int argc, char** argv, const CommandSpec& spec) {
  Parser p(spec);
  std::vector<std::string> words;
  for (int i = argc - 1; i >= 2; --i) words.emplace_back(argv[i]);  // CLI11 takes them in reverse
  try {
    p.app.parse(words);
  } catch (const CLI::CallForHelp&) {
    std::fputs(p.app.help().c_str(), stdout);
    throw HelpShown{};
  } catch (const CLI::ParseError& e) {
    // "--out: 1 required FILE|- missing" and the like: one line, naming the option.
    throw InputError("", e.what());
  }
  const std::vector<std::string> extra = p.app.remaining();
  if (!extra.empty()) {
    const std::string& a = extra.front();
    if (a.rfind("--", 0) != 0) throw InputError(excerpt(a), "unexpected argument; options start with --; see isu " + spec.name + " --help");
    std::vector<std::string> all;
    for (const auto& o : spec.options) all.push_back("--" + o.name);
    std::string allowed;
    for (const auto& o : all) allowed += (allowed.empty() ? "" : ", ") + o;
    const std::string name = a.substr(0, a.find('='));
    const std::string guess = did_you_mean(name, all);
    throw InputError(excerpt(name), "unknown option" + (guess.empty() ? std::string() : " (did you mean " + guess + "?)") +
                                        "; allowed: " + allowed);
  }
  for (const auto& [name, option] : p.options) {
    if (option->count() == 0) continue;
    if (auto f = p.flags.find(name); f != p.flags.end()) {
      if (*f->second) flags_[name] = true;
    } else if (auto l = p.lists.find(name); l != p.lists.end()) {
      values_[name] = l->second;
    } else {
      values_[name] = {p.strings.at(name)};
    }
  }
}

std::string Args::value(const std::string& name) const { return values_.at(name).back(); }

std::string Args::value_or(const std::string& name, const std::string& fallback) const {
  return has(name) ? value(name) : fallback;
}

std::vector<std::string> Args::values(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

double parse_number(const std::string& text, const std::string& option) {
  if (const auto v = parse_decimal(text)) return *v;
  throw InputError(option, "\"" + excerpt(text) + "\" is not a number; allowed: a finite decimal number such as 45, -1.5 or 2e-3 "
                                                  "(no hexadecimal, no unit, no trailing text)");
}

double parse_number_or_quantity(const std::string& text, Dimension d, double bare_unit_si, const std::string& option,
                                const std::string& examples) {
  if (const auto v = parse_decimal(text)) return *v * bare_unit_si;
  // "0x2d" is not 0 of the unit "x2d": a number whose prefix runs into a hexadecimal mark is none.
  const std::size_t n = decimal_prefix_length(text);
  if (n == 0 || (n < text.size() && (text[n] == 'x' || text[n] == 'X')))
    throw InputError(option, "\"" + excerpt(text) + "\" is not a number; allowed: a number, bare or with its unit (" + examples + ")");
  return parse_quantity(text, d, option, examples);
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto c = s.find(',', start);
    out.push_back(s.substr(start, c == std::string::npos ? std::string::npos : c - start));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return out;
}

}  // namespace isu
