#include "options.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "hrik/loader/text_file.h"

namespace hrik::tools {

bool parseNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> items;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = s.find(',', begin);
    items.push_back(s.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (comma == std::string::npos) return items;
    begin = comma + 1;
  }
}

bool parseNumberList(const std::string& s, std::vector<double>* out) {
  out->clear();
  for (const std::string& item : splitList(s)) {
    double v;
    if (!parseNumber(item, &v)) return false;
    out->push_back(v);
  }
  return true;
}

bool parseInteger(const std::string& s, std::int64_t* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || errno == ERANGE) return false;
  *out = v;
  return true;
}

Options::Options(const char* tool, std::string usage) : tool_(tool), usage_(std::move(usage)) {}

Options::Option& Options::add(const char* name, bool takes_value,
                              std::function<bool(const std::string&, std::string*)> read) {
  options_.push_back({name, takes_value, std::move(read)});
  return options_.back();
}

void Options::flag(const char* name, bool* out) {
  add(name, false, [out](const std::string&, std::string*) {
    *out = true;
    return true;
  });
}

void Options::text(const char* name, std::string* out) {
  add(name, true, [out](const std::string& v, std::string*) {
    *out = v;
    return true;
  });
}

void Options::number(const char* name, double* out, double lo, double hi) {
  add(name, true, [=](const std::string& v, std::string* error) {
    double d;
    if (!parseNumber(v, &d) || !(d >= lo && d <= hi)) {
      char range[96];
      std::snprintf(range, sizeof range, "a number in [%g, %g]", lo, hi);
      *error = range;
      return false;
    }
    *out = d;
    return true;
  });
}

void Options::integer(const char* name, std::int64_t* out, std::int64_t lo, std::int64_t hi) {
  add(name, true, [=](const std::string& v, std::string* error) {
    std::int64_t n;
    if (!parseInteger(v, &n) || n < lo || n > hi) {
      *error = "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
      return false;
    }
    *out = n;
    return true;
  });
}

void Options::integer(const char* name, int* out, int lo, int hi) {
  add(name, true, [=](const std::string& v, std::string* error) {
    std::int64_t n;
    if (!parseInteger(v, &n) || n < lo || n > hi) {
      *error = "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
      return false;
    }
    *out = static_cast<int>(n);
    return true;
  });
}

void Options::unsignedInteger(const char* name, std::uint64_t* out) {
  add(name, true, [=](const std::string& v, std::string* error) {
    char* end = nullptr;
    errno = 0;
    const unsigned long long n = v.empty() || v[0] == '-' || v[0] == '+' ? 0 : std::strtoull(v.c_str(), &end, 10);
    if (end == nullptr || end == v.c_str() || *end != '\0' || errno == ERANGE) {
      *error = "a non-negative 64-bit whole number";
      return false;
    }
    *out = n;
    return true;
  });
}

void Options::custom(const char* name, std::function<bool(const std::string& value, std::string* error)> read) {
  add(name, true, std::move(read));
}

void Options::optionsFile(const char* name) {
  options_file_ = name;
  add(name, true, [](const std::string&, std::string*) { return true; });  // read before the command line
}

Options::Option* Options::find(const std::string& name) {
  for (Option& c : options_)
    if (c.name == name) return &c;
  return nullptr;
}

const char* Options::optionsFilePath(int argc, char** argv) {
  const char* path = nullptr;
  // Walks the command line as parse() does, so an option's value is never
  // taken for an option; stops where parse() will fail.
  for (int i = 1; i < argc; ++i) {
    const Option* o = find(argv[i]);
    if (o == nullptr) break;
    if (!o->takes_value) continue;
    if (i + 1 >= argc) break;
    if (o->name == options_file_) path = argv[i + 1];
    ++i;
  }
  return path;
}

void Options::applyOptionsFile(const std::string& path) {
  std::string text;
  LoadError error;
  if (!loader::readTextFile(path, "options file", &text, &error)) fail(error.what());
  const std::string shown = loader::printablePath(path);
  std::vector<std::pair<std::string, int>> seen;  // option, line
  const auto trim = [](const std::string& s) {
    const std::size_t b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return std::string();
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
  };
  int line_number = 0;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = trim(text.substr(start, end - start));
    start = end + 1;
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    const std::size_t eq = line.find('=');
    const std::string name = trim(line.substr(0, eq));
    const bool has_value = eq != std::string::npos;
    const std::string value = has_value ? trim(line.substr(eq + 1)) : std::string();
    const auto failHere = [&](const std::string& what) {
      LoadError e{shown, "line " + std::to_string(line_number) + " (" + (name.empty() ? "no name" : name) + ")", what};
      fail(e.what());
    };
    Option* o = name.empty() || name[0] == '-' ? nullptr : find("--" + name);
    if (o == nullptr || o->name == options_file_)
      failHere("not an option of " + tool_ + " (one option a line: name = value, without the dashes)");
    for (const auto& s : seen)
      if (s.first == name) failHere("given twice, first on line " + std::to_string(s.second));
    seen.emplace_back(name, line_number);
    if (o->takes_value && !has_value) failHere("needs a value (" + name + " = value)");
    if (!o->takes_value && has_value) failHere("a flag: takes no value (the name alone sets it)");
    std::string expected;
    if (!o->read(value, &expected)) failHere("'" + value + "' is not " + expected);
    o->given = true;
  }
}

void Options::fail(const std::string& message) const {
  std::fprintf(stderr, "%s: %s\n(%s --help lists the options)\n", tool_.c_str(), message.c_str(), tool_.c_str());
  std::exit(2);
}

void Options::parse(int argc, char** argv) {
  if (!options_file_.empty())
    if (const char* path = optionsFilePath(argc, argv)) applyOptionsFile(path);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(usage_.c_str(), stdout);
      std::exit(0);
    }
    Option* o = nullptr;
    for (Option& c : options_)
      if (c.name == a) o = &c;
    if (o == nullptr) fail("unknown option '" + a + "'");
    std::string value;
    if (o->takes_value) {
      if (i + 1 >= argc) fail(a + " needs a value");
      value = argv[++i];
    }
    std::string expected;
    if (!o->read(value, &expected)) fail(a + ": '" + value + "' is not " + expected);
    o->given = true;
  }
}

bool Options::given(const char* name) const {
  for (const Option& c : options_)
    if (c.name == name) return c.given;
  return false;
}

}  // namespace hrik::tools
