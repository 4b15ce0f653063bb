// rockcut: sweep tables (CSV, TOML), row folders and commands, the combined CSV and
// the cluster scripts. The process running is in sweep_run.cpp.
#include "studies/sweep.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/child_process.hpp"
#include "io/config.hpp"
#include "io/read_file.hpp"

namespace fs = std::filesystem;

namespace rockcut {

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// One CSV record: comma separated, "..." quoting with "" for a quote.
std::vector<std::string> split_csv_line(const std::string& line, const std::string& where) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false, was_quoted = false;
  for (size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"')
        cur += '"', ++k;
      else if (c == '"')
        quoted = false;
      else
        cur += c;
    } else if (c == '"') {
      quoted = was_quoted = true;
    } else if (c == ',') {
      out.push_back(was_quoted ? cur : trim(cur));
      cur.clear();
      was_quoted = false;
    } else {
      cur += c;
    }
  }
  if (quoted) throw std::runtime_error(where + ": unterminated quote");
  out.push_back(was_quoted ? cur : trim(cur));
  return out;
}

std::string read_text(const std::string& path) {
  return read_input_file(path, size_t{64} << 20, "sweep table");
}

// A byte that cannot stand in one line of jobs.txt (a newline splits the job) or
// in a command line at all.
bool has_control(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char ch) {
    const unsigned char c = static_cast<unsigned char>(ch);
    return (c < 0x20 && c != '\t') || c == 0x7f;
  });
}

void check_cell(const std::string& col, const std::string& text, const std::string& where) {
  if (has_control(col) || has_control(text))
    throw std::runtime_error(where + ": column \"" + col +
                             "\": the value holds a newline or another control character, which "
                             "no command line (nor a line of jobs.txt) can carry");
}

// Absolute path of a row's scene: against the table's folder first, then the cwd.
std::string resolve_scene(const std::string& scene, const std::string& file,
                          const std::string& where) {
  if (scene.empty())
    throw std::runtime_error(where + ": no scene (give a scene column or --scene)");
  fs::path p(scene);
  if (p.is_absolute()) {
    if (!fs::exists(p))
      throw std::runtime_error(where + ": scene file \"" + scene + "\" does not exist");
    return p.lexically_normal().string();
  }
  const fs::path beside = fs::absolute(fs::path(file).parent_path() / p);
  if (fs::exists(beside)) return beside.lexically_normal().string();
  if (fs::exists(p)) return fs::absolute(p).lexically_normal().string();
  throw std::runtime_error(where + ": scene file \"" + scene +
                           "\" found neither beside the table nor in " +
                           fs::current_path().string());
}

bool valid_name(const std::string& n) {
  if (n.empty() || n == "." || n == "..") return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
  });
}

// Fills a row from (column, text) cells and checks its name and scene.
SweepRow make_row(const std::vector<std::pair<std::string, std::string>>& cells, size_t index,
                  const SweepTable& t, const std::string& default_scene, const std::string& where) {
  SweepRow row;
  std::string scene = default_scene;
  char buf[32];
  std::snprintf(buf, sizeof buf, "row-%03zu", index);
  row.name = buf;
  row.cells.assign(t.columns.size(), "");
  for (const auto& [col, text] : cells) {
    check_cell(col, text, where);
    if (col == "scene") {
      if (!text.empty()) scene = text;
    } else if (col == "name") {
      if (!text.empty()) row.name = text;
    } else {
      const size_t c = std::find(t.columns.begin(), t.columns.end(), col) - t.columns.begin();
      row.cells[c] = text;
      if (!text.empty()) row.sets.emplace_back(col, text);
    }
  }
  if (!valid_name(row.name))
    throw std::runtime_error(where + ": name \"" + row.name +
                             "\": use letters, digits, '-', '_' and '.' only");
  row.scene = resolve_scene(scene, t.file, where);
  return row;
}

void check_unique_names(const SweepTable& t) {
  std::set<std::string> seen;
  for (const SweepRow& r : t.rows)
    if (!seen.insert(r.name).second)
      throw std::runtime_error(t.file + ": two rows share the name \"" + r.name + "\"");
}

