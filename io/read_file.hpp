// rockcut: reading an input file whole, checked first: a regular file (not a folder, a
// device or a pipe) of at most a given size, read without trusting the size it reports.
#pragma once
#include <cstddef>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace rockcut {

// Thrown for a file that cannot be read as an input: the message names the file, what
// it was to be (e.g. "scene file") and why.
struct InputFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The bytes of path. Refuses a missing file, a folder, anything but a regular file, a
// file larger than max_bytes (checked before reading, and again while reading, since
// /proc and the like report size 0) and a read error. `what` names the kind of file in
// messages: "'scenes/x.toml': scene file: is a directory".
std::string read_input_file(const std::string& path, size_t max_bytes, const std::string& what);

// A JSON file (a summary.json, say) through read_input_file (at most 256 MiB), parsed;
// a parse error is an InputFileError naming the file and where, not the library's text.
nlohmann::json read_json_file(const std::string& path, const std::string& what);

// The library's message for a JSON error without its "[json.exception.x.n] " tag.
std::string json_error_text(const std::exception& e);

// The text without a leading UTF-8 byte-order mark (EF BB BF), which editors on
// Windows write and TOML 1.0 and CSV readers accept.
std::string strip_utf8_bom(const std::string& text);

}  // namespace rockcut
