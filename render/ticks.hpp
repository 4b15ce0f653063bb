// rockcut: "nice" axis ticks (1, 2, 5 x 10^k steps) and their labels.
#pragma once
#include <string>
#include <vector>

namespace rockcut::render {

// The nice number nearest to x (> 0) from {1, 2, 5} x 10^k; round = false gives
// the smallest nice number >= x.
double nice_number(double x, bool round);
// About `target` ticks covering [lo, hi]; the returned ticks lie within [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 5);
// Label of a tick value given the tick step (enough decimals, no trailing noise).
std::string tick_label(double v, double step);

}  // namespace rockcut::render
