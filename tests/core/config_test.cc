#include "core/config.h"

#include <fstream>

#include <gtest/gtest.h>

namespace pb {
namespace {

struct Inner {
  double distance = 0.4;
  int views = 6;
  std::string mode = "arc";
  template <class A>
  void Visit(A& a) {
    a("distance", distance, "camera distance (m)", Range{0.05, 3.0});
    a("views", views, "views per target", Range{1, 100});
    a("mode", mode, "path shape", Choices{"arc", "orbit"});
  }
};

struct Outer {
  uint64_t seed = 1;
  std::string name = "default";
  std::vector<double> gates = {5, 10};
  bool flag = false;
  Inner trajectory;
  double lo = 1, hi = 2;
  template <class A>
  void Visit(A& a) {
    a("seed", seed, "root seed");
    a("name", name, "experiment name");
    a("gates", gates, "gates (mm)", Range{0.0, 100.0});
    a("flag", flag, "a switch");
    a("trajectory", trajectory, "scan trajectory");
    a("lo", lo, "lower");
    a("hi", hi, "upper");
  }
  void Validate() const {
    if (lo > hi) throw InputError("lo (" + FormatDouble(lo) + ") must not exceed hi (" + FormatDouble(hi) + ")");
  }
};

struct WithPreset {
  std::string preset = "none";
  double a = 1, b = 2;
  template <class A>
  void Visit(A& v) {
    v("preset", preset, "named set of values");
    v("a", a, "a");
    v("b", b, "b");
  }
  void ApplyPreset(const std::string& name) {
    if (name == "big") {
      a = 10, b = 20;
    } else if (name != "none") {
      throw InputError("unknown preset, expected one of: none, big");
    }
    preset = name;
  }
};

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("pb_config_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string ErrorOf(const std::string& file, const std::vector<std::string>& overrides) {
  try {
    LoadConfig<Outer>(file, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsWhenNoFile) {
  const Outer o = LoadConfig<Outer>("", {});
  EXPECT_EQ(o.seed, 1u);
  EXPECT_DOUBLE_EQ(o.trajectory.distance, 0.4);
}

TEST(Config, FileStatesOnlyWhatDiffers) {
  const auto f = WriteTemp("ok.yaml", "seed: 7\ntrajectory:\n  views: 3\n");
  const Outer o = LoadConfig<Outer>(f, {});
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.trajectory.views, 3);
  EXPECT_DOUBLE_EQ(o.trajectory.distance, 0.4);
}

TEST(Config, UnknownKeyNamesClosestKeyFileAndLine) {
  const auto f = WriteTemp("typo.yaml", "seed: 7\ntrajectory:\n  views: 3\n  distanse: 0.3\n");
  const std::string msg = ErrorOf(f, {});
  EXPECT_NE(msg.find(f + ":4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'trajectory.distanse'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'trajectory.distance'"), std::string::npos) << msg;
}

TEST(Config, MalformedYamlGivesFileLine) {
  const auto f = WriteTemp("bad.yaml", "seed: 7\ntrajectory:\n  views: [1, 2\n");
  const std::string msg = ErrorOf(f, {});
  EXPECT_NE(msg.find(f + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
}

TEST(Config, MissingFile) {
  const std::string msg = ErrorOf("/nonexistent/exp.yaml", {});
  EXPECT_NE(msg.find("/nonexistent/exp.yaml: file not found"), std::string::npos) << msg;
}

TEST(Config, OutOfRangeNamesKeyValueAndRange) {
  const auto f = WriteTemp("range.yaml", "trajectory:\n  distance: 9\n");
  const std::string msg = ErrorOf(f, {});
  EXPECT_NE(msg.find(f + ":2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("trajectory.distance = 9"), std::string::npos) << msg;
  EXPECT_NE(msg.find("must be in [0.05, 3]"), std::string::npos) << msg;
}

TEST(Config, WrongTypeIsAnError) {
  const auto f = WriteTemp("type.yaml", "trajectory:\n  views: many\n");
  EXPECT_NE(ErrorOf(f, {}).find("trajectory.views = 'many': expected an integer"), std::string::npos);
}

TEST(Config, BadChoiceSuggests) {
  const std::string msg = ErrorOf("", {"trajectory.mode=orbitt"});
  EXPECT_NE(msg.find("did you mean 'orbit'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("command line 'trajectory.mode=orbitt'"), std::string::npos) << msg;
}

TEST(Config, OverridesUseDottedPathsAndWin) {
  const auto f = WriteTemp("ov.yaml", "seed: 7\n");
  const Outer o = LoadConfig<Outer>(f, {"seed=9", "trajectory.distance=0.3", "gates=[1,2,3]", "flag=true"});
  EXPECT_EQ(o.seed, 9u);
  EXPECT_DOUBLE_EQ(o.trajectory.distance, 0.3);
  EXPECT_EQ(o.gates.size(), 3u);
  EXPECT_TRUE(o.flag);
}

TEST(Config, UnknownOverrideKeyNamesClosest) {
  const std::string msg = ErrorOf("", {"trajectory.distnce=0.3"});
  EXPECT_NE(msg.find("unknown key 'trajectory.distnce'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'trajectory.distance'"), std::string::npos) << msg;
}

TEST(Config, OverrideRangeErrorNamesCommandLine) {
  const std::string msg = ErrorOf("", {"trajectory.views=0"});
  EXPECT_NE(msg.find("command line 'trajectory.views=0'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("trajectory.views = 0"), std::string::npos) << msg;
}

TEST(Config, ValidateRunsWithOrigin) {
  const auto f = WriteTemp("val.yaml", "lo: 5\n");
  const std::string msg = ErrorOf(f, {});
  EXPECT_NE(msg.find("lo (5.0) must not exceed hi (2.0)"), std::string::npos) << msg;
  EXPECT_NE(msg.find(f), std::string::npos) << msg;
  const std::string ov = ErrorOf("", {"lo=5"});
  EXPECT_NE(ov.find("command line 'lo=5': lo (5.0) must not exceed hi"), std::string::npos) << ov;
}

TEST(Config, ResolvedYamlReadsBackIdentically) {
  Outer o = LoadConfig<Outer>("", {"seed=42", "trajectory.mode=orbit", "trajectory.distance=0.1"});
  const std::string yaml = ToYaml(o);
  const auto f = WriteTemp("resolved.yaml", yaml);
  const Outer back = LoadConfig<Outer>(f, {});
  EXPECT_EQ(ToYaml(back), yaml);
  EXPECT_EQ(back.trajectory.mode, "orbit");
  EXPECT_NE(yaml.find("# camera distance (m)"), std::string::npos) << yaml;
}

TEST(Config, JsonRoundTrip) {
  Outer o;
  o.trajectory.views = 11;
  const Json j = ToJson(o);
  EXPECT_EQ(j["trajectory"]["views"], 11);
  const Outer back = FromJson<Outer>(j, "test.json");
  EXPECT_EQ(back.trajectory.views, 11);
}

TEST(Config, PresetThenOverrides) {
  const WithPreset p = LoadConfig<WithPreset>("", {"preset=big", "b=3"});
  EXPECT_EQ(p.a, 10);
  EXPECT_EQ(p.b, 3);
  // The resolved form reads back to the same values.
  const auto f = WriteTemp("preset.yaml", ToYaml(p));
  const WithPreset back = LoadConfig<WithPreset>(f, {});
  EXPECT_EQ(back.a, 10);
  EXPECT_EQ(back.b, 3);
  try {
    LoadConfig<WithPreset>("", {"preset=huge"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("command line 'preset=huge': preset = 'huge': unknown preset"),
              std::string::npos)
        << e.what();
  }
}

TEST(Config, ClosestKey) {
  EXPECT_EQ(ClosestKey("seeed", {"seed", "name"}), "seed");
  EXPECT_EQ(ClosestKey("zzzzzzzz", {"seed", "name"}), "");
}

}  // namespace
}  // namespace pb
