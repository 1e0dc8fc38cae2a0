#include "vsrrt/servo/matcher.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/flann.hpp>

#include "vsrrt/servo/hamming_knn.h"

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {

// A subset of one side's descriptors and the indices they came from.
struct Group {
  cv::Mat descriptors;
  std::vector<int> index;
};

Group TakeRows(const cv::Mat& descriptors, const std::vector<int>& rows) {
  Group g;
  g.index = rows;
  g.descriptors.create(int(rows.size()), descriptors.cols, descriptors.type());
  for (std::size_t i = 0; i < rows.size(); ++i) descriptors.row(rows[i]).copyTo(g.descriptors.row(int(i)));
  return g;
}

cv::Ptr<cv::DescriptorMatcher> MakeMatcher(const std::string& kind, bool binary) {
  if (kind == "flann") {
    if (binary)
      return cv::makePtr<cv::FlannBasedMatcher>(cv::makePtr<cv::flann::LshIndexParams>(12, 20, 2),
                                                cv::makePtr<cv::flann::SearchParams>(64));
    return cv::makePtr<cv::FlannBasedMatcher>(cv::makePtr<cv::flann::KDTreeIndexParams>(4),
                                              cv::makePtr<cv::flann::SearchParams>(64));
  }
  return cv::BFMatcher::create(binary ? cv::NORM_HAMMING : cv::NORM_L2, false);
}

// kNN (k = 2) from query group to train group, ratio test and optional cross-check; appends survivors.
void MatchGroup(const Group& query, const Group& train, const MatchParams& params, bool binary,
                std::vector<FeatureMatch>& out, MatchCounts& counts) {
  if (query.descriptors.empty() || train.descriptors.empty()) return;
  // FLANN's indices want at least as many points as neighbours asked for; tiny sets go brute force.
  const bool flann = params.matcher == "flann" && train.descriptors.rows >= 2;
  std::vector<std::vector<cv::DMatch>> knn;  // fresh for each call
  if (binary && !flann) {
    knn = HammingKnn2(query.descriptors, train.descriptors);  // same answer as BFMatcher, faster
  } else {
    const cv::Ptr<cv::DescriptorMatcher> matcher = MakeMatcher(flann ? "flann" : "bf", binary);
    matcher->knnMatch(query.descriptors, train.descriptors, knn, 2);
  }

  std::vector<FeatureMatch> candidates;
  for (const auto& neighbours : knn) {
    if (neighbours.empty()) continue;
    ++counts.nearest;
    FeatureMatch m;
    m.query_idx = neighbours[0].queryIdx;  // group-local for now
    m.train_idx = neighbours[0].trainIdx;
    m.distance = neighbours[0].distance;
    if (neighbours.size() >= 2)
      m.ratio = neighbours[1].distance > 0 ? neighbours[0].distance / neighbours[1].distance : 1.0f;
    else if (flann)
      m.ratio = 0.0f;  // the approximate search found nothing else nearby: unambiguous
    else
      m.ratio = 1.0f;  // a single candidate: nothing to compare with
    if (double(m.ratio) > params.ratio) continue;  // at ratio 1 every nearest neighbour stays
    candidates.push_back(m);
  }
  counts.after_ratio += int(candidates.size());

  if (params.cross_check && !candidates.empty()) {
    std::vector<std::vector<cv::DMatch>> back;
    const cv::Ptr<cv::DescriptorMatcher> reverse =
        MakeMatcher(params.matcher == "flann" && query.descriptors.rows >= 2 ? "flann" : "bf", binary);
    reverse->knnMatch(train.descriptors, query.descriptors, back, 1);
    std::vector<FeatureMatch> mutual;
    for (const FeatureMatch& m : candidates)
      if (m.train_idx < int(back.size()) && !back[m.train_idx].empty() && back[m.train_idx][0].trainIdx == m.query_idx)
        mutual.push_back(m);
    candidates = std::move(mutual);
  }
  counts.after_cross_check += int(candidates.size());

  for (FeatureMatch m : candidates) {
    m.query_idx = query.index[m.query_idx];
    m.train_idx = train.index[m.train_idx];
    out.push_back(m);
  }
}

bool AllSigned(const Features& f) {
  return !f.keypoints.empty() &&
         std::all_of(f.keypoints.begin(), f.keypoints.end(), [](const Keypoint& k) { return k.laplacian_sign != 0; });
}

void SortByDistance(std::vector<FeatureMatch>& matches) {
  std::stable_sort(matches.begin(), matches.end(), [](const FeatureMatch& a, const FeatureMatch& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.query_idx < b.query_idx);
  });
}

}  // namespace

std::string to_string(MatchStatus status) {
  switch (status) {
    case MatchStatus::kOk: return "ok";
    case MatchStatus::kNoKeypoints: return "no_keypoints";
    case MatchStatus::kTooFewMatches: return "too_few_matches";
    case MatchStatus::kNoHomography: return "no_homography";
  }
  return "unknown";
}

