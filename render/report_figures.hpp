// rockcut: the report's figures: panels of study cases (the paper's Fig. 10 and 11)
// from each case's results.h5, the n/S bar chart beside Table 3, and the accuracy plot.
#pragma once
#include <string>
#include <vector>

#include "io/results_h5.hpp"
#include "render/frame_view.hpp"
#include "studies/accuracy.hpp"
#include "studies/report_study.hpp"

namespace rockcut::render {

// A results frame as the renderer's input (removed discs left out), fragment colours.
FrameData frame_from_results(const ResultsFrame& f, const std::vector<std::string>& wall_groups,
                             const std::string& caption);
// The last frame of a results file.
FrameData last_frame(const std::string& results_h5, const std::string& caption);

// Every case's first-seed final frame side by side with one shared scale, written as
// a PNG. The window is the union of the frames' pick-tip regions. Returns false (and
// writes nothing) if a case has no results.h5.
bool draw_study_panel(const StudyStats& s, const std::string& png_path, int columns);

// n/S per corner radius: simulated (mean) and the paper's E/E0, each divided by its
// r = 0 value so that the unknown E0 cancels. Also the raw n/S in a second chart.
void draw_energy_bars(const StudyStats& s, const std::string& png_path);

// `rockcut accuracy`: log10 of each run's largest relative error against log10 of its
// wall time, a line per group. Writes nothing when no run has an error to show.
void draw_accuracy_plot(const std::vector<AccuracyResult>& rs, const std::string& png_path);

}  // namespace rockcut::render
