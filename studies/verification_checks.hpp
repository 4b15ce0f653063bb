// rockcut: the measurements of the verification suite, one per kind of case, each with
// its analytical value (verification/README.md names the formulas).
#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>

#include "engine/model.hpp"
#include "io/config.hpp"
#include "studies/verification.hpp"

namespace rockcut {

// What a case.toml gives a check besides its scene.
struct CaseParams {
  std::string file;                         // case.toml, for messages
  std::vector<double> ids;                  // discs the check looks at
  std::string group;                        // a wall group the check reads
  std::map<std::string, double> tolerance;  // per quantity; absent: reported only
  [[noreturn]] void fail(const std::string& why) const;
  // The ids as disc indices of m, checked to be n (or at least n with at_least).
  std::vector<size_t> discs(const Model& m, size_t n, bool at_least = false) const;
};

// One finished run of a case's scene.
struct CaseRun {
  std::string name;    // the row name (case and variant)
  std::string out;     // its output folder
  const Config* cfg;   // the scene as run
  const Model* start;  // the scene's model at step 0, for the analytical values
};

using CheckFn = std::vector<VerificationRow> (*)(const CaseParams&, const CaseRun&);
// Every check by the name case.toml gives it.
const std::map<std::string, CheckFn>& verification_checks();

// Least squares y = c0 b0 + c1 b1 + c2 b2 over the rows of basis (normal equations).
std::array<double, 3> least_squares3(const std::vector<std::array<double, 3>>& basis,
                                     const std::vector<double>& y);

// A row with its error relative to scale (|expected| when scale is 0) and its verdict.
VerificationRow compare(const CaseRun& run, const CaseParams& p, const std::string& quantity,
                        const std::string& formula, double expected, double measured,
                        double scale = 0);

}  // namespace rockcut
