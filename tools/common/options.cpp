#include "options.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace hrik::tools {

bool parseNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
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

void Options::fail(const std::string& message) const {
  std::fprintf(stderr, "%s: %s\n(%s --help lists the options)\n", tool_.c_str(), message.c_str(), tool_.c_str());
  std::exit(2);
}

void Options::parse(int argc, char** argv) {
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
