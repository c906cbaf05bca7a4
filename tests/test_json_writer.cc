// The streaming writer against nlohmann's own dump(), and the streamed budget against its tree.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "budget/budget.h"
#include "budget/budget_json.h"
#include "models/json_writer.h"
#include "models/units.h"

namespace isu {
namespace {

// Writes `j` through the writer, member by member: an object's members in the tree's order.
void write_tree_by_hand(JsonWriter& w, const nlohmann::json& j) {
  if (j.is_object()) {
    w.begin_object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      w.key(it.key());
      write_tree_by_hand(w, it.value());
    }
    w.end_object();
  } else if (j.is_array()) {
    w.begin_array();
    for (const auto& e : j) write_tree_by_hand(w, e);
    w.end_array();
  } else if (j.is_number_float()) {
    w.number(j.get<double>());
  } else if (j.is_number_integer()) {
    w.integer(j.get<long long>());
  } else if (j.is_boolean()) {
    w.boolean(j.get<bool>());
  } else {
    w.string(j.get<std::string>());
  }
}

double random_double(std::mt19937_64& rng) {
  switch (rng() % 6) {
    case 0: {  // any finite bit pattern: subnormals, huge, tiny
      double d;
      do {
        const std::uint64_t bits = rng();
        std::memcpy(&d, &bits, sizeof d);
      } while (!std::isfinite(d));
      return d;
    }
    case 1: return double(std::int64_t(rng() % 2001) - 1000);  // integral values: "3.0"
    case 2: return (rng() % 2) ? 0.0 : -0.0;
    case 3: return std::ldexp(double(rng() % 1000000), -int(rng() % 80));
    default: return std::uniform_real_distribution<double>(-1e6, 1e6)(rng) * std::pow(10.0, double(int(rng() % 40) - 20));
  }
}

std::string random_string(std::mt19937_64& rng) {
  static const char* const pieces[] = {"gyro1.bias", "a", "\"quoted\"", "back\\slash", "tab\there", "new\nline", "\x01\x1f",
                                       "deg/h/g^2", "\xc2\xb0 degree", "\xe2\x80\x94 dash", "", "case4", "dTTt_12", "~/x"};
  std::string s;
  for (std::size_t i = 0, n = rng() % 3 + 1; i < n; ++i) s += pieces[rng() % (sizeof pieces / sizeof *pieces)];
  return s;
}

nlohmann::json random_tree(std::mt19937_64& rng, int depth) {
  const int kind = int(rng() % (depth > 3 ? 4 : 6));
  switch (kind) {
    case 0: return random_double(rng);
    case 1: return std::int64_t(rng() % 200) - 100;
    case 2: return random_string(rng);
    case 3: return bool(rng() % 2);
    case 4: {
      nlohmann::json a = nlohmann::json::array();
      for (std::size_t i = 0, n = rng() % 5; i < n; ++i) a.push_back(random_tree(rng, depth + 1));
      return a;
    }
    default: {
      nlohmann::json o = nlohmann::json::object();
      for (std::size_t i = 0, n = rng() % 6; i < n; ++i) o[random_string(rng)] = random_tree(rng, depth + 1);
      return o;
    }
  }
}

TEST(JsonWriter, WritesWhatNlohmannDumpWritesForRandomDocuments) {
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 2000; ++trial) {
    const nlohmann::json j = random_tree(rng, 0);
    std::string text;
    JsonWriter w(text);
    write_tree_by_hand(w, j);
    EXPECT_TRUE(w.complete());
    ASSERT_EQ(text, j.dump()) << "trial " << trial;
    EXPECT_TRUE(w.first_non_finite().empty());
  }
}

TEST(JsonWriter, EveryDoubleRoundTripsAsNlohmannWritesIt) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 20000; ++i) {
    const double d = random_double(rng);
    std::string text;
    JsonWriter(text).number(d);
    ASSERT_EQ(text, nlohmann::json(d).dump());
    ASSERT_EQ(std::signbit(nlohmann::json::parse(text).get<double>()), std::signbit(d));
    ASSERT_EQ(nlohmann::json::parse(text).get<double>(), d);
  }
}

TEST(JsonWriter, RefusesKeysOutOfTheTreesOrder) {
  std::string text;
  JsonWriter w(text);
  w.begin_object().field("b", 1.0);
  EXPECT_THROW(w.key("a"), std::logic_error);  // "a" sorts before "b": the tree would list it first
  EXPECT_THROW(w.key("b"), std::logic_error);  // a repeated key
  w.key("c");                                   // after "b": allowed
  EXPECT_THROW(w.key("d"), std::logic_error);  // a key while one waits for its value
  w.number(2.0).key("dT").number(1.0);
  EXPECT_THROW(w.key("dTTt_x").number(0.0).key("dT_x").number(0.0).key("dTTt"), std::logic_error);  // 'T' < '_'
}

