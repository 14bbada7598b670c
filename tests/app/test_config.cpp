// The configuration table, the shipped default.yaml and docs/config.md agree, and bad
// configuration is rejected with a message naming the key.
#include <fstream>
#include <sstream>

#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/config.h"

using uwme::app::Config;
using uwme::app::ConfigError;

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The message of the ConfigError thrown by f, or "" if none.
template <class F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string error_for_set(const std::string& assignment) {
  return config_error([&] {
    Config c;
    c.set_assignment(assignment);
    c.validate();
  });
}

}  // namespace

TEST(Config, DefaultYamlSetsEveryKeyToTheTableDefault) {
  Config from_file;
  from_file.load_yaml_file(std::string(UWME_SOURCE_DIR) + "/configs/default.yaml");
  const Config builtin;
  EXPECT_EQ(from_file.to_json(), builtin.to_json());
  // ... and it really names every key (none left to the built-in default).
  for (const auto& spec : uwme::app::config_keys())
    EXPECT_NE(from_file.origin(spec.key), "default") << spec.key << " missing from configs/default.yaml";
}

TEST(Config, ThesisYamlIsTheThesisAsPublished) {
  // configs/thesis.yaml: the design point of table 6.15 and the host of chapter 4.
  Config thesis;
  thesis.load_yaml_file(std::string(UWME_SOURCE_DIR) + "/configs/thesis.yaml");
  EXPECT_EQ(thesis.get_int("video.width"), 420);  // table 6.7
  EXPECT_EQ(thesis.get_int("video.height"), 288);
  EXPECT_DOUBLE_EQ(thesis.get_double("video.pixel_clock_mhz"), 8.0);
  EXPECT_EQ(thesis.get_int("corner.n_points"), 100);  // table 6.12
  EXPECT_EQ(thesis.get_int("corner.lambda"), 1000);
  EXPECT_EQ(thesis.get_int("corner.p_bits"), 34);  // table 6.2 / 6.12, saturating
  EXPECT_EQ(thesis.get_int("match.corr_window"), 15);  // table 6.13's design point
  EXPECT_EQ(thesis.get_int("match.search_window"), 29);
  EXPECT_EQ(thesis.get_string("match.array"), "yang");
  EXPECT_DOUBLE_EQ(thesis.get_double("match.clock_mhz"), 15.0);
  EXPECT_DOUBLE_EQ(thesis.get_double("pci.clock_mhz"), 33.0);  // §6.3.4
  EXPECT_EQ(thesis.get_string("partition.texture"), "host");
  // The host: texture rejection (L5S5 abs_mean, m = 25, s = 2, w = 7, ε = 0.1), one DLT,
  // no window check, the mosaic controller's overlap rule at 40 %, use first.
  EXPECT_TRUE(thesis.get_bool("host.outlier.enabled"));
  EXPECT_EQ(thesis.get_string("host.outlier.operator"), "L5S5");
  EXPECT_EQ(thesis.get_int("host.outlier.neighbourhood"), 25);
  EXPECT_DOUBLE_EQ(thesis.get_double("host.outlier.epsilon"), 0.1);
  EXPECT_EQ(thesis.get_string("host.homography"), "dlt");
  EXPECT_EQ(thesis.get_string("host.motion_model"), "homography");  // eq. 4.4
  EXPECT_FALSE(thesis.get_bool("host.subpixel"));  // the accelerator's integer positions
  EXPECT_FALSE(thesis.get_bool("host.reanchor"));  // the mosaic controller's chain alone
  EXPECT_DOUBLE_EQ(thesis.get_double("host.refine_px"), 0.0);
  EXPECT_DOUBLE_EQ(thesis.get_double("host.window_margin"), -1.0);
  EXPECT_FALSE(thesis.get_bool("host.predict_velocity"));
  EXPECT_EQ(thesis.get_string("host.reference"), "mosaic");
  EXPECT_DOUBLE_EQ(thesis.get_double("host.overlap_threshold"), 0.4);
  EXPECT_DOUBLE_EQ(thesis.get_double("host.renew_kept_fraction"), 0.0);
  EXPECT_EQ(thesis.get_string("host.mosaic_blend"), "first");
  EXPECT_NO_THROW(thesis.validate());
  // Where the default departs from the thesis (docs/quality.md, "What changed the
  // figures"): the float P register, and the host measured on real and generated footage
  // (window check, consensus instead of texture rejection, an affine model fitted to
  // sub-pixel positions, constant velocity, short baselines between references, renewal
  // by matching success, use last, anchors that close loops).
  const Config builtin;
  const nlohmann::json t = thesis.to_json(), b = builtin.to_json();
  std::vector<std::string> departs;
  for (const auto& spec : uwme::app::config_keys()) {
    const nlohmann::json::json_pointer at("/" + std::regex_replace(spec.key, std::regex("\\."), "/"));
    if (t.at(at) != b.at(at)) departs.push_back(spec.key);
  }
  EXPECT_EQ(departs, (std::vector<std::string>{
                         "corner.p_format", "host.window_margin", "host.outlier.enabled", "host.homography",
                         "host.motion_model", "host.refine_px", "host.subpixel", "host.max_scale_step",
                         "host.predict_velocity", "host.mosaic_blend", "host.reanchor", "host.overlap_threshold",
                         "host.renew_kept_fraction"}));
}