// TOML value as the text --set parses.
std::string node_to_text(const toml::node& n, const std::string& where) {
  if (auto s = n.value_exact<std::string>()) return *s;
  if (auto i = n.value_exact<int64_t>()) return std::to_string(*i);
  if (auto d = n.value_exact<double>()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", *d);
    return buf;
  }
  if (auto b = n.value_exact<bool>()) return *b ? "true" : "false";
  if (const toml::array* a = n.as_array()) {
    std::string out = "[";
    for (size_t k = 0; k < a->size(); ++k) out += (k ? ", " : "") + node_to_text(*a->get(k), where);
    return out + "]";
  }
  throw std::runtime_error(where +
                           ": unsupported value type (use numbers, strings, booleans or arrays)");
}

void flatten_toml(const toml::table& t, const std::string& prefix,
                  std::vector<std::pair<std::string, std::string>>& out, const std::string& where) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = v.as_table())
      flatten_toml(*sub, key, out, where);
    else
      out.emplace_back(key, node_to_text(v, where + " key " + key));
  }
}

void add_column(SweepTable& t, const std::string& c) {
  if (c == "scene" || c == "name") return;
  if (std::find(t.columns.begin(), t.columns.end(), c) == t.columns.end()) t.columns.push_back(c);
}

}  // namespace

SweepTable parse_sweep_csv(const std::string& raw, const std::string& file,
                           const std::string& default_scene) {
  SweepTable t;
  t.file = file;
  std::istringstream in(strip_utf8_bom(raw));
  std::string line;
  std::vector<std::string> header;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string where = file + ":" + std::to_string(lineno);
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    std::vector<std::string> cells = split_csv_line(line, where);
    if (header.empty()) {
      header = cells;
      for (const std::string& c : header) {
        if (c.empty()) throw std::runtime_error(where + ": empty column name in the header");
        if (std::count(header.begin(), header.end(), c) > 1)
          throw std::runtime_error(where + ": column \"" + c + "\" appears twice");
        add_column(t, c);
      }
      continue;
    }
    if (cells.size() != header.size())
      throw std::runtime_error(where + ": " + std::to_string(cells.size()) +
                               " cells, the header has " + std::to_string(header.size()));
    std::vector<std::pair<std::string, std::string>> row;
    for (size_t c = 0; c < cells.size(); ++c) row.emplace_back(header[c], cells[c]);
    t.rows.push_back(make_row(row, t.rows.size(), t, default_scene, where));
  }
  if (t.rows.empty()) throw std::runtime_error(file + ": the sweep table has no rows");
  check_unique_names(t);
  return t;
}

SweepTable parse_sweep_toml(const std::string& raw, const std::string& file,
                            const std::string& default_scene) {
  const std::string text = strip_utf8_bom(raw);
  guard_toml(text, file);
  toml::table tbl;
  try {
    tbl = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(file + ":" + std::to_string(e.source().begin.line) + ": " +
                             std::string(e.description()));
  }
  SweepTable t;
  t.file = file;
  std::string def = default_scene;
  if (auto s = tbl["scene"].value<std::string>()) def = *s;
  const toml::array* rows = tbl["row"].as_array();
  if (!rows || rows->empty()) throw std::runtime_error(file + ": no [[row]] tables");
  for (auto&& [k, v] : tbl)
    if (k.str() != "scene" && k.str() != "row")
      throw std::runtime_error(file + ": unknown top-level key \"" + std::string(k.str()) +
                               "\" (expected scene and [[row]])");
  std::vector<std::vector<std::pair<std::string, std::string>>> cells;
  for (size_t r = 0; r < rows->size(); ++r) {
    const toml::table* rt = rows->get(r)->as_table();
    const std::string where = file + " row " + std::to_string(r + 1);
    if (!rt) throw std::runtime_error(where + ": expected a table");
    cells.emplace_back();
    flatten_toml(*rt, "", cells.back(), where);
    for (auto& [c, v] : cells.back()) add_column(t, c);
  }
  for (size_t r = 0; r < cells.size(); ++r)
    t.rows.push_back(make_row(cells[r], r, t, def, file + " row " + std::to_string(r + 1)));
  check_unique_names(t);
  return t;
}

SweepTable read_sweep_table(const std::string& path, const std::string& default_scene) {
  const std::string text = read_text(path);
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".csv") return parse_sweep_csv(text, path, default_scene);
  if (ext == ".toml") return parse_sweep_toml(text, path, default_scene);
  throw std::runtime_error(path + ": a sweep table must end in .csv or .toml");
}

