#include "vsrrt/servo/matcher.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// n train features with random unit descriptors at random positions; the query set is the train set seen
// through homography H_qt^-1 (positions) with descriptor noise of amplitudes 0 .. 2 `noise`.
struct SyntheticPair {
  Features query, train;
  Homography H_qt{};
};

SyntheticPair MakePair(int n, float noise, std::uint64_t seed, int dims = 64) {
  SyntheticPair pair;
  cv::RNG rng(seed);
  pair.H_qt = {1.1, 0.1, 12.0, -0.05, 0.95, -7.0, 1e-4, 2e-4, 1.0};
  cv::Mat train(n, dims, CV_32F), query(n, dims, CV_32F), noise_mat(n, dims, CV_32F);
  rng.fill(train, cv::RNG::NORMAL, 0, 1);
  rng.fill(noise_mat, cv::RNG::NORMAL, 0, 1);
  for (int i = 0; i < n; ++i) {
    cv::normalize(train.row(i), train.row(i));
    // Noise from 0 to 2 `noise` over the rows: the noisiest ones end up nearer to another descriptor.
    const float amplitude = noise * 2.0f * float(i % 20) / 19.0f;
    cv::Mat q = train.row(i) + amplitude * noise_mat.row(i) / std::sqrt(float(dims));
    cv::normalize(q, query.row(i));
  }
  pair.query.detector = pair.train.detector = "synthetic";
  pair.query.descriptors = query;
  pair.train.descriptors = train;
  for (int i = 0; i < n; ++i) {
    Keypoint q;
    q.x = float(rng.uniform(0.0, 400.0));
    q.y = float(rng.uniform(0.0, 300.0));
    double x, y;
    ApplyHomography(pair.H_qt, q.x, q.y, x, y);
    Keypoint t = q;
    t.x = float(x);
    t.y = float(y);
    pair.query.keypoints.push_back(q);
    pair.train.keypoints.push_back(t);
  }
  return pair;
}

TEST(MatcherTest, RatioTestIsMonotonicAndOneKeepsAll) {
  const SyntheticPair p = MakePair(300, 1.2f, 1);
  std::size_t previous = 0;
  for (double ratio : {0.3, 0.5, 0.7, 0.8, 1.0}) {
    MatchParams mp;
    mp.ratio = ratio;
    mp.min_matches = 0;
    const MatchResult r = MatchFeatures(p.query, p.train, mp);
    EXPECT_GE(r.matches.size(), previous) << "ratio " << ratio;
    previous = r.matches.size();
    for (const FeatureMatch& m : r.matches) EXPECT_LE(m.ratio, ratio + 1e-6);
    EXPECT_EQ(r.counts.nearest, 300);
    EXPECT_EQ(r.counts.after_ratio, int(r.matches.size()));
  }
  EXPECT_EQ(previous, 300u);
  // Lower ratios keep the more reliable matches.
  MatchParams strict, loose;
  strict.ratio = 0.5;
  loose.ratio = 1.0;
  const auto rs = MatchFeatures(p.query, p.train, strict), rl = MatchFeatures(p.query, p.train, loose);
  const auto cs = CheckWithHomography(rs.matches, p.query, p.train, p.H_qt);
  const auto cl = CheckWithHomography(rl.matches, p.query, p.train, p.H_qt);
  EXPECT_LT(rs.matches.size(), rl.matches.size());
  EXPECT_GT(cs.precision, cl.precision);
  EXPECT_GT(cs.precision, 0.95);
}

TEST(MatcherTest, MaxMatchesKeepsTheNBestByDistance) {
  const SyntheticPair p = MakePair(200, 1.0f, 2);
  MatchParams all;
  all.ratio = 1.0;
  const MatchResult r_all = MatchFeatures(p.query, p.train, all);
  std::vector<float> distances;
  for (const auto& m : r_all.matches) distances.push_back(m.distance);
  std::sort(distances.begin(), distances.end());
  MatchParams best = all;
  best.max_matches = 25;
  const MatchResult r = MatchFeatures(p.query, p.train, best);
  ASSERT_EQ(r.matches.size(), 25u);
  EXPECT_EQ(r.counts.kept, 25);
  EXPECT_EQ(r.counts.after_ransac, 200);
  for (std::size_t i = 0; i < r.matches.size(); ++i) {
    EXPECT_EQ(r.matches[i].distance, distances[i]);  // sorted, and the smallest ones
    if (i > 0) {
      EXPECT_LE(r.matches[i - 1].distance, r.matches[i].distance);
    }
  }
  best.max_matches = 1000;  // more than there are: all
  EXPECT_EQ(MatchFeatures(p.query, p.train, best).matches.size(), 200u);
}

