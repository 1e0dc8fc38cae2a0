#include "vsrrt/servo/servo_params.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// The JSON of the parameters as a YAML document (for the round trip).
YAML::Node ToYaml(const nlohmann::json& j) { return YAML::Load(j.dump()); }

std::string ErrorOf(const std::string& yaml) {
  try {
    ServoParams::FromYaml(YAML::Load(yaml), "servo.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ServoParamsTest, DefaultsAreValidAndDocumented) {
  const ServoParams p;
  EXPECT_NO_THROW(p.Validate());
  EXPECT_EQ(p.features.detector, "surf");
  EXPECT_EQ(p.matching.ratio, 0.5);
  EXPECT_EQ(p.matching.min_matches, 8);
  EXPECT_EQ(p.interaction, InteractionMatrixType::kDesired);
  EXPECT_EQ(p.convergence_threshold_px, 0.5);
}

TEST(ServoParamsTest, JsonRoundTripsThroughYaml) {
  ServoParams p;
  p.features.detector = "orb";
  p.features.max_features = 500;
  p.matching.ratio = 0.7;
  p.matching.max_matches = 100;
  p.interaction = InteractionMatrixType::kMean;
  p.depth_source = DepthSource::kReferenceDepth;
  p.gain = 0.8;
  p.adaptive_gain = true;
  p.max_iterations = 77;
  p.divergence_growth = 1.5;
  p.occlusion_hold_s = 2.5;
  const ServoParams q = ServoParams::FromYaml(ToYaml(p.ToJson()), "round trip");
  EXPECT_EQ(q.ToJson(), p.ToJson());
}

TEST(ServoParamsTest, NestedBlocksStartFromTheServoDefaults) {
  const ServoParams p = ServoParams::FromYaml(YAML::Load("features: {max_features: 300}\nmatching: {cross_check: true}"), "f");
  EXPECT_EQ(p.features.surf_hessian_threshold, ServoParams::DefaultFeatures().surf_hessian_threshold);
  EXPECT_EQ(p.features.max_features, 300);
  EXPECT_EQ(p.matching.ratio, 0.5);
  EXPECT_EQ(p.matching.min_matches, 8);
  EXPECT_TRUE(p.matching.cross_check);
}

TEST(ServoParamsTest, BadValuesNameTheFileAndField) {
  EXPECT_NE(ErrorOf("gain: -1").find("gain = -1"), std::string::npos) << ErrorOf("gain: -1");
  EXPECT_NE(ErrorOf("gain: -1").find("servo.yaml"), std::string::npos);
  EXPECT_NE(ErrorOf("gian: 1").find("unknown field 'gian'"), std::string::npos) << ErrorOf("gian: 1");
  EXPECT_NE(ErrorOf("interaction: sideways").find("sideways"), std::string::npos);
  EXPECT_NE(ErrorOf("depth_source: guess").find("guess"), std::string::npos);
  EXPECT_NE(ErrorOf("max_iterations: many").find("max_iterations"), std::string::npos);
  EXPECT_NE(ErrorOf("matching: {min_matches: 2}").find("min_matches"), std::string::npos);
  EXPECT_NE(ErrorOf("features: {detector: sirf}").find("sirf"), std::string::npos);
  EXPECT_NE(ErrorOf("joint_velocity_fraction: 1.5").find("joint_velocity_fraction"), std::string::npos);
  EXPECT_NE(ErrorOf("gain_at_zero: 1\ngain_at_infinity: 2").find("gain_at_zero"), std::string::npos);
  EXPECT_NE(ErrorOf("occlusion_hold_s: -1").find("occlusion_hold_s = -1"), std::string::npos);
  EXPECT_NE(ErrorOf("[1, 2]").find("must be a map"), std::string::npos);
  EXPECT_EQ(ErrorOf(""), "");  // empty: the defaults
}

TEST(ServoParamsTest, TheOcclusionHoldIsInImagesOfTheControlPeriod) {
  ServoParams p;
  EXPECT_EQ(TooFewMatchesPatience(p), 3) << "no hold: too_few_matches_patience";
  p.occlusion_hold_s = 3.0;
  EXPECT_EQ(TooFewMatchesPatience(p), 90) << "3 s at 30 Hz";
  p.control_period = 0.034;  // 17 physics steps of 2 ms
  EXPECT_EQ(TooFewMatchesPatience(p), 89) << "3 s is 88.2 periods: rounded up";
  p.occlusion_hold_s = 0.05;
  EXPECT_EQ(TooFewMatchesPatience(p), 3) << "never shorter than the patience";
}

TEST(ServoParamsTest, EnumNamesRoundTrip) {
  for (auto t : {InteractionMatrixType::kDesired, InteractionMatrixType::kCurrent, InteractionMatrixType::kMean})
    EXPECT_EQ(ParseInteractionMatrixType(to_string(t)), t);
  for (auto d : {DepthSource::kConstant, DepthSource::kReferenceDepth}) EXPECT_EQ(ParseDepthSource(to_string(d)), d);
  EXPECT_THROW(ParseInteractionMatrixType("Desired"), Error);
}

}  // namespace
}  // namespace vsrrt
