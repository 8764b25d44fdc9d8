// The library as a product: one error base, enums by name both ways, models
// valid by construction, studies in the core, the bundled data found.
#include "support.hpp"

#include <cornering/enums.hpp>
#include <cornering/io/io_enums.hpp>

using namespace cornering;

namespace {

template <class E>
void round_trip(std::size_t expected_count) {
  const std::vector<E> values = enum_values<E>();
  CHECK(values.size() == expected_count);
  for (const E e : values) {
    CAPTURE(std::string(to_string(e)));
    CHECK(to_string(e) != "?");
    const std::optional<E> back = from_string<E>(to_string(e));
    REQUIRE(back.has_value());
    CHECK(*back == e);
    CHECK(is_valid(e));
  }
  CHECK_FALSE(from_string<E>("no-such-name").has_value());
}

}  // namespace

TEST_CASE("library: every public enum goes to its name and back", "[library]") {
  round_trip<Differential>(4);
  round_trip<ClutchState>(3);
  round_trip<TyreKind>(3);
  round_trip<TyreModel>(3);
  round_trip<MagicFormulaVersion>(3);
  round_trip<TyreSide>(2);
  round_trip<TyreLimit>(11);
  round_trip<CombinedSlip>(3);
  round_trip<SlipKinematics>(2);
  round_trip<StabilityCriterion>(2);
  round_trip<ManoeuvreKind>(3);
  round_trip<SolveStatus>(7);
  round_trip<Feasibility::Code>(6);
  round_trip<PointKind>(9);
  round_trip<StopReason>(14);
  round_trip<BranchParameter>(2);
  round_trip<MapPlane>(4);
  round_trip<MapStatus>(7);
  round_trip<MapPointKind>(4);
  round_trip<SimulationTest>(5);
  round_trip<SimulationStop>(7);
  round_trip<ColumnType>(5);
  round_trip<OutputError::Kind>(2);
  round_trip<PlotError::Kind>(5);
  // The command line's spellings are these names.
  CHECK(from_string<Differential>("limited-slip") == Differential::limited_slip);
  CHECK(from_string<TyreModel>("linear-first-order") == TyreModel::linear_first_order);
  CHECK(from_string<StabilityCriterion>("spin-held") == StabilityCriterion::spin_held);
  CHECK(from_string<SolveStatus>("beyond-limit") == SolveStatus::beyond_limit);
  // A value cast from an integer outside the enum is no value of it.
  CHECK_FALSE(is_valid(static_cast<Differential>(4)));
  CHECK(from_string<Differential>("custom") == Differential::custom);
  CHECK(to_string(TyreKind::custom) == "custom");
  CHECK_FALSE(is_valid(static_cast<TyreModel>(-1)));
}

TEST_CASE("library: every exception is a cornering::Error, with the library's own words", "[library]") {
  // A vehicle built in code is checked when a Model is made of it.
  Vehicle v = reference_vehicle();
  v.body.mass = -1200.0;
  try {
    const Model m(v);
    FAIL("a negative mass was accepted");
  } catch (const VehicleFileError& e) {
    CHECK(e.key() == "body.mass");
    CHECK(std::string(e.what()).find("vehicle \"compact-rwd\": body.mass: expected vehicle mass m [kg] > 0") == 0);
  }
  CHECK_THROWS_AS(Model(v), Error);
  Vehicle lsd = reference_vehicle();
  lsd.has_limited_slip = false;
  lsd.differential = Differential::limited_slip;
  CHECK_THROWS_AS(Model(lsd), Error);
  ModelOptions bad;
  bad.range.max_abs_beta = -1.0;
  CHECK_THROWS_AS(Model(reference_vehicle(), bad), OptionsError);
  ContinuationOptions c;
  c.max_points = 1;
  CHECK_THROWS_AS(CurveTracer(Model(reference_vehicle()), c), OptionsError);
  CHECK_THROWS_AS(parse_vary("body.mass=1:2"), OptionsError);
  CHECK_THROWS_AS(read_vehicle_file("/no/such/file.toml"), Error);
  CHECK_THROWS_AS(read_tir_file("/no/such/file.tir"), Error);
  CHECK_THROWS_AS(evaluate_tyre(reference_vehicle().rear_tyre, -1.0, 0.0, 0.0, 0.0, 10.0), Error);
  // Messages speak of overrides, not of a command line, unless told otherwise.
  try {
    parse_vehicle(reference_vehicle_toml(), "car", {{"body.mas", "1"}});
    FAIL("an unknown key was accepted");
  } catch (const VehicleFileError& e) {
    const std::string what = e.what();
    CHECK(what.find("--set") == std::string::npos);
    CHECK(what.find("data/vehicles") == std::string::npos);
    CHECK(what.find("an override body.mas=1") == 0);
    CHECK(what.find("did you mean body.mass?") != std::string::npos);
  }
  try {
    parse_vehicle(reference_vehicle_toml(), "car", {{"body.mass", "-1"}}, "--set");
    FAIL("a negative mass was accepted");
  } catch (const VehicleFileError& e) {
    CHECK(std::string(e.what()).find("--set body.mass=-1") == 0);
  }
}

