// rockcut: the verification suite (verification/README.md): scene files whose results
// have an analytical value. Each case folder holds scene.toml (a "discs" scene) and
// case.toml (what is measured, from which outputs, and the tolerance); the suite runs
// the scenes, measures, and compares each quantity with its analytical value.
#pragma once
#include <string>
#include <vector>

namespace rockcut {

// One compared quantity of one case (or of one variant of it).
struct VerificationRow {
  std::string name;      // case, with the variant's settings if any
  std::string quantity;  // "restitution", "duration_s", ...
  std::string formula;   // the analytical value's formula, in words
  double expected = 0, measured = 0;
  double error = 0;      // |measured - expected| / scale, scale = |expected| or the case's own
  double tolerance = 0;  // on error; <= 0: reported, not checked
  bool pass = true;
};

struct VerificationOptions {
  std::string dir;                 // the suite's folder (holds one folder per case)
  std::string out;                 // where the runs go (one folder per case and variant)
  std::vector<std::string> cases;  // only these (empty: all)
  bool quiet = true;
};

// Runs the suite; throws std::runtime_error naming the case file on a malformed case.
std::vector<VerificationRow> run_verification(const VerificationOptions& o);

// The results as a Markdown table (case, quantity, expected, measured, error, tolerance).
std::string verification_table(const std::vector<VerificationRow>& rows);

// Replaces the table between the markers of a README ("<!-- verification table -->" and
// "<!-- end of verification table -->"); throws if the markers are missing.
std::string replace_verification_table(const std::string& readme, const std::string& table);
// The table a README holds between those markers ("" if none).
std::string verification_table_of(const std::string& readme);

}  // namespace rockcut
