#pragma once
// Orocos KDL chains and trees built from an hrik Model, so that KDL, an
// independent implementation, can be run on exactly the same robot.
#include <kdl/chain.hpp>
#include <kdl/tree.hpp>
#include <vector>

#include "hrik/model/model.h"

namespace hrik {

// The chain from root_link down to tip_link (tip must lie below root).
// joint_index (if given) receives the Model joint index of each KDL joint.
KDL::Chain kdlChain(const Model& m, int root_link, int tip_link, std::vector<int>* joint_index = nullptr);

// The whole tree, segments named after our links; KDL joint names are ours.
KDL::Tree kdlTree(const Model& m);

KDL::Frame toKdl(const Pose<double>& p);
Pose<double> fromKdl(const KDL::Frame& f);

}  // namespace hrik