void MatchParams::Validate() const {
  if (matcher != "bf" && matcher != "flann") Throw("matcher '{}' is unknown: valid are bf, flann", matcher);
  if (!std::isfinite(ratio) || ratio <= 0 || ratio > 1) Throw("ratio = {} must be in (0, 1]", ratio);
  if (max_matches < 0) Throw("max_matches = {} must be >= 0 (0 = all)", max_matches);
  if (!std::isfinite(ransac_reprojection_px) || ransac_reprojection_px <= 0)
    Throw("ransac_reprojection_px = {} must be > 0", ransac_reprojection_px);
  if (min_matches < 0) Throw("min_matches = {} must be >= 0", min_matches);
}

MatchParams MatchParams::FromYaml(const YAML::Node& node, const std::string& context) {
  MatchParams p;
  CheckFields(node,
              {"matcher", "ratio", "max_matches", "cross_check", "ransac_homography", "ransac_reprojection_px",
               "use_laplacian_sign", "min_matches"},
              context);
  p.matcher = ReadFieldOr<std::string>(node, "matcher", context, p.matcher);
  p.ratio = ReadFieldOr<double>(node, "ratio", context, p.ratio);
  p.max_matches = ReadFieldOr<int>(node, "max_matches", context, p.max_matches);
  p.cross_check = ReadFieldOr<bool>(node, "cross_check", context, p.cross_check);
  p.ransac_homography = ReadFieldOr<bool>(node, "ransac_homography", context, p.ransac_homography);
  p.ransac_reprojection_px = ReadFieldOr<double>(node, "ransac_reprojection_px", context, p.ransac_reprojection_px);
  p.use_laplacian_sign = ReadFieldOr<bool>(node, "use_laplacian_sign", context, p.use_laplacian_sign);
  p.min_matches = ReadFieldOr<int>(node, "min_matches", context, p.min_matches);
  WithErrorContext(context, [&] { p.Validate(); });
  return p;
}

nlohmann::json MatchParams::ToJson() const {
  return {{"matcher", matcher},
          {"ratio", ratio},
          {"max_matches", max_matches},
          {"cross_check", cross_check},
          {"ransac_homography", ransac_homography},
          {"ransac_reprojection_px", ransac_reprojection_px},
          {"use_laplacian_sign", use_laplacian_sign},
          {"min_matches", min_matches}};
}

nlohmann::json MatchResult::ToJson() const {
  nlohmann::json m = nlohmann::json::array();
  for (const FeatureMatch& x : matches)
    m.push_back({{"query", x.query_idx}, {"train", x.train_idx}, {"distance", x.distance}, {"ratio", x.ratio}});
  nlohmann::json out = {{"status", to_string(status)},
                        {"counts",
                         {{"query_keypoints", counts.query_keypoints},
                          {"train_keypoints", counts.train_keypoints},
                          {"nearest", counts.nearest},
                          {"after_ratio", counts.after_ratio},
                          {"after_cross_check", counts.after_cross_check},
                          {"after_ransac", counts.after_ransac},
                          {"kept", counts.kept}}},
                        {"matches", m}};
  if (has_homography) out["homography"] = homography;
  return out;
}

