#pragma once
// The command line of every hrik tool: `--name value` options and `--flag`s
// declared with where their value goes and the range it must be in. Any
// error (an unknown option, a missing value, a value that is not a number
// in range, or not a whole number) is a message naming the option and its
// value, and exit code 2; --help (or -h) prints the tool's usage and exits 0.
// An options file (optionsFile) gives the same options from a file, for a
// service's configuration. Start-up only (it allocates); no exceptions.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hrik::tools {

class Options {
 public:
  // `usage`: the text --help prints (and errors point to).
  Options(const char* tool, std::string usage);

  void flag(const char* name, bool* out);
  void text(const char* name, std::string* out);
  void number(const char* name, double* out, double lo, double hi);
  // Whole numbers only ("1e3", "2.5" and "" are errors), in [lo, hi].
  void integer(const char* name, std::int64_t* out, std::int64_t lo, std::int64_t hi);
  void integer(const char* name, int* out, int lo, int hi);
  void unsignedInteger(const char* name, std::uint64_t* out);
  // Anything else: `read` returns false and sets *error to say why.
  void custom(const char* name, std::function<bool(const std::string& value, std::string* error)> read);
  // `name FILE`: a file of these same options, one a line, without the dashes:
  // `name = value`, or `name` alone for a flag; blank lines and lines starting
  // with '#' are skipped. The file is applied before the command line wherever
  // `name` stands on it, so the command line overrides the file. The file
  // passes the start-up file checks (hrik/loader/text_file.h); an error in it
  // names the file, the line and the option, exit code 2. An option given
  // twice in the file is an error.
  void optionsFile(const char* name);

  // Parses argv[1..argc); on an error prints it and exits 2.
  void parse(int argc, char** argv);
  // Whether the option was given (after parse).
  bool given(const char* name) const;

  // Prints "tool: message" and the usage hint, exits 2: for errors found
  // after parsing (options that do not go together).
  [[noreturn]] void fail(const std::string& message) const;

 private:
  struct Option {
    std::string name;
    bool takes_value;
    std::function<bool(const std::string&, std::string*)> read;
    bool given = false;
  };
  Option& add(const char* name, bool takes_value, std::function<bool(const std::string&, std::string*)> read);
  Option* find(const std::string& name);
  // The options file named on the command line, if any (the last one given).
  const char* optionsFilePath(int argc, char** argv);
  void applyOptionsFile(const std::string& path);

  std::string tool_, usage_;
  std::string options_file_;  // the option that names an options file; empty: none
  std::vector<Option> options_;
};

// The number in `s` (all of it, finite), for option values and file fields.
bool parseNumber(const std::string& s, double* out);
// The whole number in `s` (all of it, in range), decimal.
bool parseInteger(const std::string& s, std::int64_t* out);
// The items of the comma-separated list `s`, empty ones included ("" is one
// empty item, "1," two): the one list syntax of every option that takes one.
std::vector<std::string> splitList(const std::string& s);
// The comma-separated numbers in `s` ("0.5,1,2"), each as parseNumber reads
// it, into out; false for an empty list or item, or one that is no number.
bool parseNumberList(const std::string& s, std::vector<double>* out);

}  // namespace hrik::tools