TEST(Config, DefaultsAreTheThesisDesignPointWithTheMeasuredHost) {
  // docs/design.md#configuration / table 6.15: 420×288, N = 100, 15×15 in 29×29,
  // fc = 15 MHz, model rtl; the 34-bit P in float format; the host of docs/quality.md.
  const Config c;
  EXPECT_EQ(c.get_int("video.width"), 420);
  EXPECT_EQ(c.get_int("video.height"), 288);
  EXPECT_EQ(c.get_int("corner.n_points"), 100);
  EXPECT_EQ(c.get_int("corner.lambda"), 1000);
  EXPECT_EQ(c.get_int("match.corr_window"), 15);
  EXPECT_EQ(c.get_int("match.search_window"), 29);
  EXPECT_DOUBLE_EQ(c.get_double("match.clock_mhz"), 15.0);
  EXPECT_EQ(c.get_string("sim.model"), "rtl");
  EXPECT_EQ(c.get_int("corner.p_bits"), 34);
  EXPECT_EQ(c.get_string("corner.p_format"), "float");
  EXPECT_FALSE(c.get_bool("host.outlier.enabled"));
  EXPECT_EQ(c.get_string("host.homography"), "ransac");
  EXPECT_DOUBLE_EQ(c.get_double("host.refine_sigma"), 0.0);
  EXPECT_TRUE(c.get_bool("host.predict_velocity"));
  EXPECT_EQ(c.get_string("host.reference"), "mosaic");
  EXPECT_EQ(c.get_string("host.mosaic_blend"), "last");
  EXPECT_DOUBLE_EQ(c.get_double("host.overlap_threshold"), 0.9);
  EXPECT_EQ(c.get_string("host.motion_model"), "affine");
  EXPECT_TRUE(c.get_bool("host.subpixel"));
  EXPECT_TRUE(c.get_bool("host.reanchor"));
  EXPECT_NO_THROW(c.validate());
}

TEST(Config, DocsConfigMdIsGeneratedFromTheTable) {
  EXPECT_EQ(read_file(std::string(UWME_SOURCE_DIR) + "/docs/config.md"), uwme::app::config_markdown())
      << "regenerate with: build/uwme-sim config --markdown > docs/config.md";
}

