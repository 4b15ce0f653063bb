// rockcut: parameter sweeps. A table of runs (CSV or TOML), one output folder per
// row, each row a child `rockcut run` process, several at once. Re-running skips the
// rows already finished with the same resolved scene; a combined CSV collects every
// row's summary; cluster scripts (Slurm job array, GNU parallel list) run the same
// commands elsewhere. docs/user/sweeps.md describes the formats.
#pragma once
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace rockcut {

struct SweepRow {
  std::string name;   // output sub-folder: the "name" column, else row-NNN
  std::string scene;  // scene file, absolute path
  // --set overrides in column order (seed included); empty cells are left out.
  std::vector<std::pair<std::string, std::string>> sets;
  std::vector<std::string> cells;  // the row's text per SweepTable::columns ("" if none)
};

struct SweepTable {
  std::string file;                  // where it was read from (for messages)
  std::vector<std::string> columns;  // every column but "scene" and "name"
  std::vector<SweepRow> rows;
};

// Reads a table: *.csv (header: optional scene and name, seed, scene keys) or *.toml
// (an array of tables [[row]]; a top-level scene = "..." is every row's default). A UTF-8
// byte-order mark is skipped; a value holding a newline or control character is refused.
// Scene paths are resolved against the table's folder, then the working folder;
// default_scene (may be "") serves rows without one. Throws std::runtime_error naming
// the file, line or row, and the bad value.
SweepTable read_sweep_table(const std::string& path, const std::string& default_scene = "");
SweepTable parse_sweep_csv(const std::string& text, const std::string& file,
                           const std::string& default_scene);
SweepTable parse_sweep_toml(const std::string& text, const std::string& file,
                            const std::string& default_scene);

struct SweepOptions {
  std::string out_dir;
  int jobs = 1;             // rows run at once
  int threads_per_job = 1;  // --threads of each child
  std::string binary;       // the rockcut executable; "" = this process (/proc/self/exe)
  std::vector<std::string> extra_sets;  // key=value given to every row, after its own
  double max_discs = 0;                 // --max-discs of every row; 0: the run's default
  bool progress = true;                 // progress line on `log`
  std::FILE* log = stderr;
  int error_tail_lines = 20;  // stderr lines kept in error.log
};

enum class RowStatus { kDone, kSkipped, kFailed, kInterrupted, kNotRun };
const char* row_status_name(RowStatus s);

struct RowOutcome {
  RowStatus status = RowStatus::kNotRun;
  int exit_code = 0;   // the child's exit status; 128 + signal if it was killed
  double seconds = 0;  // wall time of the child
};

struct SweepResult {
  std::vector<RowOutcome> rows;  // one per table row
  int done = 0, skipped = 0, failed = 0, interrupted = 0;
  bool stopped = false;  // SIGINT/SIGTERM arrived; remaining rows not started
  double seconds = 0;
};

// Every row as the child would load it (its scene file, its columns and o.extra_sets),
// before anything runs or is emitted: throws a ConfigError naming the table, the row and
// the key for a column that is no key of the row's scene type or a value it refuses.
void check_sweep_rows(const SweepTable& t, const SweepOptions& o);

std::string sweep_row_dir(const SweepOptions& o, const SweepRow& row);
std::string sweep_binary(const SweepOptions& o);
// argv of the child run of a row (argv[0] = the binary).
std::vector<std::string> sweep_row_command(const SweepRow& row, const SweepOptions& o, bool resume);

// A row is finished when DIR/summary.json exists, was not interrupted (nor unstable:
// its "status", where it has one, is "complete"), and records
// the same resolved scene as the row's scene file + overrides give now. *resumable
// (if given) is set when an interrupted summary of the same scene and a checkpoint exist.
bool sweep_row_finished(const SweepRow& row, const SweepOptions& o, bool* resumable = nullptr);

// Numeric leaves of a summary as dotted keys ("cracks.tensile"); booleans as 0/1;
// arrays give "<key>.count". The "scene" and "provenance" subtrees are left out.
std::vector<std::pair<std::string, double>> flatten_numeric(const nlohmann::json& j);

// Writes DIR/sweep.csv: name, status, the table's columns, then the union of every
// row's flattened summary keys (blank where a row lacks one). Returns its path.
std::string write_sweep_csv(const SweepTable& t, const SweepOptions& o);
// The status of a row from its folder alone (for --combine-only).
RowStatus sweep_row_status_on_disk(const SweepRow& row, const SweepOptions& o);

// Writes DIR/jobs.txt (one shell command a row), DIR/combine.sh (rebuilds sweep.csv)
// and, for slurm, DIR/sweep.slurm (a job array over jobs.txt). Returns the files written.
std::vector<std::string> emit_sweep_scripts(const SweepTable& t, const SweepOptions& o,
                                            const std::string& table_path, bool slurm);

// POSIX shell quoting ('...' with embedded quotes escaped) where needed.
std::string shell_quote(const std::string& s);

}  // namespace rockcut
