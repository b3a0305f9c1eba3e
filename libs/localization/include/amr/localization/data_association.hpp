#pragma once
// Data association of range-bearing observations for any state size (EKF localization on a known map,
// EKF-SLAM on its growing map): individual compatibility (Mahalanobis gate) with nearest neighbour, or
// Joint Compatibility Branch and Bound (Neira & Tardos 2001) with the joint NIS grown incrementally, and
// (SLAM) a "new landmark" hypothesis for observations far from every landmark.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "amr/core/pose2.hpp"
#include "amr/localization/landmark_model.hpp"

namespace amr::localization {

enum class Association { Known, NearestNeighbour, Jcbb };
Association parseAssociation(const std::string& name);  ///< known | nn | jcbb
const char* associationName(Association a);

/// One hypothesis "observation j is landmark l": its innovation and the non-zero blocks of its Jacobian
/// in the state [robot (robotDim), ..., landmark l (2 at landmarkCol), ...].
struct Pairing {
  int landmark = -1;                 ///< landmark index (in the map or the state)
  Eigen::Vector2d nu;                ///< innovation z - h (bearing wrapped)
  Eigen::Matrix<double, 2, 3> Hr;    ///< d h / d robot (first robotDim columns used)
  Eigen::Matrix2d Hl;                ///< d h / d landmark (used when landmarkCol >= 0)
  int landmarkCol = -1;              ///< first state column of the landmark; -1: not in the state (known map)
  /// d h / d one more state (e.g. SLAM's range bias, in column extraCol of P; -1: none).
  Eigen::Vector2d He = Eigen::Vector2d::Zero();
  int extraCol = -1;
  double d2 = 0;                     ///< individual squared Mahalanobis distance nu^T S^-1 nu
};

/// The full state covariance (robot, landmark and cross terms) and the observation noise: what the
/// compatibility tests need besides the pairings.
struct AssociationCovariance {
  const Eigen::MatrixXd* P = nullptr;  ///< state covariance (at least robotDim x robotDim)
  const Eigen::Matrix3d* P3 = nullptr; ///< alternatively a 3x3 robot-only covariance
  int robotDim = 3;
  Eigen::Matrix2d R = Eigen::Matrix2d::Identity();
  double at(int i, int j) const { return P ? (*P)(i, j) : (*P3)(i, j); }
  /// H_a P H_b^T of two pairings (2x2), from the blocks only.
  Eigen::Matrix2d cross(const Pairing& a, const Pairing& b) const;
  /// S = H P H^T + R of one pairing.
  Eigen::Matrix2d innovationCov(const Pairing& a) const { return cross(a, a) + R; }
};

/// Result codes in an association vector besides landmark indices.
constexpr int kUnassociated = -1;  ///< no landmark (clutter, or ambiguous: between the gate and the new-landmark bound)
constexpr int kNewLandmark = -2;   ///< to be added to the map (SLAM)

struct AssociationOptions {
  double gateProb = 0.99;            ///< individual and joint chi-square gate probability
  bool newLandmarks = false;         ///< SLAM: observations beyond newLandmarkProb of every landmark are new
  double newLandmarkProb = 0.9999;   ///< ... their smallest D^2 above chi2_2(this)
  size_t jcbbMaxObs = 14;            ///< observations searched by JCBB (nearest first); the rest go to NN
  size_t jcbbMaxNodes = 200000;      ///< node limit of the JCBB search
};

struct AssociationResult {
  std::vector<int> assoc;            ///< per observation: landmark index, kUnassociated or kNewLandmark
  double jointNis = 0;               ///< joint NIS of the pairings (JCBB) or sum of individual D^2 (NN)
  int dof = 0;
  size_t nodes = 0;                  ///< JCBB nodes visited
  bool nodeLimitHit = false;         ///< JCBB stopped at jcbbMaxNodes: the result is the best found so far
};

/// Association with cached chi-square thresholds. `candidates[j]` are the hypotheses of observation j
/// (any order; each with d2 filled by `fillDistance`).
class DataAssociator {
 public:
  explicit DataAssociator(AssociationOptions opt = {});
  const AssociationOptions& options() const { return opt_; }
  /// chi2_{dof}(gateProb), cached.
  double gate(int dof) const;
  double newLandmarkGate() const { return newGate_; }
  /// Computes p.d2 = nu^T S^-1 nu.
  static void fillDistance(Pairing& p, const AssociationCovariance& c);

  /// Nearest neighbour within the individual gate, each landmark used at most once (closest pairs first).
  AssociationResult nearestNeighbour(const std::vector<std::vector<Pairing>>& candidates,
                                     const AssociationCovariance& c) const;
  /// JCBB: the largest set of jointly compatible pairings (joint NIS within chi2_{2k}), ties broken by the
  /// smaller joint NIS; observations are searched by ascending sortKey (e.g. range) when given, and those beyond
  /// jcbbMaxObs are left to NN against the landmarks JCBB left unused. nodeLimitHit says when the search was cut.
  AssociationResult jcbb(const std::vector<std::vector<Pairing>>& candidates, const AssociationCovariance& c,
                         const std::vector<double>* sortKey = nullptr) const;
  /// Joint NIS of the given pairings (one per entry, all used).
  double jointNis(const std::vector<const Pairing*>& pairs, const AssociationCovariance& c) const;

 private:
  void markNew(const std::vector<std::vector<Pairing>>& candidates, AssociationResult& r) const;
  AssociationOptions opt_;
  std::vector<double> gates_;  // index dof
  double newGate_;
};

// --- Localization on a known landmark map (3x3 robot covariance): the same code through these helpers. ---

struct AssociationProblem {
  Pose2 x;                    ///< predicted robot pose
  Eigen::Matrix3d P;          ///< its covariance
  Pose2 sensor;               ///< sensor on the robot
  Eigen::Matrix2d R;          ///< observation noise (range, bearing)
  const LandmarkMap* map = nullptr;
  std::vector<RangeBearingObs> obs;
  double gateProb = 0.99;     ///< chi-square gate probability
};

/// Squared Mahalanobis distance of observation j against landmark index l, with the observation noise `R`
/// (default: the problem's).
double individualDistance(const AssociationProblem& p, size_t j, size_t l, const Eigen::Matrix2d* R = nullptr);

/// Nearest neighbour within the individual gate, each landmark used at most once (closest pairs first).
/// Returns per observation the landmark index or -1.
std::vector<int> associateNearestNeighbour(const AssociationProblem& p);

/// JCBB: the largest set of pairings that is jointly compatible (joint NIS within the chi-square gate of
/// 2k dof); ties broken by the smaller joint NIS. Observations beyond `maxObs` (sorted by range) are left to NN.
std::vector<int> associateJcbb(const AssociationProblem& p, size_t maxObs = 14);

/// Joint NIS of a hypothesis (pairs with -1 skipped); dof written to `dof`.
double jointNis(const AssociationProblem& p, const std::vector<int>& assoc, int* dof = nullptr);

}  // namespace amr::localization