MatchResult MatchFeatures(const Features& query, const Features& train, const MatchParams& params) {
  params.Validate();
  MatchResult result;
  result.counts.query_keypoints = int(query.keypoints.size());
  result.counts.train_keypoints = int(train.keypoints.size());
  if (query.keypoints.empty() || train.keypoints.empty() || query.descriptors.empty() || train.descriptors.empty()) {
    result.status = MatchStatus::kNoKeypoints;
    return result;
  }
  for (const Features* f : {&query, &train})
    if (f->descriptors.rows != int(f->keypoints.size()))
      Throw("features ({}) have {} keypoints but {} descriptor rows", f->detector, f->keypoints.size(),
            f->descriptors.rows);
  if (query.descriptors.type() != train.descriptors.type() || query.descriptors.cols != train.descriptors.cols)
    Throw("cannot match descriptors of different kinds: {} ({} x {}) and {} ({} x {})", query.detector,
          cv::typeToString(query.descriptors.type()), query.descriptors.cols, train.detector,
          cv::typeToString(train.descriptors.type()), train.descriptors.cols);
  const int depth = query.descriptors.depth();
  if (depth != CV_8U && depth != CV_32F)
    Throw("descriptors of type {} are neither binary (CV_8U) nor float (CV_32F)",
          cv::typeToString(query.descriptors.type()));
  const bool binary = depth == CV_8U;

  // Nearest neighbours and the ratio test, within groups of equal Laplacian sign (SURF) or all at once.
  std::vector<FeatureMatch> matches;
  if (params.use_laplacian_sign && AllSigned(query) && AllSigned(train)) {
    for (int sign : {1, -1}) {
      std::vector<int> q_rows, t_rows;
      for (std::size_t i = 0; i < query.keypoints.size(); ++i)
        if (query.keypoints[i].laplacian_sign == sign) q_rows.push_back(int(i));
      for (std::size_t i = 0; i < train.keypoints.size(); ++i)
        if (train.keypoints[i].laplacian_sign == sign) t_rows.push_back(int(i));
      MatchGroup(TakeRows(query.descriptors, q_rows), TakeRows(train.descriptors, t_rows), params, binary, matches,
                 result.counts);
    }
  } else {
    Group q{query.descriptors, {}}, t{train.descriptors, {}};
    q.index.resize(query.keypoints.size());
    t.index.resize(train.keypoints.size());
    for (std::size_t i = 0; i < q.index.size(); ++i) q.index[i] = int(i);
    for (std::size_t i = 0; i < t.index.size(); ++i) t.index[i] = int(i);
    MatchGroup(q, t, params, binary, matches, result.counts);
  }
  SortByDistance(matches);

  // Geometric check: inliers of a RANSAC homography (deterministic: OpenCV seeds its RANSAC).
  if (params.ransac_homography) {
    if (matches.size() < 4) {
      result.matches = std::move(matches);
      result.counts.after_ransac = result.counts.kept = int(result.matches.size());
      result.status = MatchStatus::kTooFewMatches;
      return result;
    }
    std::vector<cv::Point2f> p_query, p_train;
    for (const FeatureMatch& m : matches) {
      p_query.emplace_back(query.keypoints[m.query_idx].x, query.keypoints[m.query_idx].y);
      p_train.emplace_back(train.keypoints[m.train_idx].x, train.keypoints[m.train_idx].y);
    }
    std::vector<std::uint8_t> inlier;
    const cv::Mat H = cv::findHomography(p_query, p_train, cv::RANSAC, params.ransac_reprojection_px, inlier, 2000, 0.995);
    if (H.empty()) {
      result.status = MatchStatus::kNoHomography;
      return result;
    }
    std::vector<FeatureMatch> kept;
    for (std::size_t i = 0; i < matches.size(); ++i)
      if (inlier[i]) kept.push_back(matches[i]);
    matches = std::move(kept);
    result.has_homography = true;
    for (int k = 0; k < 9; ++k) result.homography[k] = H.at<double>(k / 3, k % 3);
  }
  result.counts.after_ransac = int(matches.size());

  // The N best by distance (already sorted).
  if (params.max_matches > 0 && int(matches.size()) > params.max_matches) matches.resize(params.max_matches);
  result.counts.kept = int(matches.size());
  result.matches = std::move(matches);
  result.status = result.counts.kept >= params.min_matches ? MatchStatus::kOk : MatchStatus::kTooFewMatches;
  return result;
}

bool ApplyHomography(const Homography& H, double x, double y, double& x_out, double& y_out) {
  const double w = H[6] * x + H[7] * y + H[8];
  if (!(w > 1e-12)) return false;
  x_out = (H[0] * x + H[1] * y + H[2]) / w;
  y_out = (H[3] * x + H[4] * y + H[5]) / w;
  return std::isfinite(x_out) && std::isfinite(y_out);
}

HomographyCheck CheckWithHomography(const std::vector<FeatureMatch>& matches, const Features& query,
                                    const Features& train, const Homography& H, double tolerance_px) {
  HomographyCheck check;
  check.correct.reserve(matches.size());
  for (const FeatureMatch& m : matches) {
    const Keypoint& a = query.keypoints.at(m.query_idx);
    const Keypoint& b = train.keypoints.at(m.train_idx);
    double x, y;
    const bool ok = ApplyHomography(H, a.x, a.y, x, y) && std::hypot(x - b.x, y - b.y) <= tolerance_px;
    check.correct.push_back(ok);
    check.num_correct += ok;
  }
  check.precision = matches.empty() ? 0.0 : double(check.num_correct) / double(matches.size());
  return check;
}

Homography ReadHomography(const std::string& path) {
  const std::string text = ReadTextFile(path);
  for (unsigned char c : text)
    if (c != '\n' && c != '\r' && c != '\t' && (c < 32 || c > 126))
      Throw("homography file '{}' is not a text file of 9 numbers", path);
  std::istringstream in(text);
  Homography H{};
  std::string token;
  int n = 0;
  while (in >> token) {
    if (n == 9) Throw("homography file '{}' has more than 9 numbers", path);
    try {
      std::size_t used = 0;
      H[n] = std::stod(token, &used);
      if (used != token.size()) throw std::invalid_argument(token);
    } catch (const std::exception&) {
      Throw("homography file '{}': '{}' is not a number", path, token);
    }
    if (!std::isfinite(H[n])) Throw("homography file '{}': value {} is not finite", path, token);
    ++n;
  }
  if (n != 9) Throw("homography file '{}' has {} numbers, expected 9 (3x3 row major)", path, n);
  const double det = H[0] * (H[4] * H[8] - H[5] * H[7]) - H[1] * (H[3] * H[8] - H[5] * H[6]) +
                     H[2] * (H[3] * H[7] - H[4] * H[6]);
  if (!(std::abs(det) > 1e-12)) Throw("homography file '{}' holds a singular matrix (det = {})", path, det);
  return H;
}

}  // namespace vsrrt
