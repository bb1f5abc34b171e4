// The estimated vine as one tree of wood rooted at the trunk, which the
// gentle-pruning rules walk from the head (agronomy::PruneCanes). The organ
// graph links canes to the spur or arm they grow from, region by region,
// but leaves the permanent wood (arms, spurs, cordon) and canes it could not
// attach without a parent.
#pragma once

#include "plants/agronomy/plant_graph.h"

namespace pb::pipeline {

// Roots the graph at its trunk (the trunk organ lowest at its base) and
// attaches every other parentless wood organ to the wood already in the
// tree that its base lies closest to, nearest first, at the projection of
// its base on that organ's axis. Nodes keep their canes. A graph without a
// trunk is left as it is.
void ConnectWoodToTrunk(agronomy::PlantGraph* graph);

}  // namespace pb::pipeline
