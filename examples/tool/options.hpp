// Command-line parsing for the tristereo tool: --name value pairs and flags, nothing clever.
#pragma once

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace tristereo {
namespace tool {

// Thrown-free error reporting: parse functions return false and fill `error`.
class arguments {
 public:
  // valued: options that take a value; flags: options that do not.
  bool parse(const std::vector<std::string>& args, const std::set<std::string>& valued,
             const std::set<std::string>& flags, std::string& error) {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (valued.count(a)) {
        if (i + 1 >= args.size()) {
          error = "option " + a + " needs a value";
          return false;
        }
        if (values_.count(a)) {
          error = "option " + a + " given twice";
          return false;
        }
        values_[a] = args[++i];
      } else if (flags.count(a)) {
        flags_.insert(a);
      } else {
        error = (a.size() > 1 && a[0] == '-' ? "unknown option " : "unexpected argument ") + a;
        return false;
      }
    }
    return true;
  }

  bool has(const std::string& name) const { return values_.count(name) || flags_.count(name); }
  std::string get(const std::string& name, const std::string& fallback = std::string()) const {
    auto it = values_.find(name);
    return it == values_.end() ? fallback : it->second;
  }

  // Integer in [lo, hi]; fills error on a malformed or out-of-range value.
  bool get_int(const std::string& name, long lo, long hi, long& value, std::string& error) const {
    auto it = values_.find(name);
    if (it == values_.end()) return true;
    const char* s = it->second.c_str();
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0') {
      error = "option " + name + " needs an integer, got '" + it->second + "'";
      return false;
    }
    if (v < lo || v > hi) {
      error = "option " + name + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + it->second;
      return false;
    }
    value = v;
    return true;
  }
  bool get_int(const std::string& name, int lo, int hi, int& value, std::string& error) const {
    long v = value;
    if (!get_int(name, lo, hi, v, error)) return false;
    value = static_cast<int>(v);
    return true;
  }
  bool get_double(const std::string& name, double lo, double hi, double& value, std::string& error) const {
    auto it = values_.find(name);
    if (it == values_.end()) return true;
    const char* s = it->second.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !(v >= lo && v <= hi)) {
      char range[96];
      std::snprintf(range, sizeof range, "[%g, %g]", lo, hi);
      error = "option " + name + " must be a number in " + range + ", got '" + it->second + "'";
      return false;
    }
    value = v;
    return true;
  }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

}  // namespace tool
}  // namespace tristereo