TEST(MatcherTest, RansacRemovesInjectedOutliers) {
  SyntheticPair p = MakePair(200, 0.2f, 3);
  // Move 50 train keypoints far from where the homography puts them: their matches are outliers.
  std::mt19937 rng(4);
  std::vector<bool> outlier(200, false);
  for (int k = 0; k < 50; ++k) {
    const int i = int(rng() % 200);
    outlier[i] = true;
    p.train.keypoints[i].x += 40.0f + float(rng() % 100);
    p.train.keypoints[i].y -= 30.0f + float(rng() % 100);
  }
  const int n_outliers = int(std::count(outlier.begin(), outlier.end(), true));
  MatchParams mp;
  mp.ratio = 0.8;
  const MatchResult plain = MatchFeatures(p.query, p.train, mp);
  ASSERT_EQ(plain.matches.size(), 200u);
  EXPECT_NEAR(CheckWithHomography(plain.matches, p.query, p.train, p.H_qt).precision, 1.0 - n_outliers / 200.0, 1e-9);

  mp.ransac_homography = true;
  const MatchResult r = MatchFeatures(p.query, p.train, mp);
  EXPECT_EQ(r.status, MatchStatus::kOk);
  EXPECT_EQ(r.counts.after_ratio, 200);
  EXPECT_EQ(r.counts.after_ransac, 200 - n_outliers);
  for (const auto& m : r.matches) EXPECT_FALSE(outlier[m.query_idx]) << m.query_idx;
  EXPECT_EQ(CheckWithHomography(r.matches, p.query, p.train, p.H_qt).precision, 1.0);
  ASSERT_TRUE(r.has_homography);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(r.homography[k] / r.homography[8], p.H_qt[k], 1e-3 * std::max(1.0, std::abs(p.H_qt[k])));
}

TEST(MatcherTest, EmptyOrTooFewGiveAStatusNotACrash) {
  const SyntheticPair p = MakePair(20, 0.1f, 5);
  Features empty;
  MatchParams mp;
  EXPECT_EQ(MatchFeatures(empty, p.train, mp).status, MatchStatus::kNoKeypoints);
  EXPECT_EQ(MatchFeatures(p.query, empty, mp).status, MatchStatus::kNoKeypoints);
  EXPECT_EQ(MatchFeatures(empty, empty, mp).status, MatchStatus::kNoKeypoints);
  EXPECT_EQ(to_string(MatchStatus::kNoKeypoints), "no_keypoints");
  EXPECT_EQ(to_string(MatchStatus::kTooFewMatches), "too_few_matches");
  mp.ransac_homography = true;
  EXPECT_EQ(MatchFeatures(empty, p.train, mp).status, MatchStatus::kNoKeypoints);

  // Three matches: too few for the default min_matches (4) and for RANSAC.
  Features q3 = p.query, t3 = p.train;
  q3.keypoints.resize(3);
  q3.descriptors = q3.descriptors.rowRange(0, 3).clone();
  const MatchResult r = MatchFeatures(q3, t3, mp);
  EXPECT_EQ(r.status, MatchStatus::kTooFewMatches);
  mp.ransac_homography = false;
  EXPECT_EQ(MatchFeatures(q3, t3, mp).status, MatchStatus::kTooFewMatches);
  mp.min_matches = 3;
  EXPECT_EQ(MatchFeatures(q3, t3, mp).status, MatchStatus::kOk);

  // A single train descriptor has no second neighbour: ambiguous under any ratio < 1.
  Features t1 = p.train;
  t1.keypoints.resize(1);
  t1.descriptors = t1.descriptors.rowRange(0, 1).clone();
  mp.min_matches = 0;
  mp.ratio = 0.99;
  EXPECT_EQ(MatchFeatures(p.query, t1, mp).matches.size(), 0u);
  mp.ratio = 1.0;
  EXPECT_EQ(MatchFeatures(p.query, t1, mp).matches.size(), 20u);
  mp.matcher = "flann";  // a one-point index: handled, same answer
  EXPECT_EQ(MatchFeatures(p.query, t1, mp).matches.size(), 20u);
  mp.cross_check = true;
  EXPECT_EQ(MatchFeatures(t1, p.query, mp).matches.size(), 1u);
}

TEST(MatcherTest, BinaryDescriptorsUseHamming) {
  cv::RNG rng(6);
  Features a, b;
  a.descriptors.create(50, 32, CV_8U);
  rng.fill(a.descriptors, cv::RNG::UNIFORM, 0, 256);
  b.descriptors = a.descriptors.clone();
  for (int i = 0; i < 50; ++i) b.descriptors.at<std::uint8_t>(i, i % 32) ^= 0x05;  // flip two bits
  a.keypoints.resize(50);
  b.keypoints.resize(50);
  MatchParams mp;
  mp.ratio = 0.5;
  const MatchResult r = MatchFeatures(a, b, mp);
  ASSERT_EQ(r.matches.size(), 50u);
  for (const auto& m : r.matches) {
    EXPECT_EQ(m.query_idx, m.train_idx);
    EXPECT_EQ(m.distance, 2.0f);
  }
  mp.matcher = "flann";
  const MatchResult rf = MatchFeatures(a, b, mp);
  EXPECT_GE(rf.matches.size(), 40u);  // LSH is approximate
  for (const auto& m : rf.matches) EXPECT_EQ(m.query_idx, m.train_idx);
  // Mixed kinds are refused.
  const SyntheticPair p = MakePair(10, 0.1f, 7);
  EXPECT_THROW(MatchFeatures(a, p.train, mp), Error);
}