TEST(Config, SetOverridesAndParsesTypes) {
  Config c;
  c.set_assignment("match.corr_window=7");
  c.set_assignment("match.search_window=13");
  c.set_assignment("match.prefilter=true");
  c.set_assignment("match.min_score=-1");
  c.set_assignment("host.reference=keyframe");
  EXPECT_EQ(c.get_int("match.corr_window"), 7);
  EXPECT_EQ(c.get_int("match.search_window"), 13);
  EXPECT_TRUE(c.get_bool("match.prefilter"));
  EXPECT_DOUBLE_EQ(c.get_double("match.min_score"), -1.0);
  EXPECT_EQ(c.get_string("host.reference"), "keyframe");
  EXPECT_EQ(c.origin("match.corr_window"), "--set");
  EXPECT_NO_THROW(c.validate());
}

TEST(Config, UnknownKeyIsNamed) {
  const std::string e = error_for_set("match.corr_windw=7");
  EXPECT_NE(e.find("unknown config key 'match.corr_windw'"), std::string::npos) << e;
}

TEST(Config, NonNumberIsNamed) {
  const std::string e = error_for_set("corner.n_points=many");
  EXPECT_NE(e.find("corner.n_points"), std::string::npos) << e;
  EXPECT_NE(e.find("integer"), std::string::npos) << e;
  EXPECT_NE(error_for_set("match.clock_mhz=15MHz").find("match.clock_mhz"), std::string::npos);
  EXPECT_NE(error_for_set("match.corr_window=7.5").find("match.corr_window"), std::string::npos);
}

TEST(Config, EvenWindowsAreRejected) {
  EXPECT_NE(error_for_set("match.corr_window=14").find("match.corr_window"), std::string::npos);
  EXPECT_NE(error_for_set("match.corr_window=14").find("odd"), std::string::npos);
  EXPECT_NE(error_for_set("match.search_window=30").find("match.search_window"), std::string::npos);
}

TEST(Config, TooSmallWindowsAreRejected) {
  EXPECT_NE(error_for_set("match.corr_window=1").find("match.corr_window"), std::string::npos);
  EXPECT_NE(error_for_set("match.search_window=3").find("match.search_window"), std::string::npos);
  // Search window not larger than the correlation window.
  const std::string e = config_error([] {
    Config c;
    c.set_assignment("match.corr_window=15");
    c.set_assignment("match.search_window=15");
    c.validate();
  });
  EXPECT_NE(e.find("match.search_window"), std::string::npos) << e;
  EXPECT_NE(e.find("larger"), std::string::npos) << e;
}

// The software model takes chapter 4's 25×25 in 61×61 (thesis 4.4.2); the hardware views
// keep the 64-bit PPE's n ≤ 15 (table 6.6).
TEST(Config, WideWindowsForTheSoftwareModelOnly) {
  Config c;
  c.set_assignment("match.corr_window=25");
  c.set_assignment("match.search_window=61");
  EXPECT_NO_THROW(c.validate());
  EXPECT_NO_THROW(check_view_limits(c, "reference"));
  for (const char* view : {"rtl", "tlm"}) {
    const std::string e = config_error([&] { check_view_limits(c, view); });
    EXPECT_NE(e.find("config key 'match.corr_window'"), std::string::npos) << e;
    EXPECT_NE(e.find(std::string("the ") + view + " model"), std::string::npos) << e;
    EXPECT_NE(e.find("n ≤ 15"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << "one line: " << e;
  }
  c.set_assignment("match.corr_window=15");
  EXPECT_NO_THROW(check_view_limits(c, "rtl"));
  EXPECT_NE(error_for_set("match.corr_window=27").find("out of range [3, 25]"), std::string::npos);
}

TEST(Config, EvalWindowsAreParsedAndChecked) {
  Config c;
  EXPECT_TRUE(eval_windows(c).empty());  // `config`: the match.* keys alone
  c.set_assignment("eval.windows=15/29,25/61");
  const auto w = eval_windows(c);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], std::make_pair(15, 29));
  EXPECT_EQ(w[1], std::make_pair(25, 61));
  for (const char* bad : {"eval.windows=25", "eval.windows=25/61x", "eval.windows=14/29", "eval.windows=27/61",
                          "eval.windows=25/25", "eval.windows=25/65", "eval.windows=15/29,"}) {
    const std::string e = error_for_set(bad);
    EXPECT_NE(e.find("eval.windows"), std::string::npos) << bad << ": " << e;
  }
}