void check_sweep_rows(const SweepTable& t, const SweepOptions& o) {
  for (const std::string& s : o.extra_sets)
    if (has_control(s))
      throw ConfigError("--set '" + s + "': holds a newline or control character");
  for (const SweepRow& row : t.rows) {
    std::vector<std::string> sets;
    for (const auto& [k, v] : row.sets) sets.push_back(k + "=" + v);
    sets.insert(sets.end(), o.extra_sets.begin(), o.extra_sets.end());
    try {
      (void)load_config(row.scene, sets);
    } catch (const ConfigError& e) {
      throw ConfigError(t.file + ": row \"" + row.name + "\" is not a valid scene: " + e.what());
    }
  }
}

const char* row_status_name(RowStatus s) {
  switch (s) {
    case RowStatus::kDone:
      return "done";
    case RowStatus::kSkipped:
      return "skipped";
    case RowStatus::kFailed:
      return "failed";
    case RowStatus::kInterrupted:
      return "interrupted";
    case RowStatus::kNotRun:
      return "not_run";
  }
  return "?";
}

std::string sweep_row_dir(const SweepOptions& o, const SweepRow& row) {
  return (fs::path(o.out_dir) / row.name).string();
}

std::string sweep_binary(const SweepOptions& o) {
  return o.binary.empty() ? self_executable() : o.binary;
}

std::vector<std::string> sweep_row_command(const SweepRow& row, const SweepOptions& o,
                                           bool resume) {
  std::vector<std::string> a = {sweep_binary(o), "run", row.scene, "--out", sweep_row_dir(o, row)};
  for (const auto& [k, v] : row.sets) a.insert(a.end(), {"--set", k + "=" + v});
  for (const std::string& s : o.extra_sets) a.insert(a.end(), {"--set", s});
  a.insert(a.end(), {"--quiet", "--threads", std::to_string(o.threads_per_job)});
  if (o.max_discs > 0) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", o.max_discs);
    a.insert(a.end(), {"--max-discs", buf});
  }
  if (resume) a.push_back("--resume");
  return a;
}

namespace {

bool read_json_file(const std::string& path, nlohmann::json& j) {
  std::ifstream in(path);
  if (!in) return false;
  try {
    in >> j;
  } catch (const std::exception&) {
    return false;  // a half-written or damaged summary counts as absent
  }
  return true;
}

}  // namespace

bool sweep_row_finished(const SweepRow& row, const SweepOptions& o, bool* resumable) {
  if (resumable) *resumable = false;
  const std::string dir = sweep_row_dir(o, row);
  nlohmann::json s;
  if (!read_json_file(dir + "/summary.json", s) || !s.contains("scene")) return false;
  std::vector<std::string> sets;
  for (const auto& [k, v] : row.sets) sets.push_back(k + "=" + v);
  sets.insert(sets.end(), o.extra_sets.begin(), o.extra_sets.end());
  nlohmann::json now;
  try {
    now = load_config(row.scene, sets).to_json();
  } catch (const std::exception&) {
    return false;  // the child will report the bad row
  }
  if (s["scene"] != now) return false;
  if (s.value("interrupted", false)) {
    if (resumable)
      *resumable = fs::exists(dir + "/checkpoint.bin") || fs::exists(dir + "/checkpoint.prev.bin");
    return false;
  }
  // A run that stopped unstable wrote a summary that says so: it did not finish.
  return s.value("status", std::string("complete")) == "complete";
}

RowStatus sweep_row_status_on_disk(const SweepRow& row, const SweepOptions& o) {
  const std::string dir = sweep_row_dir(o, row);
  if (sweep_row_finished(row, o)) return RowStatus::kDone;
  nlohmann::json s;
  if (read_json_file(dir + "/summary.json", s) && s.value("interrupted", false))
    return RowStatus::kInterrupted;
  if (s.is_object() && s.value("status", std::string("complete")) != "complete")
    return RowStatus::kFailed;
  if (fs::exists(dir + "/error.log")) return RowStatus::kFailed;
  return RowStatus::kNotRun;
}

