#pragma once
// Correlative scan-to-map search (Olson, "Real-time correlative scan matching", ICRA 2009; the brute-force
// window of Cartographer's RealTimeCorrelativeScanMatcher2D): every pose of a grid of headings and cell offsets
// is scored by the mean, over the beams' endpoints, of exp(-f^2 / 2 s^2), f the endpoint's distance to the nearest
// surface (the likelihood field). Used to re-localize when the EKF has lost track, and for a global initial pose.
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "amr/core/pose2.hpp"
#include "amr/localization/likelihood_field.hpp"
#include "amr/localization/scan_model.hpp"
#include "amr/maps/occupancy_grid.hpp"

namespace amr::localization {

struct CorrelativeSearchOptions {
  double linearWindow = 1.0;    ///< search x, y within +- this (m)
  double angularWindow = 0.8;   ///< and the heading within +- this (rad)
  int maxBeams = 90;            ///< endpoints used (evenly spread over the valid beams)
  int coarseStride = 1;         ///< the coarse lattice scores every coarseStride-th of them (the fine passes all)
  /// The coarse lattice by branch and bound over translation (Hess et al. 2016) instead of scoring every point:
  /// the same best points, fewer scored (false: exhaustive, kept as the reference the tests compare with).
  bool branchAndBound = true;
  int angularSteps = 30;  ///< coarse heading steps each way across angularWindow (never finer than 0.5 deg)
};

struct CorrelativeMatch {
  Pose2 pose;
  double score = 0;  ///< mean per-endpoint score in [0, 1]
  int beams = 0;
};

class CorrelativeMatcher {
 public:
  /// `sigma` (m): width of an endpoint's score around a surface.
  CorrelativeMatcher(const LikelihoodField& field, const maps::OccupancyGrid& map, double sigma = 0.1);

  /// Score of one pose: the mean per-endpoint score, an endpoint past the middle of an obstacle (its ray would have
  /// stopped at the near face) scored by its least depth behind that face, not by its distance to the far one.
  double score(const Scan& scan, const Pose2& pose, int maxBeams = 90) const;
  /// Best pose within the window around `centre`: a coarse lattice (about 12 steps each way, opt.angularSteps in
  /// heading) scored on the max-filtered table (each point bounds the translations of its step) and searched by
  /// branch and bound (opt.branchAndBound), its 4 best separate points refined to one cell and a quarter heading
  /// step and compared by score() (with their neighbours), the best to a sixteenth; candidates are weighted by a
  /// Gaussian prior on their displacement from the centre (sigma 3x the window), so that an ambiguous corridor
  /// keeps the nearest fit. The returned score is the match's own (no prior).
  CorrelativeMatch search(const Scan& scan, const Pose2& centre, const CorrelativeSearchOptions& opt) const;
  /// Builds the tables a search with `opt` uses (else built at the first such search).
  void prepare(const CorrelativeSearchOptions& opt) const;
  /// The `n` best separate poses over every free cell of the map (global initialisation), best first: a lattice of
  /// `linearStep` and heading step `angularStep` scored on the table max-filtered over each lattice cell, its `n`
  /// best points none within 2.5 steps and 2.5 heading steps of a better one, each refined to one cell and a
  /// fraction of the heading step: the hypotheses of a first scan that several places fit.
  std::vector<CorrelativeMatch> globalCandidates(const Scan& scan, size_t n, double linearStep = 0.2,
                                                 double angularStep = 0.0175, int maxBeams = 60) const;
  /// The best of those (globalCandidates with n = 1).
  CorrelativeMatch global(const Scan& scan, double linearStep = 0.2, double angularStep = 0.0175,
                          int maxBeams = 60) const;

 private:
  struct Endpoints {
    std::vector<double> x, y;    // in the robot frame
    std::vector<double> bx, by;  // one cell back along each beam's ray
  };
  /// The endpoints rotated to one heading: their cells relative to the search centre (grid frame).
  struct Heading {
    double th = 0, wR = 1;
    std::vector<int> ix, iy;
    std::vector<ptrdiff_t> lin;  // ix + iy * w_
    int minX = 0, maxX = 0, minY = 0, maxY = 0;
  };
  /// Per-cell bounds for the branch and bound over a coarse lattice of `step` cells: level[L - 1] holds, at a
  /// cell, the maximum of the score over the (2^L - 1) step + 2 (step / 2) + 1 cells each way from step / 2 before
  /// it (so it bounds the 2^L x 2^L lattice points anchored there, each scored on pooled(step / 2)), quantised up
  /// to 1/255; padded by `pad` cells below and step / 2 above.
  struct Pyramid {
    int pad = 0, wp = 0, hp = 0;
    std::vector<std::vector<uint8_t>> level;
  };
  static constexpr size_t kRefined = 4;  // coarse candidates a search refines
  Endpoints endpoints(const Scan& scan, int maxBeams) const;
  void rotate(const Endpoints& e, double cgx, double cgy, double th, Heading& hd) const;
  double sumAt(const std::vector<float>& cells, const Heading& hd, int di, int dj, double sumNeed) const;
  const Pyramid& pyramid(int step) const;
  void branchAndBound(const Endpoints& e, const Pose2& centre, int halfCells, int step, double halfAngle,
                      double angleStep, double sigmaT, double sigmaR, std::vector<CorrelativeMatch>& top) const;
  CorrelativeMatch grid(const Endpoints& e, const Pose2& centre, int halfCells, int cellStep, double halfAngle,
                        double angleStep, const std::vector<uint8_t>* onlyFree, const Pose2* prior, double sigmaT,
                        double sigmaR, const std::vector<float>* table = nullptr,
                        std::vector<CorrelativeMatch>* top = nullptr, double floor = -1,
                        size_t keep = kRefined) const;
  const std::vector<float>& pooled(int h) const;
  double rayScore(const Endpoints& e, const Pose2& pose) const;
  void gridCoords(const Pose2& p, double& gx, double& gy) const;
  int coarseStep(const CorrelativeSearchOptions& opt) const;
  int w_ = 0, h_ = 0;
  double res_ = 0, sigma_ = 0.1;
  Pose2 origin_;
  std::vector<float> score_;    // per cell
  std::vector<uint8_t> free_;   // per cell: free (candidate robot position)
  std::vector<float> field_;    // per cell: the signed distance field's sample
  mutable std::map<int, std::vector<float>> pooled_;  // score_ max-filtered over (2h+1)^2 cells, by h
  mutable std::map<int, Pyramid> pyramids_;            // by coarse step
};

}  // namespace amr::localization
