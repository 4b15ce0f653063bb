// rockcut: the paper's published numbers, copied into the project so that reports
// compare against them without reading anything outside the source tree.
// Source: "Numerical simulation of rock fragmentation process by roadheader pick"
// (PFC2D, contact bond model): Table 2, Table 3, Sections 4-6 and their trends.
#pragma once
#include <array>

namespace rockcut::paper {

// Table 2: macro properties of the five simulated rocks.
struct RockTarget {
  int rock;
  double ucs_MPa, tensile_MPa, E_GPa, poisson, density_kg_m3;
  const char* rock_class;
};
inline constexpr std::array<RockTarget, 5> kTable2 = {{
    {1, 44.5, 5.5, 12.8, 0.2, 2700, "soft"},
    {2, 67.4, 7.85, 19.8, 0.2, 2700, "soft"},
    {3, 95.6, 10.3, 25.9, 0.2, 2700, "medium-hard"},
    {4, 133.2, 13.4, 39.4, 0.2, 2700, "medium-hard"},
    {5, 172.8, 26.4, 51.7, 0.2, 2700, "hard"},
}};

// Table 1 ratios between the rocks (stiffness and bond strengths, rock 1 = 1).
inline constexpr std::array<double, 5> kTable1Scale = {1.0, 1.5, 2.0, 3.0, 4.0};

// Table 3: rock 5, penetration 2 mm; E = n E0 / S.
struct CornerRadiusRow {
  double corner_radius_mm;
  int n_microcracks;
  double cut_area_mm2;
  double E_over_E0_per_mm2;
};
inline constexpr std::array<CornerRadiusRow, 4> kTable3 = {{
    {0, 571, 58.3, 9.8},
    {1, 484, 30.5, 15.9},
    {2, 839, 38.9, 21.6},
    {3, 701, 21.3, 32.9},
}};

// Section 4: rock 5, feed 1 m/min (the paper does not state the corner radius there).
inline constexpr double kChipLengthSimulation_mm = 33.0;  // Fig. 7(c)
inline constexpr double kChipLengthExperiment_mm = 38.0;  // Fig. 9(b), linear cutting test
inline constexpr std::array<double, 3> kFig7Penetrations_mm = {0.5, 1.0, 1.5};
inline constexpr const char* kFig7Stages[3] = {
    "first tensile and shear microcracks ahead of the tip",
    "crushing zone ahead of the tip, small radial cracks around it",
    "radial cracks grow; a few main cracks reach the free surface; the main chip forms",
};
inline constexpr const char* kFig9aTrend =
    "cutting force rises to a peak, then drops rapidly when the chip forms";

// Studies of Sections 5 and 6.
inline constexpr double kStudyPenetration_mm = 2.0;
inline constexpr std::array<double, 4> kCornerRadii_mm = {0, 1, 2, 3};
inline constexpr double kRockStudyCornerRadius_mm = 2.0;
inline constexpr double kFeedRate_m_per_min = 1.0;

// The trends (paper.json "trends"), as the report names them.
inline constexpr const char* kTrendCrushingGrowsWithR =
    "crushing zone ahead of the tip grows with r";
inline constexpr const char* kTrendRadialGrowsWithR = "the number of radial cracks grows with r";
inline constexpr const char* kTrendFragmentsGrowWithR =
    "the number of small fragments grows with r";
inline constexpr const char* kTrendChipShrinksWithR = "the main fragment shrinks as r grows";
inline constexpr const char* kTrendEnergyGrowsWithR = "specific energy n/S grows with r (Table 3)";
inline constexpr const char* kTrendSameMechanism =
    "the fragmentation mechanism (crushing zone, radial cracks, main chip) is the same for r = "
    "0..3 mm";
inline constexpr const char* kTrendSoftLessDamage =
    "damage (extent of cracking) is smaller in soft rock than in medium-hard and hard rock";
inline constexpr const char* kTrendSoftLargerCrushing =
    "the crushing zone is larger in soft rock than in medium-hard and hard rock";

}  // namespace rockcut::paper
