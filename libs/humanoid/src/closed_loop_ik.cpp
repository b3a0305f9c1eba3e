// Closed-loop inverse kinematics with damped least squares (Nakamura & Hanafusa 1986; Wampler 1986;
// Siciliano et al., "Robotics: Modelling, Planning and Control", 3.7): per sample, from the previous
// posture, dq = J' (J J' + lambda^2 I)^-1 e on the stacked CoM and sole-pose errors, joints clamped to
// their limits. Model: URDF parsed by urdfdom, converted to a KDL tree (each URDF joint = a fixed segment
// for its origin + a revolute segment about its axis), link frames by KDL's Segment::pose in one pass
// over the tree (parents first).
// Debian has no kdl_parser (a ROS package), hence the small conversion here.
#include "amr/humanoid/biped_ik.hpp"

#include <cmath>
#include <functional>
#include <map>

#include <Eigen/Dense>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <urdf_parser/urdf_parser.h>

#include "amr/core/error.hpp"

namespace amr::humanoid {

struct BipedModel::Impl {
  KDL::Tree tree;
  std::string root;
  struct Node {
    KDL::Segment segment;
    int parent = -1;  // -1: the root (base frame)
    int q = -1;       // KDL joint index, -1 for fixed segments
  };
  std::vector<Node> nodes;  // parents before children
  std::map<std::string, int> index;
  struct Mass {
    std::string segment;
    double m;
    KDL::Vector cog;
  };
  std::vector<Mass> masses;   // link masses (root's on the base)
  std::vector<int> qIndex;    // jointNames() order -> KDL q index
};

namespace {
KDL::Frame toKdl(const urdf::Pose& p) {
  double r, pi, y;
  p.rotation.getRPY(r, pi, y);
  return KDL::Frame(KDL::Rotation::RPY(r, pi, y), KDL::Vector(p.position.x, p.position.y, p.position.z));
}
}  // namespace

BipedModel::BipedModel(const std::filesystem::path& urdfFile) : impl_(std::make_unique<Impl>()) {
  const std::string name = urdfFile.string();
  if (!std::filesystem::exists(urdfFile)) throwBadInput(name, "URDF file does not exist");
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(name);
  if (!model) throwBadInput(name, "not a valid URDF (urdfdom could not parse it)");
  const auto root = model->getRoot();
  impl_->root = root->name;
  impl_->tree = KDL::Tree(root->name);
  if (root->inertial)
    impl_->masses.push_back({root->name, root->inertial->mass,
                             KDL::Vector(root->inertial->origin.position.x, root->inertial->origin.position.y,
                                         root->inertial->origin.position.z)});
  std::map<std::string, std::string> jointSegment;
  // Depth-first over the links (children in URDF order), adding each child's joint as two segments.
  std::function<void(const urdf::LinkConstSharedPtr&)> visit = [&](const urdf::LinkConstSharedPtr& link) {
    for (const auto& child : link->child_links) {
      const auto& j = child->parent_joint;
      const std::string originSeg = j->name + "__origin";
      impl_->tree.addSegment(KDL::Segment(originSeg, KDL::Joint(KDL::Joint::None),
                                          toKdl(j->parent_to_joint_origin_transform)),
                             link->name);
      KDL::Joint kj(KDL::Joint::None);
      if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS) {
        kj = KDL::Joint(j->name, KDL::Vector::Zero(), KDL::Vector(j->axis.x, j->axis.y, j->axis.z),
                        KDL::Joint::RotAxis);
        names_.push_back(j->name);
        lower_.push_back(j->limits ? j->limits->lower : -kPi);
        upper_.push_back(j->limits ? j->limits->upper : kPi);
        jointSegment[j->name] = child->name;
      } else if (j->type != urdf::Joint::FIXED) {
        throwBadInput(name, "joint '" + j->name + "': only revolute and fixed joints are supported");
      }
      impl_->tree.addSegment(KDL::Segment(child->name, kj, KDL::Frame::Identity()), originSeg);
      if (child->inertial && child->inertial->mass > 0)
        impl_->masses.push_back({child->name, child->inertial->mass,
                                 KDL::Vector(child->inertial->origin.position.x, child->inertial->origin.position.y,
                                             child->inertial->origin.position.z)});
      visit(child);
    }
  };
  visit(root);
  if (names_.size() != 12)
    throwBadInput(name, "a 12-DoF biped needs 12 revolute joints (found " + std::to_string(names_.size()) + ")");
  for (const char* sole : {"l_sole", "r_sole"})
    if (impl_->tree.getSegments().count(sole) == 0) throwBadInput(name, std::string("no link named '") + sole + "'");
  for (const auto& n : names_)
    impl_->qIndex.push_back(int(GetTreeElementQNr(impl_->tree.getSegments().at(jointSegment[n]))));
  for (const auto& m : impl_->masses) mass_ += m.m;
  // Flatten the tree, parents first.
  std::function<void(const KDL::SegmentMap::const_iterator&, int)> flatten = [&](const KDL::SegmentMap::const_iterator& it,
                                                                                   int parent) {
    for (const auto& c : GetTreeElementChildren(it->second)) {
      const KDL::Segment& seg = GetTreeElementSegment(c->second);
      const int q = seg.getJoint().getType() == KDL::Joint::None ? -1 : int(GetTreeElementQNr(c->second));
      impl_->nodes.push_back({seg, parent, q});
      impl_->index[c->first] = int(impl_->nodes.size()) - 1;
      flatten(c, int(impl_->nodes.size()) - 1);
    }
  };
  flatten(impl_->tree.getRootSegment(), -1);
}

BipedModel::~BipedModel() = default;
BipedModel::BipedModel(BipedModel&&) noexcept = default;

