#include "hrik/loader/text_file.h"

#include "load_error_sink.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace hrik::loader {

namespace {

// Length of the UTF-8 sequence at s[i] (1-4), or 0 if it is not one
// (overlong forms, surrogates and code points above U+10FFFF included).
int utf8Length(const std::string& s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  int n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (int k = 1; k < n; ++k)
    if ((b(i + k) & 0xC0) != 0x80) return 0;
  if (c == 0xE0 && b(i + 1) < 0xA0) return 0;   // overlong
  if (c == 0xED && b(i + 1) > 0x9F) return 0;   // surrogates
  if (c == 0xF0 && b(i + 1) < 0x90) return 0;   // overlong
  if (c == 0xF4 && b(i + 1) > 0x8F) return 0;   // above U+10FFFF
  return n;
}

bool validUtf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const int n = utf8Length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string errnoText(int e) { return std::strerror(e); }

}  // namespace

std::size_t firstNonText(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const int n = utf8Length(s, i);
    if (n == 0 || s[i] == '\0') return i;
    i += n;
  }
  return std::string::npos;
}

std::string printablePath(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size();) {
    const int n = utf8Length(path, i);
    if (n > 0 && static_cast<unsigned char>(path[i]) >= 0x20) {
      out.append(path, i, n);
      i += n;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned char>(path[i]));
      out += hex;
      ++i;
    }
  }
  return out;
}

namespace {

// Opens path for reading and checks what it is; the descriptor is the
// caller's on success.
bool openChecked(const std::string& path, const char* kind, std::int64_t max_bytes, ErrorSink& sink, int* fd_out,
                 std::int64_t* size) {
  const std::string shown = printablePath(path);
  const std::string cannot = std::string("cannot open the ") + kind;
  if (path.empty()) return sink.fail("(empty path)", "file", cannot + ": the path is empty");
  if (!validUtf8(path)) return sink.fail(shown, "file", "the path is not valid UTF-8 (shown with \\x escapes)");
  // Opened first and checked through the descriptor: what is checked is what is read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return sink.fail(shown, "file", cannot + ": " + errnoText(errno));
  struct stat st{};
  std::string problem;
  if (::fstat(fd, &st) != 0) problem = cannot + ": " + errnoText(errno);
  else if (S_ISDIR(st.st_mode)) problem = std::string("is a directory, not a ") + kind;
  else if (!S_ISREG(st.st_mode)) problem = std::string("is not a regular file (a ") + kind + " must be one)";
  else if (st.st_size == 0) problem = std::string("the ") + kind + " is empty (0 bytes)";
  else if (st.st_size > max_bytes)
    problem = std::string("the ") + kind + " is " + std::to_string(st.st_size) + " bytes, more than the limit of " +
              std::to_string(max_bytes);
  if (!problem.empty()) {
    ::close(fd);
    return sink.fail(shown, "file", problem);
  }
  *fd_out = fd;
  *size = st.st_size;
  return true;
}

}  // namespace

namespace {

bool checkInputFile(const std::string& path, const char* kind, std::int64_t max_bytes, ErrorSink& sink) {
  int fd = -1;
  std::int64_t size = 0;
  if (!openChecked(path, kind, max_bytes, sink, &fd, &size)) return false;
  ::close(fd);
  return true;
}

bool readTextFile(const std::string& path, const char* kind, std::string* text, ErrorSink& sink) {
  int fd = -1;
  std::int64_t size = 0;
  if (!openChecked(path, kind, kMaxTextFileBytes, sink, &fd, &size)) return false;
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  text->assign(static_cast<std::size_t>(size), '\0');
  std::size_t got = 0;
  while (got < text->size()) {
    const ssize_t n = ::read(fd, &(*text)[got], text->size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      return sink.fail(printablePath(path), "file", std::string("read error in the ") + kind + ": " + errnoText(errno));
    if (n == 0) break;  // shrank while reading
    got += static_cast<std::size_t>(n);
  }
  text->resize(got);
  if (text->empty()) return sink.fail(printablePath(path), "file", std::string("the ") + kind + " is empty (0 bytes)");
  return true;
}

}  // namespace

bool checkInputFile(const std::string& path, const char* kind, std::int64_t max_bytes, LoadError* error) {
  ErrorSink sink;
  if (checkInputFile(path, kind, max_bytes, sink)) return true;
  *error = sink.error;
  return false;
}

bool readTextFile(const std::string& path, const char* kind, std::string* text, LoadError* error) {
  ErrorSink sink;
  if (readTextFile(path, kind, text, sink)) return true;
  *error = sink.error;
  return false;
}

}  // namespace hrik::loader
