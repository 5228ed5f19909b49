// Command-line parsing for the tristereo tool, on CLI11 (a dependency of the tool, never of the
// library). A command declares its options with their help, default and range; parse() checks
// every given value once, so the getters cannot fail. CLI11 stays out of this header: only
// options.cpp compiles it.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace tristereo {
namespace tool {

class arguments {
 public:
  // command: "match", "eval", ... (the help's title is "tristereo <command>")
  arguments(const std::string& command, const std::string& description);
  ~arguments();
  arguments(const arguments&) = delete;
  arguments& operator=(const arguments&) = delete;

  // value: the help's name for the value (FILE, N, ...); fallback: the default as the help
  // states it ("" for none).
  void add_text(const std::string& name, const std::string& value, const std::string& description,
                const std::string& fallback = "");
  // One of choices (compared as text; "4", "8" works for integers too).
  void add_choice(const std::string& name, const std::vector<std::string>& choices,
                  const std::string& description, const std::string& fallback);
  // An integer / a number in [lo, hi].
  void add_int(const std::string& name, long lo, long hi, const std::string& description,
               const std::string& fallback);
  void add_number(const std::string& name, double lo, double hi, const std::string& description,
                  const std::string& fallback);
  void add_flag(const std::string& name, const std::string& description);
  // Text after the option list (notes, examples).
  void set_footer(const std::string& text);
  // The help's heading for the options added from now on.
  void set_group(const std::string& heading) { group_ = heading; }

  // false: stop, with status 0 (the help was printed) or 2 (error holds one line for stderr).
  bool parse(const std::vector<std::string>& args, int& status, std::string& error);

  bool has(const std::string& name) const;
  std::string get(const std::string& name, const std::string& fallback = std::string()) const;
  long get_int(const std::string& name, long fallback) const;
  double get_double(const std::string& name, double fallback) const;

  // What --help says of each option, in declaration order (the Python module's docstrings).
  struct option_help {
    std::string name;     // "--p1"
    std::string text;     // description and range, without the default
    std::string choices;  // "5x5|7x7|9x7" for a choice, else empty
    std::string fallback;
  };
  std::vector<option_help> help() const;

 private:
  enum class kind { text, choice, integer, number, flag };
  struct spec {
    std::string name;
    kind type;
    std::vector<std::string> choices;
    double lo = 0, hi = 0;
    CLI::Option* option = nullptr;  // owned by app_
    option_help help;
  };
  const spec* find(const std::string& name) const;
  bool check(const spec& s, const std::string& value, std::string& error) const;
  std::string suggestion(const std::string& unknown) const;

  // value: the help's name for the value; text: the description with the range
  void add(spec s, const std::string& value, const std::string& text, const std::string& fallback);

  std::unique_ptr<CLI::App> app_;
  std::vector<spec> specs_;
  std::string group_ = "Options";
};

// The edit distance of a and b (insertions, deletions, substitutions, adjacent swaps).
int edit_distance(const std::string& a, const std::string& b);

}  // namespace tool
}  // namespace tristereo
