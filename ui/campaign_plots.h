#pragma once

#include <string>

#include "study/monte_carlo.h"

namespace needlelab::ui {

class Plot;

/// What a box plot shows of one campaign.
enum class CampaignQuantity { kPassDistance, kBaseEffort, kTemplateEffort };

/// A box plot per controller of one task over all targets and samples: the box from the
/// first to the third quartile, the median across it, whiskers to the 5th and 95th
/// percentiles. Each controller in its colour, named in the legend.
void showCampaignBoxes(Plot& plot, const MonteCarloResult& result, Task task, CampaignQuantity q);

/// The histogram of pass distance per controller, of one target and task (step lines).
void showPassDistanceHistogram(Plot& plot, const MonteCarloResult& result, int target, Task task);

/// `study --samples … --plots`: DIR/plots/{pass_distance,p_base,p_template}_<task>.{png,svg}
/// and pass_distance_hist_<target>_<task>.{png,svg}, offscreen. False with a message on failure.
bool renderCampaignPlots(const MonteCarloResult& result, const MonteCarloSpec& spec,
                         const std::string& dir, std::string* error);

}  // namespace needlelab::ui
