// rockcut: reading an input file whole, checked first.
#include "io/read_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace rockcut {

namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& what, const std::string& why) {
  throw InputFileError("'" + path + "': " + what + ": " + why);
}

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "is a directory";
  if (S_ISCHR(m)) return "is a character device";
  if (S_ISBLK(m)) return "is a block device";
  if (S_ISFIFO(m)) return "is a pipe (FIFO)";
  if (S_ISSOCK(m)) return "is a socket";
  return "is not a regular file";
}

// Closes the descriptor on every way out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_input_file(const std::string& path, size_t max_bytes, const std::string& what) {
  if (path.empty()) refuse(path, what, "no file name given");
  // O_NONBLOCK: opening a FIFO must not wait for a writer before the type is checked.
  Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK)};
  if (f.fd < 0) refuse(path, what, std::string("cannot open: ") + std::strerror(errno));
  struct stat st;
  if (::fstat(f.fd, &st) != 0)
    refuse(path, what, std::string("cannot stat: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) refuse(path, what, std::string(kind_of(st.st_mode)) + ", not a file");
  auto too_large = [&]() {
    refuse(path, what,
           "larger than " + std::to_string(max_bytes) + " bytes; not a " + what +
               " (or a damaged one)");
  };
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) too_large();
  std::string out;
  out.reserve(static_cast<size_t>(st.st_size));
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(f.fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      refuse(path, what, std::string("read error: ") + std::strerror(errno));
    }
    if (n == 0) break;
    if (out.size() + static_cast<size_t>(n) > max_bytes) too_large();
    out.append(buf, static_cast<size_t>(n));
  }
  return out;
}

std::string json_error_text(const std::exception& e) {
  std::string s = e.what();
  if (s.rfind("[json.exception.", 0) == 0 && s.find("] ") != std::string::npos)
    s = s.substr(s.find("] ") + 2);
  return s;
}

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  const std::string text = read_input_file(path, size_t{256} << 20, what);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    refuse(path, what, "not valid JSON: " + json_error_text(e));
  }
}

std::string strip_utf8_bom(const std::string& text) {
  return text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? text.substr(3) : text;
}

}  // namespace rockcut