TEST(JsonWriter, StructuralMistakesAreRefused) {
  std::string text;
  JsonWriter w(text);
  w.begin_array();
  EXPECT_THROW(w.key("x"), std::logic_error);
  EXPECT_THROW(w.end_object(), std::logic_error);
  w.end_array();
  EXPECT_THROW(w.number(1.0), std::logic_error);  // a second root
  std::string t2;
  JsonWriter w2(t2);
  w2.begin_object();
  EXPECT_THROW(w2.number(1.0), std::logic_error);  // a value without its key
}

TEST(JsonWriter, InvalidUtf8IsRefusedAsNlohmannRefusesIt) {
  std::string text;
  JsonWriter w(text);
  EXPECT_THROW(w.string("bad \xff byte"), nlohmann::json::type_error);
}

TEST(JsonWriter, TheFirstNonFiniteNumberIsNamedByItsPointer) {
  std::string text;
  JsonWriter w(text);
  w.begin_object().key("a").begin_array().number(1.0).number(2.0).begin_object().field("x", 1.0).field("y", std::nan(""));
  w.end_object().end_array().field("b", std::numeric_limits<double>::infinity()).end_object();
  EXPECT_EQ(w.first_non_finite(), "/a/2/y");
  EXPECT_EQ(text, R"({"a":[1.0,2.0,{"x":1.0,"y":null}],"b":null})");  // as nlohmann writes them

  nlohmann::json sub = {{"inner", {1.0, std::numeric_limits<double>::quiet_NaN()}}};
  std::string t2;
  JsonWriter w2(t2);
  w2.begin_array().number(0.0).tree(sub).end_array();
  EXPECT_EQ(w2.first_non_finite(), "/1/inner/1");
  std::string where;
  ASSERT_TRUE(find_non_finite(sub, where));
  EXPECT_EQ(where, "/inner/1");

  std::string t3;
  JsonWriter w3(t3);
  w3.number(-std::numeric_limits<double>::infinity());
  EXPECT_EQ(w3.first_non_finite(), "/");
}

BudgetRequest request(std::vector<Method> methods, std::optional<double> dt_s) {
  BudgetRequest req;
  for (int c = 1; c <= 4; ++c) req.orientations.push_back(nominal_case(c, req.earth.latitude_rad));
  req.methods = std::move(methods);
  req.dt_s = dt_s;
  return req;
}

// The streamed budget is the tree's canonical text: parsed and dumped again, it is the same bytes
// (every object's keys in map order, every number in nlohmann's form), for every block the
// document can hold: mirror angles, level's alpha terms, the time parts, the attainable worst case,
// correlations and targets.
TEST(BudgetJsonText, IsTheCanonicalTextOfItsOwnTree) {
  BudgetRequest correlated = request({Method::kLevel, Method::kGyrocompass, Method::kMirror}, 600.0);
  correlated.spec.correlations.push_back({coefficient_index("gyro1.bias"), coefficient_index("gyro2.bias"), 0.5});
  correlated.spec.autocollimator_azimuth_sigma_rad = 2.0 * unit::kArcsec;
  for (const BudgetRequest& req : {request({Method::kLevel, Method::kGyrocompass}, std::nullopt),
                                   request({Method::kLevel, Method::kGyrocompass, Method::kMirror}, 60.0), correlated}) {
    const auto results = run_budget(req);
    NoiseVarianceCache cache(req);
    nlohmann::json targets;
    if (req.dt_s) {
      const BudgetTarget t = parse_budget_target("azimuth=1mrad", "--target");
      targets.push_back(target_answers_to_json(t, results, time_to_target(req, results, t, cache)));
    }
    const std::string text = budget_json_text(req, results, targets);
    const nlohmann::json tree = nlohmann::json::parse(text);
    EXPECT_TRUE(tree.dump() == text);
    EXPECT_EQ(tree["schema"], "isu.budget/1");
    EXPECT_EQ(tree["results"].size(), results.size());
    if (req.dt_s) {
      EXPECT_EQ(tree["targets"], targets);
      EXPECT_TRUE(tree["results"][0]["quantization"].contains("attainable"));
      EXPECT_TRUE(tree["results"][0].contains("parts"));
    }
    nlohmann::json without_targets = tree;
    without_targets.erase("targets");
    EXPECT_TRUE(budget_to_json(req, results) == without_targets);  // (not EXPECT_EQ: it would print 200 kB)
  }
}

TEST(BudgetJsonText, ANonFiniteResultIsRefusedWithItsPointer) {
  const BudgetRequest req = request({Method::kLevel, Method::kGyrocompass}, std::nullopt);
  auto results = run_budget(req);
  results[1].one_sigma.total = std::numeric_limits<double>::quiet_NaN();
  try {
    budget_json_text(req, results);
    FAIL() << "a NaN was written";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "refusing to write a non-finite number at /results/1/one_sigma/total_rotation_arcsec");
  }
}

}  // namespace
}  // namespace isu