TEST_CASE("library: a Model may leave the plausible scale a file keeps to", "[library]") {
  // A study of Jw -> 0 passes through values no road vehicle has; the physics
  // still holds, and a Model takes them. A file with them is refused.
  Vehicle v = reference_vehicle();
  v.rear_axle.spin_inertia = 1e-4;
  CHECK_NOTHROW(Model(v));
  CHECK_THROWS_AS(validate(v, "car"), VehicleFileError);
  CHECK_NOTHROW(validate(v, "car", false));
}

TEST_CASE("library: a study's variants are vehicles in the core library", "[library][study]") {
  const StudyDesign design({{"body.mass", 1000.0, 1500.0, 3}, {"rear_axle.roll_stiffness", 20000.0, 30000.0, 2}});
  REQUIRE(design.size() == 6);
  const Vehicle base = reference_vehicle();
  std::vector<double> values;
  const Vehicle v = design.vehicle(base, 5, "car", &values);
  CHECK(values == std::vector<double>{1500.0, 30000.0});
  CHECK(v.body.mass == 1500.0);
  CHECK(v.rear_axle.roll_stiffness == 30000.0);
  CHECK(v.front_axle.roll_stiffness == base.front_axle.roll_stiffness);
  // A variant that is no vehicle says which value and where it came from.
  const StudyDesign bad({{"body.mass", -1.0, 1.0, 2}});
  try {
    (void)bad.vehicle(base, 0, "car");
    FAIL("a negative mass was accepted");
  } catch (const VehicleFileError& e) {
    CHECK(std::string(e.what()).find("vary body.mass=-1") == 0);
  }
  // parallel_for in variant order, whatever the threads.
  std::vector<double> masses(design.size());
  std::vector<std::size_t> order;
  parallel_for(
      design.size(), 2, [&](std::size_t i, int) { masses[i] = design.vehicle(base, i).body.mass; },
      [&](std::size_t i) { order.push_back(i); });
  CHECK(order == std::vector<std::size_t>{0, 1, 2, 3, 4, 5});
  CHECK(masses == std::vector<double>{1000, 1000, 1250, 1250, 1500, 1500});
}

TEST_CASE("library: the bundled vehicles are found, by name", "[library]") {
  const std::vector<std::string> names = bundled_vehicles();
  CHECK(std::find(names.begin(), names.end(), "compact_rwd") != names.end());
  CHECK(std::find(names.begin(), names.end(), "sports_rwd_mf61") != names.end());
  CHECK(std::filesystem::is_directory(data_directory() + "/vehicles"));
  CHECK(bundled_vehicle("compact_rwd").name == reference_vehicle().name);
  const Vehicle sports = bundled_vehicle("sports_rwd_mf61");
  CHECK(sports.rear_tyre.kind == TyreKind::property_file);
  try {
    bundled_vehicle("no_such_car");
    FAIL("an unknown name was accepted");
  } catch (const VehicleFileError& e) {
    CHECK(std::string(e.what()).find("there are: compact_rwd") != std::string::npos);
  }
  // CORNERING_DATA_DIR moves it.
  ::setenv("CORNERING_DATA_DIR", "/nowhere", 1);
  CHECK(data_directory() == "/nowhere");
  CHECK(bundled_vehicles() == std::vector<std::string>{"compact_rwd"});
  ::unsetenv("CORNERING_DATA_DIR");
}
