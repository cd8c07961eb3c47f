#include "kdl_from_model.h"

#include <algorithm>

namespace hrik {

KDL::Frame toKdl(const Pose<double>& p) {
  const Eigen::Matrix3d& R = p.R;
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(p.p.x(), p.p.y(), p.p.z()));
}

Pose<double> fromKdl(const KDL::Frame& f) {
  Pose<double> p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.R(r, c) = f.M(r, c);
    p.p(r) = f.p(r);
  }
  return p;
}

namespace {

// Our link l as a KDL segment: KDL puts the joint first, then f_tip, so the
// joint origin goes into the joint (origin frame + axis in the parent frame).
KDL::Segment segmentOf(const Model& m, int l) {
  const Link& link = m.links[l];
  const KDL::Frame origin = toKdl(link.origin);
  if (link.kind == JointKind::kRevolute) {
    const KDL::Vector axis = origin.M * KDL::Vector(link.axis.x(), link.axis.y(), link.axis.z());
    return KDL::Segment(link.name.c_str(),
                        KDL::Joint(link.joint_name.c_str(), origin.p, axis, KDL::Joint::RotAxis), origin);
  }
  return KDL::Segment(link.name.c_str(), KDL::Joint(link.joint_name.c_str(), KDL::Joint::None), origin);
}

}  // namespace

KDL::Chain kdlChain(const Model& m, int root_link, int tip_link, std::vector<int>* joint_index) {
  std::vector<int> path;
  for (int l = tip_link; l != root_link && l > 0; l = m.links[l].parent) path.push_back(l);
  std::reverse(path.begin(), path.end());
  KDL::Chain chain;
  if (joint_index) joint_index->clear();
  for (int l : path) {
    chain.addSegment(segmentOf(m, l));
    if (joint_index && m.links[l].kind == JointKind::kRevolute) joint_index->push_back(m.links[l].joint);
  }
  return chain;
}

KDL::Tree kdlTree(const Model& m) {
  KDL::Tree tree(m.links[0].name.c_str());
  for (int l = 1; l < m.num_links; ++l) tree.addSegment(segmentOf(m, l), m.links[m.links[l].parent].name.c_str());
  return tree;
}

}  // namespace hrik