TEST(MatcherTest, LaplacianSignsSeparateTheCandidates) {
  SyntheticPair p = MakePair(100, 0.3f, 8);
  // Give half of the train keypoints the other sign: their true partners can no longer be matched.
  for (int i = 0; i < 100; ++i) {
    p.query.keypoints[i].laplacian_sign = 1;
    p.train.keypoints[i].laplacian_sign = i < 50 ? 1 : -1;
  }
  MatchParams mp;
  mp.ratio = 1.0;
  const MatchResult r = MatchFeatures(p.query, p.train, mp);
  ASSERT_EQ(r.matches.size(), 100u);
  for (const auto& m : r.matches) EXPECT_EQ(p.train.keypoints[m.train_idx].laplacian_sign, 1);
  mp.use_laplacian_sign = false;
  const MatchResult unsplit = MatchFeatures(p.query, p.train, mp);
  EXPECT_EQ(CheckWithHomography(unsplit.matches, p.query, p.train, p.H_qt).num_correct, 100);
}

TEST(MatcherTest, CrossCheckKeepsMutualNearestNeighbours) {
  // Two queries close to the same train descriptor: only the nearer survives the cross-check.
  Features q, t;
  q.descriptors = (cv::Mat_<float>(3, 2) << 1.0f, 0.0f, 0.9f, 0.1f, 0.0f, 1.0f);
  t.descriptors = (cv::Mat_<float>(2, 2) << 1.0f, 0.0f, 0.0f, 1.0f);
  q.keypoints.resize(3);
  t.keypoints.resize(2);
  MatchParams mp;
  mp.ratio = 1.0;
  mp.min_matches = 0;
  EXPECT_EQ(MatchFeatures(q, t, mp).matches.size(), 3u);
  mp.cross_check = true;
  const MatchResult r = MatchFeatures(q, t, mp);
  ASSERT_EQ(r.matches.size(), 2u);
  EXPECT_EQ(r.counts.after_ratio, 3);
  EXPECT_EQ(r.counts.after_cross_check, 2);
  for (const auto& m : r.matches) EXPECT_NE(m.query_idx, 1);
}

TEST(MatcherTest, FlannAgreesWithBruteForceOnFloatDescriptors) {
  const SyntheticPair p = MakePair(400, 0.8f, 9);
  MatchParams bf, flann;
  flann.matcher = "flann";
  const MatchResult a = MatchFeatures(p.query, p.train, bf), b = MatchFeatures(p.query, p.train, flann);
  EXPECT_NEAR(double(b.matches.size()), double(a.matches.size()), 0.1 * a.matches.size());
  EXPECT_GT(CheckWithHomography(b.matches, p.query, p.train, p.H_qt).precision, 0.95);
}

TEST(MatcherTest, ParamsValidateAndLoad) {
  MatchParams mp;
  for (double bad : {1.5, 0.0, -0.2, double(NAN), double(INFINITY)}) {
    mp.ratio = bad;
    EXPECT_THROW(mp.Validate(), Error) << bad;
  }
  mp = MatchParams{};
  mp.matcher = "knn";
  try {
    mp.Validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("knn"), std::string::npos);
  }
  const MatchParams loaded = MatchParams::FromYaml(YAML::Load("{ratio: 0.5, max_matches: 40, matcher: flann, ransac_homography: true}"), "m.yaml");
  EXPECT_EQ(loaded.ratio, 0.5);
  EXPECT_EQ(loaded.max_matches, 40);
  EXPECT_EQ(loaded.matcher, "flann");
  EXPECT_TRUE(loaded.ransac_homography);
  EXPECT_EQ(loaded.ToJson()["ratio"], 0.5);
  EXPECT_THROW(MatchParams::FromYaml(YAML::Load("{ratio: 2}"), "m.yaml"), Error);
}

TEST(MatcherTest, ReadHomographyNamesTheFile) {
  const std::string dir = testing::TempDir();
  const std::string good = dir + "/h_good.txt", short_file = dir + "/h_short.txt", text = dir + "/h_text.txt";
  std::ofstream(good) << "1 0 5\n0 1 -3\n0 0 1\n";
  std::ofstream(short_file) << "1 0 5 0 1 -3 0 0\n";
  std::ofstream(text) << "1 0 five 0 1 -3 0 0 1\n";
  const Homography H = ReadHomography(good);
  EXPECT_EQ(H[2], 5);
  EXPECT_EQ(H[5], -3);
  double x, y;
  ASSERT_TRUE(ApplyHomography(H, 10, 20, x, y));
  EXPECT_EQ(x, 15);
  EXPECT_EQ(y, 17);
  for (const std::string& path : {short_file, text, dir + "/missing.txt"}) {
    try {
      ReadHomography(path);
      FAIL() << path;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace vsrrt
