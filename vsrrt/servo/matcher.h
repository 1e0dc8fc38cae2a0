#pragma once
// Descriptor matching: kNN (k = 2, brute force or FLANN), Lowe's ratio test, optional cross-check, a
// RANSAC homography check and keeping the N best; and scoring matches against a known homography.

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/servo/features.h"

namespace vsrrt {

/// A 3x3 homography, row major, mapping homogeneous pixels [px] of one image to another.
using Homography = std::array<double, 9>;

/// How to match; plain data with documented defaults, loadable from YAML.
/// Order of the filters: 2 nearest neighbours -> ratio test -> cross-check -> RANSAC -> N best.
struct MatchParams {
  std::string matcher = "bf";  ///< "bf" (brute force, exact) or "flann" (k-d trees / LSH, approximate).
  /// Lowe's ratio test: keep a match when d1 <= ratio d2 (nearest / second nearest); 1 keeps all.
  /// @pre finite and in (0, 1].
  double ratio = 0.7;
  int max_matches = 0;             ///< Keep the N matches of smallest distance after the other filters; 0 = all.
  bool cross_check = false;        ///< Keep only mutual nearest neighbours.
  bool ransac_homography = false;  ///< Keep only the inliers of a RANSAC homography.
  double ransac_reprojection_px = 3.0;  ///< RANSAC inlier threshold [px]; @pre > 0.
  bool use_laplacian_sign = true;  ///< SURF: compare only descriptors whose Laplacian signs agree.
  int min_matches = 4;             ///< Fewer kept matches gives status kTooFewMatches; @pre >= 0.

  /// Checks the values. @throws vsrrt::Error naming the field and value.
  void Validate() const;
  /// Reads the fields present in `node` (others keep their defaults); `context` names the file in errors.
  static MatchParams FromYaml(const YAML::Node& node, const std::string& context);
  /// All fields, for run records.
  nlohmann::json ToJson() const;
};

/// One correspondence: keypoint `query_idx` of the query set and `train_idx` of the train set.
struct FeatureMatch {
  int query_idx = -1;  ///< Index into the query keypoints.
  int train_idx = -1;  ///< Index into the train keypoints.
  float distance = 0;  ///< Descriptor distance (L2, or Hamming bits for binary descriptors).
  /// Nearest / second-nearest distance; 1 when both are 0 or there is a single candidate, 0 when FLANN's
  /// approximate search found no second neighbour.
  float ratio = 1;
};

/// Outcome of matching.
enum class MatchStatus {
  kOk,              ///< At least min_matches matches kept.
  kNoKeypoints,     ///< One of the two sets has no keypoints or no descriptors.
  kTooFewMatches,   ///< Fewer than min_matches matches kept (or fewer than 4 for RANSAC).
  kNoHomography,    ///< RANSAC found no homography; no match is kept.
};

/// "ok", "no_keypoints", "too_few_matches", "no_homography".
std::string to_string(MatchStatus status);

/// How many matches each stage left.
struct MatchCounts {
  int query_keypoints = 0;    ///< Keypoints of the query set.
  int train_keypoints = 0;    ///< Keypoints of the train set.
  int nearest = 0;            ///< Queries with a nearest neighbour.
  int after_ratio = 0;        ///< After Lowe's ratio test.
  int after_cross_check = 0;  ///< After the cross-check (= after_ratio without it).
  int after_ransac = 0;       ///< After RANSAC (= after_cross_check without it).
  int kept = 0;               ///< After keeping the N best (= matches.size()).
};

/// The matches (sorted by increasing distance), counts per stage, and the RANSAC homography if any.
struct MatchResult {
  MatchStatus status = MatchStatus::kNoKeypoints;
  std::vector<FeatureMatch> matches;  ///< Kept matches, by increasing distance.
  MatchCounts counts;                 ///< Survivors of each stage.
  bool has_homography = false;        ///< RANSAC ran and found one.
  Homography homography{};  ///< Query pixels -> train pixels, when has_homography.
  bool ok() const { return status == MatchStatus::kOk; }  ///< status == kOk.
  /// {status, counts, matches: [{query, train, distance, ratio}], homography?}.
  nlohmann::json ToJson() const;
};

/// Matches each query descriptor to the train set. Binary descriptors use Hamming, float ones L2.
/// @throws vsrrt::Error on invalid parameters or descriptors of different types or lengths.
MatchResult MatchFeatures(const Features& query, const Features& train, const MatchParams& params);

/// Which matches a ground-truth homography confirms.
struct HomographyCheck {
  std::vector<bool> correct;  ///< Per match, in MatchResult order.
  int num_correct = 0;
  double precision = 0;       ///< num_correct / matches (0 when there are none).
};

/// A match is correct when H maps its query point within `tolerance_px` [px] of its train point.
HomographyCheck CheckWithHomography(const std::vector<FeatureMatch>& matches, const Features& query,
                                    const Features& train, const Homography& H_query_to_train,
                                    double tolerance_px = 3.0);

/// Maps a pixel through a homography; false when it lands at infinity or behind.
bool ApplyHomography(const Homography& H, double x, double y, double& x_out, double& y_out);

/// Reads 9 numbers (row major, whitespace separated) from a text file.
/// @throws vsrrt::Error naming the file when it is missing, has not 9 finite numbers, or is singular.
Homography ReadHomography(const std::string& path);

}  // namespace vsrrt
