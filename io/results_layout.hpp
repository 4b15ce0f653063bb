// rockcut: names inside results.h5 shared by its writer and its reader (io/results_h5.cpp,
// io/results_reader.cpp; docs/user/results-format.md). Internal to io/.
#pragma once
#include <string>

namespace rockcut::results_layout {

inline const std::string kRock = "/particles/rock";
inline const char* const kCrackCols[] = {"step", "time", "x", "y",      "angle",      "length",
                                         "type", "i",    "j", "energy", "penetration"};
inline const char* const kWallCols =
    "shape group ax ay bx by cx cy rho a0 a1";  // documented in walls/value's "columns"

inline bool is_int_crack_column(const std::string& c) {
  return c == "step" || c == "type" || c == "i" || c == "j";
}

}  // namespace rockcut::results_layout
