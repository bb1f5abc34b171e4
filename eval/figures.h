// Pictures of an episode for report.md: what a person checks at a glance.
#pragma once

#include <filesystem>
#include <vector>

#include "core/semantic_cloud.h"
#include "plants/agronomy/plant_graph.h"
#include "plants/plant_model.h"
#include "sim/arm/reachability.h"

namespace pb::eval {

// Front view (from the robot side, +y) of the fused cloud coloured by class,
// with the true cuts as circles of the gate's radius (green when matched
// within it, red when missed) and the proposed cuts as crosses. PNG.
void WriteEpisodeFigure(const std::filesystem::path& path, const plants::PlantModel& truth,
                        const SemanticCloud& cloud, const std::vector<agronomy::Cut>& pred,
                        double gate);

// Front view of the plant's skeleton with the true cuts (circles) and the
// proposed cuts (crosses) coloured by their reachability verdict. PNG.
void WriteReachFigure(const std::filesystem::path& path, const plants::PlantModel& truth,
                      const std::vector<agronomy::Cut>& pred, const std::vector<sim::CutReach>& truth_reach,
                      const std::vector<sim::CutReach>& pred_reach);

}  // namespace pb::eval
