#pragma once
// Data association of range-bearing observations with a known landmark map: individual compatibility
// (Mahalanobis gate) with nearest neighbour, or Joint Compatibility Branch and Bound (Neira & Tardos 2001).
#include <Eigen/Core>
#include <vector>

#include "amr/core/pose2.hpp"
#include "amr/localization/landmark_model.hpp"

namespace amr::localization {

enum class Association { Known, NearestNeighbour, Jcbb };
Association parseAssociation(const std::string& name);  ///< known | nn | jcbb

struct AssociationProblem {
  Pose2 x;                    ///< predicted robot pose
  Eigen::Matrix3d P;          ///< its covariance
  Pose2 sensor;               ///< sensor on the robot
  Eigen::Matrix2d R;          ///< observation noise (range, bearing)
  const LandmarkMap* map = nullptr;
  std::vector<RangeBearingObs> obs;
  double gateProb = 0.99;     ///< chi-square gate probability
};

/// Squared Mahalanobis distance of observation j against landmark index l.
double individualDistance(const AssociationProblem& p, size_t j, size_t l);

/// Nearest neighbour within the individual gate, each landmark used at most once (closest pairs first).
/// Returns per observation the landmark index or -1.
std::vector<int> associateNearestNeighbour(const AssociationProblem& p);

/// JCBB: the largest set of pairings that is jointly compatible (joint NIS within the chi-square gate of
/// 2k dof); ties broken by the smaller joint NIS. Observations beyond `maxObs` (sorted by range) are left to NN.
std::vector<int> associateJcbb(const AssociationProblem& p, size_t maxObs = 14);

/// Joint NIS of a hypothesis (pairs with -1 skipped); dof written to `dof`.
double jointNis(const AssociationProblem& p, const std::vector<int>& assoc, int* dof = nullptr);

}  // namespace amr::localization
