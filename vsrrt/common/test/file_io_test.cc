#include "vsrrt/common/file_io.h"

#include <filesystem>

#include <gtest/gtest.h>

namespace vsrrt {
namespace {

std::string TempDir() {
  const auto dir = std::filesystem::temp_directory_path() / ("vsrrt_file_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

TEST(FileIoTest, MissingYamlNamesTheFile) {
  try {
    LoadYamlFile("/nonexistent/scene.yaml");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.yaml"), std::string::npos);
  }
}

TEST(FileIoTest, MalformedYamlNamesFileAndLine) {
  const std::string path = TempDir() + "/bad.yaml";
  WriteFileAtomic(path, "a: [1, 2\nb: }\n");
  try {
    LoadYamlFile(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("line"), std::string::npos);
  }
}

TEST(FileIoTest, FirstInvalidUtf8FindsTheBadByte) {
  EXPECT_EQ(FirstInvalidUtf8(""), std::string::npos);
  EXPECT_EQ(FirstInvalidUtf8("tip_link: right_hand \xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"), std::string::npos);
  EXPECT_EQ(FirstInvalidUtf8("ri\x99\x97hand"), 2u);      // continuation bytes without a lead (the fuzz finding)
  EXPECT_EQ(FirstInvalidUtf8("ab\xC3"), 2u);               // truncated at the end
  EXPECT_EQ(FirstInvalidUtf8("a\xC0\xAF"), 1u);           // overlong '/'
  EXPECT_EQ(FirstInvalidUtf8("a\xED\xA0\x80"), 1u);       // a UTF-16 surrogate
  EXPECT_EQ(FirstInvalidUtf8("a\xF4\x90\x80\x80"), 1u);   // above U+10FFFF
  EXPECT_EQ(FirstInvalidUtf8("a\xE2\x28\xA1"), 1u);       // a bad second byte
}

TEST(FileIoTest, YamlThatIsNotUtf8IsBadInputNamingFileAndLine) {
  const std::string path = TempDir() + "/latin1.yaml";
  WriteFileAtomic(path, "name: ok\ntip_link: ri\x99\x97hand\n");
  try {
    LoadYamlFile(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("latin1.yaml' is not UTF-8 text: an invalid byte 0x99 on line 2"),
              std::string::npos)
        << e.what();
  }
  // UTF-16 with its byte-order mark is YAML too (yaml-cpp converts it).
  WriteFileAtomic(path, std::string("\xFF\xFE" "a\0:\0 \0" "1\0\n\0", 12));
  EXPECT_EQ(LoadYamlFile(path)["a"].as<int>(), 1);
}

TEST(FileIoTest, YamlWithAControlCharacterIsBadInputNamingFileAndLine) {
  // The fuzz finding fuzz/findings/mission_config/planner_name_with_nul.yaml: yaml-cpp read "m\0_s" as
  // "m\xA0s", a string that is not UTF-8 and that run.json could not record.
  const std::string path = TempDir() + "/control.yaml";
  WriteFileAtomic(path, std::string("planner: {planner: RRT}\ntiming: {name: m\0_samples}\n", 51));
  try {
    LoadYamlFile(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("control.yaml' line 2: control character 0x00 is not allowed"), std::string::npos)
        << e.what();
  }
  WriteFileAtomic(path, "a: 1\x03\n");
  EXPECT_THROW(LoadYamlFile(path), Error);
  WriteFileAtomic(path, "a: 1\x7F\n");
  EXPECT_THROW(LoadYamlFile(path), Error);
  // Tabs and Windows line ends are YAML.
  WriteFileAtomic(path, "a:\t1\r\nb: 2\r\n");
  EXPECT_EQ(LoadYamlFile(path)["b"].as<int>(), 2);
}

TEST(FileIoTest, FieldErrorsNameTheField) {
  const YAML::Node node = YAML::Load("size: [1, 2]\nname: box\nx: abc\n");
  EXPECT_THROW(ReadVector3(node, "size", "scene.yaml: objects[0]"), Error);
  try {
    ReadField<double>(node, "x", "scene.yaml: objects[0]");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("abc"), std::string::npos);
  }
  EXPECT_EQ(ReadFieldOr<std::string>(node, "missing", "ctx", "dflt"), "dflt");
  EXPECT_THROW(ReadField<double>(node, "missing", "ctx"), Error);
}

TEST(FileIoTest, FieldsOfANodeThatIsNotAMapAreBadInput) {
  const YAML::Node scalar = YAML::Load("42");
  try {
    ReadField<double>(scalar, "x", "scene.yaml: table");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "scene.yaml: table: expected a map with field 'x', got '42'");
  }
  EXPECT_THROW(ReadFieldOr<double>(YAML::Load("[1, 2]"), "x", "ctx", 0.0), Error);
  EXPECT_EQ(ReadFieldOr<double>(YAML::Load("~"), "x", "ctx", 3.0), 3.0);  // null: nothing given
}

// Found by fuzz/obstacles_fuzzer.cc: nlohmann's out_of_range for 1e400 was not a parse_error, so it
// left the readers as an internal error.
TEST(FileIoTest, JsonThatIsNotValidNamesTheFile) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  for (const char* text : {"{\"a\": [1e400]}", "{ not json", ""}) {
    WriteFileAtomic(dir + "/vsrrt_bad.json", text);
    try {
      LoadJsonFile(dir + "/vsrrt_bad.json");
      FAIL() << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("'" + dir + "/vsrrt_bad.json' is not valid JSON"), std::string::npos)
          << e.what();
    }
  }
  WriteFileAtomic(dir + "/vsrrt_good.json", "{\"a\": [1e300]}");
  EXPECT_EQ(LoadJsonFile(dir + "/vsrrt_good.json")["a"][0].get<double>(), 1e300);
  EXPECT_THROW(LoadJsonFile(dir + "/vsrrt_no_such.json"), Error);
}