BipedModel::Pose BipedModel::fk(const Eigen::Vector3d& base, double baseYaw, const Eigen::VectorXd& q) const {
  KDL::JntArray jq(impl_->tree.getNrOfJoints());
  for (size_t i = 0; i < names_.size(); ++i) jq(impl_->qIndex[i]) = q(i);
  const KDL::Frame world(KDL::Rotation::RotZ(baseYaw), KDL::Vector(base.x(), base.y(), base.z()));
  std::vector<KDL::Frame> F(impl_->nodes.size());
  for (size_t i = 0; i < impl_->nodes.size(); ++i) {
    const auto& n = impl_->nodes[i];
    const KDL::Frame local = n.segment.pose(n.q >= 0 ? jq(n.q) : 0.0);
    F[i] = (n.parent < 0 ? world : F[n.parent]) * local;
  }
  auto frame = [&](const std::string& seg) { return seg == impl_->root ? world : F[impl_->index.at(seg)]; };
  auto iso = [](const KDL::Frame& f) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      T.translation()(r) = f.p(r);
      for (int c = 0; c < 3; ++c) T.linear()(r, c) = f.M(r, c);
    }
    return T;
  };
  Pose p;
  p.com.setZero();
  for (const auto& m : impl_->masses) {
    const KDL::Vector c = frame(m.segment) * m.cog;
    p.com += m.m * Eigen::Vector3d(c.x(), c.y(), c.z());
  }
  p.com /= mass_;
  p.left = iso(frame("l_sole"));
  p.right = iso(frame("r_sole"));
  return p;
}

namespace {

// Task error (15): CoM (3), left sole position (3) and orientation (3, axis-angle), right sole (6).
Eigen::Matrix<double, 15, 1> taskError(const BipedModel::Pose& p, const Eigen::Vector3d& com,
                                       const Eigen::Isometry3d& left, const Eigen::Isometry3d& right) {
  Eigen::Matrix<double, 15, 1> e;
  e.segment<3>(0) = com - p.com;
  const Eigen::Isometry3d* want[2] = {&left, &right};
  const Eigen::Isometry3d* have[2] = {&p.left, &p.right};
  for (int f = 0; f < 2; ++f) {
    e.segment<3>(3 + 6 * f) = want[f]->translation() - have[f]->translation();
    const Eigen::AngleAxisd aa(want[f]->linear() * have[f]->linear().transpose());
    e.segment<3>(6 + 6 * f) = aa.angle() * aa.axis();
  }
  return e;
}

Eigen::Isometry3d flatFoot(const FootState& f) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(f.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(f.x, f.y, f.z);
  return T;
}

}  // namespace

IkResult solveIk(const BipedModel& model, const FootstepPlan& plan, const GaitResult& gait, double lambda) {
  IkResult res;
  const int nj = 12, nv = 15;
  // Initial posture: knees bent, pelvis between the feet.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nj);
  for (int leg = 0; leg < 2; ++leg) {
    q(6 * leg + 2) = -0.35;
    q(6 * leg + 3) = 0.7;
    q(6 * leg + 4) = -0.35;
  }
  Eigen::Vector3d base(0, 0, 0.7);
  if (!gait.samples.empty()) base.head<2>() = gait.samples[0].c;
  const double h = plan.params().comHeight;
  double iterSum = 0;
  for (const auto& s : gait.samples) {
    const double yaw = plan.body(s.t).yaw;
    const Eigen::Vector3d com(s.c.x(), s.c.y(), h);
    const Eigen::Isometry3d L = flatFoot(s.left), R = flatFoot(s.right);
    bool clamped = false;
    Eigen::Matrix<double, 15, 1> e;
    int it = 0;
    for (; it < 100; ++it) {
      e = taskError(model.fk(base, yaw, q), com, L, R);
      if (e.lpNorm<Eigen::Infinity>() < 1e-7) break;
      // Jacobian by central differences of the KDL forward kinematics (variables: base x, y, z, 12 joints).
      Eigen::Matrix<double, 15, 15> J;
      const double eps = 1e-6;
      for (int v = 0; v < nv; ++v) {
        Eigen::Vector3d bp = base, bm = base;
        Eigen::VectorXd qp = q, qm = q;
        if (v < 3) {
          bp(v) += eps;
          bm(v) -= eps;
        } else {
          qp(v - 3) += eps;
          qm(v - 3) -= eps;
        }
        // e = target - f(x): J = df/dx = -(de/dx)
        J.col(v) = -(taskError(model.fk(bp, yaw, qp), com, L, R) - taskError(model.fk(bm, yaw, qm), com, L, R)) /
                   (2 * eps);
      }
      const Eigen::Matrix<double, 15, 15> A = J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 15, 15>::Identity();
      const Eigen::Matrix<double, 15, 1> dx = J.transpose() * A.ldlt().solve(e);
      base += dx.head<3>();
      q += dx.tail<12>();
      for (int j = 0; j < nj; ++j) {
        const double c = std::clamp(q(j), model.lower()[j], model.upper()[j]);
        if (c != q(j)) clamped = true;
        q(j) = c;
      }
    }
    iterSum += it;
    IkSample out{s.t, base, yaw, q, e.head<3>().norm(), std::max(e.segment<6>(3).norm(), e.segment<6>(9).norm())};
    res.maxComError = std::max(res.maxComError, out.comError);
    res.maxFootError = std::max(res.maxFootError, out.footError);
    if (clamped) ++res.limitClamps;
    res.samples.push_back(out);
  }
  res.meanIterations = gait.samples.empty() ? 0 : iterSum / gait.samples.size();
  return res;
}

}  // namespace amr::humanoid