TEST(Config, NonPositivePointCountIsRejected) {
  EXPECT_NE(error_for_set("corner.n_points=0").find("corner.n_points"), std::string::npos);
  EXPECT_NE(error_for_set("corner.n_points=-5").find("corner.n_points"), std::string::npos);
}

TEST(Config, BadChoiceListsTheChoices) {
  const std::string e = error_for_set("host.reference=nearest");
  EXPECT_NE(e.find("host.reference"), std::string::npos);
  EXPECT_NE(e.find("mosaic|keyframe|previous"), std::string::npos) << e;
}

// Waveforms (docs/tracing.md): by default the window runs until the frame is reported to
// the host, as a VCD; the other window and format are choices like any other.
TEST(Config, TraceWindowAndFormat) {
  const Config c;
  EXPECT_EQ(c.get_string("trace.window"), "frame");
  EXPECT_EQ(c.get_string("trace.format"), "vcd");
  const std::string w = error_for_set("trace.window=forever");
  EXPECT_NE(w.find("trace.window"), std::string::npos) << w;
  EXPECT_NE(w.find("frame|periods"), std::string::npos) << w;
  const std::string f = error_for_set("trace.format=lxt");
  EXPECT_NE(f.find("trace.format"), std::string::npos) << f;
  EXPECT_NE(f.find("vcd|fst"), std::string::npos) << f;
}

TEST(Config, YamlErrorsCarryFileAndLine) {
  {
    const std::string e = config_error([] {
      Config c;
      c.load_yaml_text("match:\n  corr_window: 7\n  serch_window: 13\n", "sweep.yaml");
    });
    EXPECT_NE(e.find("sweep.yaml:3"), std::string::npos) << e;
    EXPECT_NE(e.find("match.serch_window"), std::string::npos) << e;
  }
  {
    const std::string e = config_error([] {
      Config c;
      c.load_yaml_text("match:\n  corr_window: [7\n", "bad.yaml");
    });
    EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
    EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
  }
  {
    const std::string e = config_error([] {
      Config c;
      c.load_yaml_text("video:\n  width: wide\n", "v.yaml");
    });
    EXPECT_NE(e.find("v.yaml:2"), std::string::npos) << e;
  }
}

TEST(Config, ImageTooSmallForTheSearchWindow) {
  const std::string e = config_error([] {
    Config c;
    c.set_assignment("video.width=30");
    c.validate();
  });
  EXPECT_NE(e.find("video.width"), std::string::npos) << e;
}

TEST(Config, ResolvedConfigIsNestedJson) {
  Config c;
  c.set_assignment("host.outlier.epsilon=0.2");
  const nlohmann::json j = c.to_json();
  EXPECT_DOUBLE_EQ(j["host"]["outlier"]["epsilon"].get<double>(), 0.2);
  EXPECT_EQ(j["match"]["corr_window"].get<int>(), 15);
  EXPECT_EQ(j["sim"]["model"].get<std::string>(), "rtl");
  // The YAML dump reads back to the same configuration.
  Config back;
  back.load_yaml_text(c.to_yaml(), "dump");
  EXPECT_EQ(back.to_json(), j);
}

// Found by fuzz/fuzz_config (a map key that is itself a list): was an uncaught
// YAML::TypedBadConversion, i.e. "internal error" instead of a config error.
TEST(Config, AKeyThatIsNotANameIsAConfigErrorWithItsLine) {
  for (const char* text : {"video:\n  ? [420]\n  : 1\n", "? {a: 1}\n: 2\n"}) {
    const std::string e = config_error([&] {
      Config c;
      c.load_yaml_text(text, "k.yaml");
    });
    EXPECT_NE(e.find("k.yaml:"), std::string::npos) << e;
    EXPECT_NE(e.find("not a name"), std::string::npos) << e;
  }
}