TEST(FileIoTest, YamlExceptionsBecomeErrorsNamingFileLineAndColumn) {
  const YAML::Node node = YAML::Load("a: 1\nb: [2, 3]\n");
  try {
    WithYamlErrors("f.yaml", [&] { return node["a"]["c"].as<int>(); });  // a scalar subscripted
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'f.yaml' line 1, column 4: operator[] call on a scalar"), std::string::npos)
        << e.what();
  } catch (const YAML::Exception& e) {
    FAIL() << "yaml-cpp exception leaked: " << e.what();
  }
  EXPECT_EQ(WithYamlErrors("f.yaml", [&] { return node["a"].as<int>(); }), 1);
  EXPECT_THROW(WithYamlErrors("f.yaml", [&] { return node["b"].as<int>(); }), Error);  // a list as a number
}

TEST(FileIoTest, AtomicWriteLeavesNoTemporaryAndRefusesMissingFolder) {
  const std::string dir = TempDir();
  WriteFileAtomic(dir + "/a.txt", "hello");
  EXPECT_EQ(ReadTextFile(dir + "/a.txt"), "hello");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_GE(files, 1);
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.txt.tmp." + std::to_string(::getpid())));
  EXPECT_THROW(WriteFileAtomic(dir + "/no/such/folder/a.txt", "x"), Error);
}

}  // namespace
}  // namespace vsrrt

namespace vsrrt {
namespace {

TEST(CheckFieldsTest, UnknownFieldsAreNamedWithTheKnownOnes) {
  EXPECT_NO_THROW(CheckFields(YAML::Load("{a: 1, b: 2}"), {"a", "b", "c"}, "f.yaml: x"));
  EXPECT_NO_THROW(CheckFields(YAML::Node(), {"a"}, "absent"));
  EXPECT_NO_THROW(CheckFields(YAML::Load("~"), {"a"}, "null"));
  try {
    CheckFields(YAML::Load("{a: 1, d: 2}"), {"a", "b"}, "f.yaml: x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "f.yaml: x: unknown field 'd' (known: a, b)");
  }
  EXPECT_THROW(CheckFields(YAML::Load("[1, 2]"), {"a"}, "seq"), Error);
}

TEST(OverlayYamlTest, GivenFieldsOverTheCallersDefaults) {
  const YAML::Node merged = OverlayYaml({{"a", 1}, {"b", {{"c", 2.5}}}, {"d", "x"}}, YAML::Load("{a: 7}"), "ctx");
  EXPECT_EQ(merged["a"].as<int>(), 7);
  EXPECT_DOUBLE_EQ(merged["b"]["c"].as<double>(), 2.5);
  EXPECT_EQ(merged["d"].as<std::string>(), "x");
  EXPECT_THROW(OverlayYaml({{"a", 1}}, YAML::Load("3"), "ctx"), Error);
}

}  // namespace
}  // namespace vsrrt

namespace vsrrt {
namespace {

TEST(WithErrorContextTest, PrefixesTheContextOnce) {
  EXPECT_EQ(WithErrorContext("f.yaml", [] { return 3; }), 3);
  try {
    WithErrorContext("f.yaml", [] { Throw("gain = {} must be > 0", -1); });
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "f.yaml: gain = -1 must be > 0");
  }
  try {
    WithErrorContext("f.yaml", [] { Throw("f.yaml: servo: unknown field 'x'"); });
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "f.yaml: servo: unknown field 'x'");
  }
}

}  // namespace
}  // namespace vsrrt
