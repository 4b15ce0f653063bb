// rockcut: names inside results.h5 shared by its writer and its reader
// (docs/user/results-format.md). Internal to io/.
#pragma once
#include <string>

namespace rockcut::results_layout {

inline const std::string kRock = "/particles/rock";
inline constexpr const char* kCrackCols[] = {"step", "time", "x", "y",      "angle",      "length",
                                             "type", "i",    "j", "energy", "penetration"};

}  // namespace rockcut::results_layout