namespace {

void flatten_into(const nlohmann::json& j, const std::string& prefix,
                  std::vector<std::pair<std::string, double>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (prefix.empty() && (it.key() == "scene" || it.key() == "provenance")) continue;
      flatten_into(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    }
  } else if (j.is_array()) {
    out.emplace_back(prefix + ".count", double(j.size()));
  } else if (j.is_boolean()) {
    out.emplace_back(prefix, j.get<bool>() ? 1.0 : 0.0);
  } else if (j.is_number()) {
    out.emplace_back(prefix, j.get<double>());
  }
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::vector<std::pair<std::string, double>> flatten_numeric(const nlohmann::json& j) {
  std::vector<std::pair<std::string, double>> out;
  flatten_into(j, "", out);
  return out;
}

std::string write_sweep_csv(const SweepTable& t, const SweepOptions& o) {
  std::vector<std::map<std::string, double>> values(t.rows.size());
  std::vector<std::string> keys;
  std::set<std::string> seen;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    nlohmann::json s;
    if (!read_json_file(sweep_row_dir(o, t.rows[r]) + "/summary.json", s)) continue;
    for (auto& [k, v] : flatten_numeric(s)) {
      values[r][k] = v;
      if (seen.insert(k).second) keys.push_back(k);
    }
  }
  std::ostringstream out;
  out.precision(10);
  out << "name,status";
  for (const std::string& c : t.columns) out << "," << csv_cell(c);
  for (const std::string& k : keys) out << "," << csv_cell(k);
  out << "\n";
  for (size_t r = 0; r < t.rows.size(); ++r) {
    out << csv_cell(t.rows[r].name) << ","
        << row_status_name(sweep_row_status_on_disk(t.rows[r], o));
    for (const std::string& c : t.rows[r].cells) out << "," << csv_cell(c);
    for (const std::string& k : keys) {
      out << ",";
      auto it = values[r].find(k);
      if (it != values[r].end()) out << it->second;
    }
    out << "\n";
  }
  fs::create_directories(o.out_dir);
  const std::string path = (fs::path(o.out_dir) / "sweep.csv").string();
  write_file_atomic(path, out.str());
  return path;
}

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789-_./=:+,@%") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::vector<std::string> emit_sweep_scripts(const SweepTable& t, const SweepOptions& o,
                                            const std::string& table_path, bool slurm) {
  check_sweep_rows(t, o);
  for (const std::string& p : {o.out_dir, fs::current_path().string(), table_path, o.binary})
    if (has_control(p))
      throw ConfigError("'" + p +
                        "': a path with a newline or control character cannot go into "
                        "jobs.txt");
  fs::create_directories(o.out_dir);
  const std::string out = fs::absolute(o.out_dir).lexically_normal().string();
  SweepOptions abs = o;
  abs.out_dir = out;
  const std::string bin = sweep_binary(o);
  // The binary may live elsewhere on a cluster: $ROCKCUT overrides it.
  const std::string bin_ref = "\"${ROCKCUT:-" + bin + "}\"";
  std::ostringstream jobs;
  for (const SweepRow& row : t.rows) {
    std::vector<std::string> a = sweep_row_command(row, abs, false);
    const std::string dir = shell_quote(sweep_row_dir(abs, row));
    jobs << "cd " << shell_quote(fs::current_path().string()) << " && mkdir -p " << dir << " && "
         << bin_ref;
    for (size_t k = 1; k < a.size(); ++k) jobs << " " << shell_quote(a[k]);
    jobs << " > " << dir << "/stdout.log 2> " << dir << "/stderr.log\n";
  }
  std::vector<std::string> files = {out + "/jobs.txt", out + "/combine.sh"};
  write_file_atomic(files[0], jobs.str());
  write_file_atomic(files[1], "#!/bin/sh\n# Rebuilds sweep.csv from the row folders.\nexec " +
                                  bin_ref + " sweep " +
                                  shell_quote(fs::absolute(table_path).string()) + " --out " +
                                  shell_quote(out) + " --combine-only\n");
  fs::permissions(files[1], fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  if (slurm) {
    std::ostringstream s;
    s << "#!/bin/bash\n# A job array over jobs.txt, one row a task. Submit: sbatch " << out
      << "/sweep.slurm\n# then, when all are done: " << out << "/combine.sh\n"
      << "#SBATCH --job-name=rockcut-sweep\n#SBATCH --array=0-" << t.rows.size() - 1 << "\n"
      << "#SBATCH --cpus-per-task=" << o.threads_per_job << "\n#SBATCH --ntasks=1\n"
      << "#SBATCH --output=" << out << "/slurm-%A_%a.out\n# Add your site's #SBATCH --time, "
      << "--partition and --account here.\nset -euo pipefail\n"
      << "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << shell_quote(out + "/jobs.txt")
      << ")\n"
      << "eval \"$line\"\n";
    files.push_back(out + "/sweep.slurm");
    write_file_atomic(files.back(), s.str());
  }
  return files;
}

}  // namespace rockcut
