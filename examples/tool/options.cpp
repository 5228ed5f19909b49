#include "options.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <climits>
#include <cstdlib>

#include <CLI/CLI.hpp>

namespace tristereo {
namespace tool {

namespace {

std::string number_text(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// "a, b or c"
std::string or_list(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i)
    s += (i == 0 ? "" : i + 1 == items.size() ? " or " : ", ") + items[i];
  return s;
}

std::string with_default(const std::string& description, const std::string& range,
                         const std::string& fallback) {
  std::string s = description;
  if (!range.empty()) s += "; " + range;
  if (!fallback.empty()) s += "; default " + fallback;
  return s;
}

}  // namespace

int edit_distance(const std::string& a, const std::string& b) {
  // Damerau-Levenshtein (optimal string alignment): a swapped pair of letters costs 1.
  std::vector<std::vector<int>> d(a.size() + 1, std::vector<int>(b.size() + 1, 0));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

arguments::arguments(const std::string& command, const std::string& description)
    : app_(std::make_unique<CLI::App>(description, "tristereo " + command)) {
  app_->allow_extras();  // unknown arguments are reported by parse(), with a suggestion
  app_->get_formatter()->column_width(36);
}

arguments::~arguments() = default;

void arguments::add(spec s, const std::string& value, const std::string& text,
                    const std::string& fallback) {
  s.help = {s.name, text, s.type == kind::choice ? value : "", fallback};
  s.option->description(with_default(text, "", fallback));
  if (!value.empty()) s.option->option_text(value);
  s.option->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);  // parse() reports a repeat
  s.option->group(group_);
  specs_.push_back(std::move(s));
}

void arguments::add_text(const std::string& name, const std::string& value,
                         const std::string& description, const std::string& fallback) {
  add({name, kind::text, {}, 0, 0, app_->add_option(name), {}}, value, description, fallback);
}

void arguments::add_choice(const std::string& name, const std::vector<std::string>& choices,
                           const std::string& description, const std::string& fallback) {
  std::string value;
  for (const auto& c : choices) value += (value.empty() ? "" : "|") + c;
  add({name, kind::choice, choices, 0, 0, app_->add_option(name), {}}, value, description,
      fallback);
}

void arguments::add_int(const std::string& name, long lo, long hi, const std::string& description,
                        const std::string& fallback) {
  const std::string range =
      "[" + std::to_string(lo) + ", " + (hi == LONG_MAX ? "..." : std::to_string(hi)) + "]";
  add({name,
       kind::integer,
       {},
       static_cast<double>(lo),
       static_cast<double>(hi),
       app_->add_option(name),
       {}},
      "N", with_default(description, "integer in " + range, ""), fallback);
}

void arguments::add_number(const std::string& name, double lo, double hi,
                           const std::string& description, const std::string& fallback) {
  const std::string range = "in [" + number_text(lo) + ", " + number_text(hi) + "]";
  add({name, kind::number, {}, lo, hi, app_->add_option(name), {}}, "X",
      with_default(description, range, ""), fallback);
}

void arguments::add_flag(const std::string& name, const std::string& description) {
  add({name, kind::flag, {}, 0, 0, app_->add_flag(name), {}}, "", description, "");
}

std::vector<arguments::option_help> arguments::help() const {
  std::vector<option_help> out;
  for (const auto& s : specs_) out.push_back(s.help);
  return out;
}

void arguments::set_footer(const std::string& text) {
  app_->footer(text);
}

const arguments::spec* arguments::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

bool arguments::check(const spec& s, const std::string& value, std::string& error) const {
  if (s.type == kind::choice) {
    if (std::find(s.choices.begin(), s.choices.end(), value) != s.choices.end()) return true;
    error = s.name + " must be " + or_list(s.choices) + ", got '" + value + "'";
    return false;
  }
  const char* text = value.c_str();
  char* end = nullptr;
  errno = 0;
  if (s.type == kind::integer) {
    const long v = std::strtol(text, &end, 10);
    if (errno != 0 || end == text || *end != '\0') {
      error = "option " + s.name + " needs an integer, got '" + value + "'";
      return false;
    }
    if (v < s.lo || v > s.hi) {
      error = "option " + s.name + " must be in [" + std::to_string(static_cast<long>(s.lo)) +
              ", " + std::to_string(static_cast<long>(s.hi)) + "], got " + value;
      return false;
    }
  } else if (s.type == kind::number) {
    const double v = std::strtod(text, &end);
    if (errno != 0 || end == text || *end != '\0' || !(v >= s.lo && v <= s.hi)) {
      error = "option " + s.name + " must be a number in [" + number_text(s.lo) + ", " +
              number_text(s.hi) + "], got '" + value + "'";
      return false;
    }
  }
  return true;
}

std::string arguments::suggestion(const std::string& unknown) const {
  // Suggest only close names: within a third of the name's length, at most 3 edits.
  const int limit = std::max(1, std::min(3, static_cast<int>(unknown.size()) / 3));
  std::string best;
  int best_distance = limit + 1;
  for (const auto& s : specs_)
    if (const int d = edit_distance(unknown, s.name); d < best_distance) {
      best_distance = d;
      best = s.name;
    }
  if (best.empty() && edit_distance(unknown, "--help") <= limit) best = "--help";
  return best;
}

bool arguments::parse(const std::vector<std::string>& args, int& status, std::string& error) {
  status = 2;
  std::vector<std::string> reversed;  // CLI11 takes them last first
  for (auto it = args.rbegin(); it != args.rend(); ++it) {
    // CLI11 reads "-d=64" as the value "=64"; take it as "-d 64" like the long options' "--p1=24"
    const std::size_t equals = it->find('=');
    if (it->size() > 1 && (*it)[0] == '-' && (*it)[1] != '-' && equals != std::string::npos &&
        find(it->substr(0, equals))) {
      reversed.push_back(it->substr(equals + 1));
      reversed.push_back(it->substr(0, equals));
    } else {
      reversed.push_back(*it);
    }
  }
  try {
    app_->parse(reversed);
  } catch (const CLI::CallForHelp& e) {
    status = app_->exit(e);  // prints the help on stdout, returns 0
    return false;
  } catch (const CLI::ArgumentMismatch& e) {
    // "--left: 1 required TEXT missing": the option's name comes first
    const std::string what = e.what();
    error = "option " + what.substr(0, what.find(':')) + " needs a value";
    return false;
  } catch (const CLI::ParseError& e) {
    error = e.what();
    return false;
  }
  for (const auto& r : app_->remaining()) {
    if (r.size() > 1 && r[0] == '-') {
      const std::string name = r.substr(0, r.find('='));
      const std::string near = suggestion(name);
      error = "unknown option " + name + (near.empty() ? "" : " (did you mean " + near + "?)");
    } else {
      error = "unexpected argument " + r;
    }
    return false;
  }
  for (const auto& s : specs_) {
    if (s.type == kind::flag) continue;
    const auto& results = s.option->results();
    if (results.size() > 1) {
      error = "option " + s.name + " given twice";
      return false;
    }
    if (!results.empty() && !check(s, results.front(), error)) return false;
  }
  return true;
}

bool arguments::has(const std::string& name) const {
  const spec* s = find(name);
  return s != nullptr && s->option->count() > 0;
}

std::string arguments::get(const std::string& name, const std::string& fallback) const {
  const spec* s = find(name);
  return s == nullptr || s->type == kind::flag || s->option->results().empty()
             ? fallback
             : s->option->results().front();
}

long arguments::get_int(const std::string& name, long fallback) const {
  return has(name) ? std::strtol(get(name).c_str(), nullptr, 10) : fallback;
}

double arguments::get_double(const std::string& name, double fallback) const {
  return has(name) ? std::strtod(get(name).c_str(), nullptr) : fallback;
}

}  // namespace tool
}  // namespace tristereo
