// rockcut: where an output came from (program, version, git hash, build, host, date).
#include "io/provenance.hpp"

#include <unistd.h>

#include <ctime>

#include "io/h5file.hpp"

#ifndef ROCKCUT_VERSION
#define ROCKCUT_VERSION "unknown"
#endif
#ifndef ROCKCUT_GIT_HASH
#define ROCKCUT_GIT_HASH "unknown"
#endif

namespace rockcut {

namespace {

std::string compiler() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("gcc ") + __VERSION__;
#else
  return "unknown";
#endif
}

std::string build_type() {
#if defined(NDEBUG)
  std::string t = "release";
#else
  std::string t = "debug";
#endif
#if defined(ROCKCUT_VALIDATE)
  t += "+validate";
#endif
#if defined(__SANITIZE_ADDRESS__)
  t += "+asan";
#endif
  return t;
}

std::string host() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

std::string utc_now_iso8601() {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json provenance(const std::string& program) {
  return {{"program", program},           {"version", ROCKCUT_VERSION},
          {"git_hash", ROCKCUT_GIT_HASH}, {"build_type", build_type()},
          {"compiler", compiler()},       {"host", host()},
          {"date_utc", utc_now_iso8601()}};
}

void write_provenance_attrs(h5::File& file, const std::string& obj, const nlohmann::json& prov) {
  for (auto it = prov.begin(); it != prov.end(); ++it)
    file.set_attr(obj, it.key(), it->is_string() ? it->get<std::string>() : it->dump());
}

}  // namespace rockcut
