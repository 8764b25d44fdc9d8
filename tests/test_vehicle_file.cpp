// The vehicle-file reader: the bundled file, every key, and the errors of
// malformed files, overrides (--set) and vehicles built in code.
#include "support.hpp"

#include <cornering/vehicle/vehicle_file.hpp>

#include <fstream>
#include <set>
#include <sstream>
#include <functional>
#include <limits>
#include <sys/stat.h>

namespace {

using cornering::KeyOverride;
using cornering::Vehicle;
using cornering::VehicleFileError;

// ---------------------------------------------------------------------------
// Line-based editing of the reference text, section-aware. Every edit REQUIREs
// that what it edits exists, so a change of the bundled file cannot turn a
// test into one that passes for the wrong reason.

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

std::string trim_left(const std::string& s) {
  const std::size_t i = s.find_first_not_of(" \t");
  return i == std::string::npos ? "" : s.substr(i);
}

bool is_header(const std::string& line) { return trim_left(line).rfind("[", 0) == 0; }

std::string header_name(const std::string& line) {
  const std::string t = trim_left(line);
  return t.substr(1, t.find(']') - 1);
}

bool defines_key(const std::string& line, const std::string& key) {
  const std::string t = trim_left(line);
  if (t.rfind(key, 0) != 0) return false;
  const std::string rest = trim_left(t.substr(key.size()));
  return !rest.empty() && rest[0] == '=';
}

/// Index of the line defining `key` in `section` ("" for the top level).
std::size_t find_key(const std::vector<std::string>& lines, const std::string& section, const std::string& key) {
  std::string current;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (is_header(lines[i])) {
      current = header_name(lines[i]);
      continue;
    }
    if (current == section && defines_key(lines[i], key)) return i;
  }
  FAIL("the reference text has no key " << key << " in section [" << section << "]");
  return 0;
}

/// Replaces the value (and comment) of a key.
std::string set_value(const std::string& text, const std::string& section, const std::string& key,
                      const std::string& value) {
  std::vector<std::string> lines = lines_of(text);
  lines[find_key(lines, section, key)] = key + " = " + value;
  return join(lines);
}

/// Replaces the whole line of a key.
std::string replace_line(const std::string& text, const std::string& section, const std::string& key,
                         const std::string& line) {
  std::vector<std::string> lines = lines_of(text);
  lines[find_key(lines, section, key)] = line;
  return join(lines);
}

std::string remove_key(const std::string& text, const std::string& section, const std::string& key) {
  std::vector<std::string> lines = lines_of(text);
  lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(find_key(lines, section, key)));
  return join(lines);
}

/// Inserts `line` right after the line of `key`.
std::string insert_after(const std::string& text, const std::string& section, const std::string& key,
                         const std::string& line) {
  std::vector<std::string> lines = lines_of(text);
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(find_key(lines, section, key)) + 1, line);
  return join(lines);
}

/// Removes a table: its header and every line up to the next header.
std::string remove_table(const std::string& text, const std::string& section) {
  std::vector<std::string> out;
  bool inside = false, found = false;
  for (const std::string& l : lines_of(text)) {
    if (is_header(l)) {
      inside = header_name(l) == section;
      found = found || inside;
    }
    if (!inside) out.push_back(l);
  }
  REQUIRE(found);
  return join(out);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string reference_text() { return std::string(cornering::reference_vehicle_toml()); }

void require_same(const Vehicle& a, const Vehicle& b) {
  CHECK(a.name == b.name);
  CHECK(a.gravity == b.gravity);
  CHECK(a.body.mass == b.body.mass);
  CHECK(a.body.yaw_inertia == b.body.yaw_inertia);
  CHECK(a.body.cg_to_front_axle == b.body.cg_to_front_axle);
  CHECK(a.body.cg_to_rear_axle == b.body.cg_to_rear_axle);
  CHECK(a.body.cg_height == b.body.cg_height);
  CHECK(a.body.drag_area == b.body.drag_area);
  for (auto axle : {&cornering::Vehicle::front_axle, &cornering::Vehicle::rear_axle}) {
    CHECK((a.*axle).track == (b.*axle).track);
    CHECK((a.*axle).roll_centre_height == (b.*axle).roll_centre_height);
    CHECK((a.*axle).roll_stiffness == (b.*axle).roll_stiffness);
    CHECK((a.*axle).rolling_radius == (b.*axle).rolling_radius);
  }
  CHECK(a.differential == b.differential);
  for (auto tyre : {&cornering::Vehicle::front_tyre, &cornering::Vehicle::rear_tyre}) {
    CHECK((a.*tyre).isotropic.q1 == (b.*tyre).isotropic.q1);
    CHECK((a.*tyre).isotropic.q2 == (b.*tyre).isotropic.q2);
    CHECK((a.*tyre).isotropic.q3 == (b.*tyre).isotropic.q3);
    CHECK((a.*tyre).isotropic.q4 == (b.*tyre).isotropic.q4);
    CHECK((a.*tyre).isotropic.C == (b.*tyre).isotropic.C);
    CHECK((a.*tyre).isotropic.E == (b.*tyre).isotropic.E);
  }
}

std::string exact(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

/// Splits "section.key" into its section ("" at the top level) and leaf.
std::pair<std::string, std::string> split_key(const std::string& dotted) {
  const std::size_t dot = dotted.find('.');
  if (dot == std::string::npos) return {"", dotted};
  return {dotted.substr(0, dot), dotted.substr(dot + 1)};
}

/// Serialises a vehicle through the public key list, in file order.
std::string to_toml(const Vehicle& v) {
  std::string text, section;
  for (const std::string& key : cornering::vehicle_keys()) {
    if (!cornering::vehicle_has_key(v, key)) continue;  // the other tyre kind's keys, an absent optional table
    const auto [sec, leaf] = split_key(key);
    if (sec != section) {
      text += "\n[" + sec + "]\n";
      section = sec;
    }
    std::string value;
    if (key == "name") {
      value = "\"" + v.name + "\"";
    } else if (key == "drivetrain.driven_axle") {
      value = "\"rear\"";
    } else if (key == "drivetrain.differential") {
      value = v.differential == cornering::Differential::locked ? "\"locked\""
              : v.differential == cornering::Differential::open ? "\"open\""
                                                                 : "\"limited-slip\"";
    } else if (key == "front_tyre.property_file" || key == "rear_tyre.property_file") {
      value = "\"" + (key[0] == 'f' ? v.front_tyre : v.rear_tyre).property_file + "\"";
    } else {
      value = exact(cornering::vehicle_value(v, key));
    }
    text += leaf + " = " + value + "\n";
  }
  return text;
}

bool is_text_key(const std::string& key) {
  return key == "name" || key == "drivetrain.driven_axle" || key == "drivetrain.differential" ||
         key == "front_tyre.property_file" || key == "rear_tyre.property_file";
}

}  // namespace

// ---------------------------------------------------------------------------

TEST_CASE("the bundled vehicle file is the reference vehicle", "[vehicle_file]") {
  const std::string path = test::data_file("vehicles/compact_rwd.toml");
  const Vehicle file = cornering::read_vehicle_file(path);
  const Vehicle ref = cornering::reference_vehicle();
  require_same(file, ref);

  // The compiled-in text is the file itself.
  CHECK(test::read_file(path) == reference_text());

  // And the values are those written in it.
  CHECK(ref.name == "compact-rwd");
  CHECK(ref.gravity == 9.81);
  CHECK(ref.body.mass == 1200.0);
  CHECK(ref.body.yaw_inertia == 1700.0);
  CHECK(ref.body.cg_to_front_axle == 1.16);
  CHECK(ref.body.cg_to_rear_axle == 1.34);
  CHECK(ref.body.cg_height == 0.55);
  CHECK(ref.body.drag_area == 0.784);
  CHECK(ref.front_axle.track == 1.45);
  CHECK(ref.front_axle.roll_centre_height == 0.03);
  CHECK(ref.front_axle.roll_stiffness == 36000.0);
  CHECK(ref.front_axle.rolling_radius == 0.30);
  CHECK(ref.rear_axle.track == 1.45);
  CHECK(ref.rear_axle.roll_centre_height == 0.12);
  CHECK(ref.rear_axle.roll_stiffness == 24000.0);
  CHECK(ref.rear_axle.rolling_radius == 0.30);
  CHECK(ref.differential == cornering::Differential::locked);
  CHECK(ref.front_tyre.isotropic.q1 == -1.5e-5);
  CHECK(ref.front_tyre.isotropic.q2 == 1.1);
  CHECK(ref.front_tyre.isotropic.q3 == 40650.0);
  CHECK(ref.front_tyre.isotropic.q4 == 3950.0);
  CHECK(ref.front_tyre.isotropic.C == 1.4);
  CHECK(ref.front_tyre.isotropic.E == -0.5);
  CHECK(ref.rear_tyre.isotropic.q1 == -1.5e-5);
  CHECK(ref.rear_tyre.isotropic.q2 == 1.1);
  CHECK(ref.rear_tyre.isotropic.q3 == 61115.0);
  CHECK(ref.rear_tyre.isotropic.q4 == 3739.0);
  CHECK(ref.rear_tyre.isotropic.C == 1.4);
  CHECK(ref.rear_tyre.isotropic.E == -0.5);

  CHECK_NOTHROW(cornering::validate(ref));
}

TEST_CASE("vehicle_keys lists exactly the keys of the bundled files, in order", "[vehicle_file]") {
  const std::vector<std::string> keys = cornering::vehicle_keys();
  REQUIRE(keys.size() == 44);
  CHECK(keys.front() == "name");
  CHECK(keys.back() == "rear_tyre.inflation_pressure");
  // Each bundled car has every key it can have (isotropic tyres or property
  // files), in this order; between them they have them all.
  const std::string sports = std::string(CORNERING_DATA_DIR) + "/vehicles/sports_rwd_mf61.toml";
  std::set<std::string> seen;
  for (const auto& [text, vehicle] : {std::pair{reference_text(), cornering::reference_vehicle()},
                                      std::pair{read_text(sports), cornering::read_vehicle_file(sports)}}) {
    CAPTURE(vehicle.name);
    const std::vector<std::string> lines = lines_of(text);
    std::size_t previous = 0;
    for (const std::string& key : keys) {
      if (!cornering::vehicle_has_key(vehicle, key)) {
        // Not there: a tyre of the other kind, or pressure left to the file.
        CHECK((key.find("_tyre.") != std::string::npos));
        continue;
      }
      CAPTURE(key);
      const auto [section, leaf] = split_key(key);
      const std::size_t at = find_key(lines, section, leaf);
      CHECK(at > previous);
      previous = at;
      seen.insert(key);
    }
  }
  // All but rear_tyre.inflation_pressure (the sports car's rear uses the file's) and the combined_slip keys (auto).
  CHECK(seen.size() == keys.size() - 3);
  // vehicle_value refuses non-numeric and unknown keys.
  const Vehicle ref = cornering::reference_vehicle();
  CHECK_THROWS_AS(cornering::vehicle_value(ref, "name"), VehicleFileError);
  CHECK_THROWS_AS(cornering::vehicle_value(ref, "body.mas"), VehicleFileError);
  CHECK(cornering::vehicle_value(ref, "rear_tyre.q4") == 3739.0);
  CHECK(cornering::vehicle_value(ref, "rear_axle.spin_inertia") == 1.2);
}

TEST_CASE("a vehicle file without rear_axle.spin_inertia says what to add", "[vehicle_file]") {
  std::string text(cornering::reference_vehicle_toml());
  const std::size_t at = text.find("spin_inertia = 1.2");
  REQUIRE(at != std::string::npos);
  text.erase(at, text.find('\n', at) - at);
  CHECK_THROWS_WITH(cornering::parse_vehicle(text, "old.toml"),
                    "old.toml: rear_axle.spin_inertia: missing key: spin inertia Jw of one rear wheel with its "
                    "half-shaft [kg m^2]; add it to [rear_axle], e.g. spin_inertia = 1.2: the equations of motion "
                    "behind `stable` and `simulate` need it");
  for (const char* bad : {"0", "-1", "1e9", "nan"}) {
    CAPTURE(bad);
    CHECK_THROWS_AS(cornering::parse_vehicle(cornering::reference_vehicle_toml(), "car.toml",
                                             {{"rear_axle.spin_inertia", bad}}),
                    VehicleFileError);
  }
}

TEST_CASE("every key round-trips through parse_vehicle", "[vehicle_file]") {
  const Vehicle ref = cornering::reference_vehicle();

  SECTION("a file written from vehicle_keys/vehicle_value reads back equal") {
    const std::string text = to_toml(ref);
    require_same(cornering::parse_vehicle(text, "<round trip>"), ref);

    Vehicle open = ref;
    open.differential = cornering::Differential::open;
    open.name = "other";
    require_same(cornering::parse_vehicle(to_toml(open), "<round trip>"), open);
  }

  SECTION("changing one numeric key in the text changes that field and nothing else") {
    for (const std::string& key : cornering::vehicle_keys()) {
      if (is_text_key(key) || !cornering::vehicle_has_key(ref, key)) continue;
      CAPTURE(key);
      const auto [section, leaf] = split_key(key);
      const double old_value = cornering::vehicle_value(ref, key);
      const double new_value = old_value == 0.0 ? 0.125 : old_value * 1.0625;
      const Vehicle v = cornering::parse_vehicle(set_value(reference_text(), section, leaf, exact(new_value)), "<edit>");
      for (const std::string& other : cornering::vehicle_keys()) {
        if (is_text_key(other) || !cornering::vehicle_has_key(ref, other)) continue;
        CAPTURE(other);
        CHECK(cornering::vehicle_value(v, other) ==
              (other == key ? new_value : cornering::vehicle_value(ref, other)));
      }
      CHECK(v.name == ref.name);
      CHECK(v.differential == ref.differential);
    }
  }

  SECTION("the text keys") {
    const Vehicle named = cornering::parse_vehicle(set_value(reference_text(), "", "name", "\"my car\""), "<edit>");
    CHECK(named.name == "my car");
    const Vehicle open =
        cornering::parse_vehicle(set_value(reference_text(), "drivetrain", "differential", "\"open\""), "<edit>");
    CHECK(open.differential == cornering::Differential::open);
    Vehicle expected = ref;
    expected.differential = cornering::Differential::open;
    require_same(open, expected);
  }
}

TEST_CASE("integers are accepted for numbers", "[vehicle_file]") {
  std::string text = set_value(reference_text(), "body", "mass", "1200");
  text = set_value(text, "front_axle", "roll_stiffness", "36000");
  text = set_value(text, "front_axle", "roll_centre_height", "0");
  text = set_value(text, "front_tyre", "E", "-1");
  text = set_value(text, "rear_tyre", "C", "1");
  const Vehicle v = cornering::parse_vehicle(text, "<integers>");
  CHECK(v.body.mass == 1200.0);
  CHECK(v.front_axle.roll_stiffness == 36000.0);
  CHECK(v.front_axle.roll_centre_height == 0.0);
  CHECK(v.front_tyre.isotropic.E == -1.0);
  CHECK(v.rear_tyre.isotropic.C == 1.0);
  // TOML's other spellings of numbers.
  CHECK(cornering::parse_vehicle(set_value(reference_text(), "body", "mass", "1_300"), "<x>").body.mass == 1300.0);
  CHECK(cornering::parse_vehicle(set_value(reference_text(), "body", "mass", "1.3e3"), "<x>").body.mass == 1300.0);
  CHECK(cornering::parse_vehicle(set_value(reference_text(), "body", "mass", "+1300"), "<x>").body.mass == 1300.0);
  // Inline tables are the same TOML.
  const std::string inline_body = remove_table(reference_text(), "body");
  const std::string with_inline =
      "body = { mass = 1200.0, yaw_inertia = 1700.0, cg_to_front_axle = 1.16, cg_to_rear_axle = 1.34, "
      "cg_height = 0.55, drag_area = 0.784 }\n";
  // A top-level key must come before the first table header.
  require_same(cornering::parse_vehicle(with_inline + inline_body, "<inline>"), cornering::reference_vehicle());
}

// ---------------------------------------------------------------------------
// Malformed files.

namespace {

struct BadFile {
  const char* what;                                  // the case, for the report
  std::function<std::string(const std::string&)> edit;  // reference text -> bad text
  std::string key;                                   // exact expected key(); "" for syntax errors
  std::vector<std::string> phrases;                  // what() contains each
  std::string locate;  // the whole line the error points at; "" if no line is known
  std::string absent = "";  // what() must not contain this (if not empty)
};

std::function<std::string(const std::string&)> set(std::string section, std::string key, std::string value) {
  return [=](const std::string& t) { return set_value(t, section, key, value); };
}
std::function<std::string(const std::string&)> drop(std::string section, std::string key) {
  return [=](const std::string& t) { return remove_key(t, section, key); };
}
std::function<std::string(const std::string&)> line(std::string section, std::string key, std::string text) {
  return [=](const std::string& t) { return replace_line(t, section, key, text); };
}
std::function<std::string(const std::string&)> add(std::string section, std::string after, std::string text) {
  return [=](const std::string& t) { return insert_after(t, section, after, text); };
}

std::vector<BadFile> bad_files() {
  return {
      // Missing keys, in several sections.
      {"missing name", drop("", "name"), "name", {"missing key", "vehicle name"}, ""},
      {"missing gravity", drop("", "gravity"), "gravity", {"missing key", "gravitational acceleration"}, ""},
      {"missing body.mass", drop("body", "mass"), "body.mass", {"missing key", "vehicle mass m [kg]"}, "",
       "whole table"},
      {"missing front_axle.track", drop("front_axle", "track"), "front_axle.track", {"missing key", "front track"}, ""},
      {"missing rear_axle.roll_stiffness", drop("rear_axle", "roll_stiffness"), "rear_axle.roll_stiffness",
       {"missing key", "rear roll stiffness"}, ""},
      {"missing drivetrain.differential", drop("drivetrain", "differential"), "drivetrain.differential",
       {"missing key", "\"locked\", \"open\" or \"limited-slip\""}, ""},
      {"missing front_tyre.C", drop("front_tyre", "C"), "front_tyre.C", {"missing key", "front tyre shape factor"}, ""},
      {"missing rear_tyre.E", drop("rear_tyre", "E"), "rear_tyre.E", {"missing key", "rear tyre curvature factor"},
       ""},
      // Missing whole tables: the first key of the table is named, with the hint.
      {"missing table [front_tyre]", [](const std::string& t) { return remove_table(t, "front_tyre"); },
       "front_tyre.q1", {"missing key", "the whole table [front_tyre] is missing"}, ""},
      {"missing table [body]", [](const std::string& t) { return remove_table(t, "body"); }, "body.mass",
       {"missing key", "the whole table [body] is missing"}, ""},
      {"missing table [drivetrain]", [](const std::string& t) { return remove_table(t, "drivetrain"); },
       "drivetrain.driven_axle", {"missing key", "the whole table [drivetrain] is missing"}, ""},
      // Unknown keys and tables.
      {"unknown key body.mas", line("body", "mass", "mas = 1200.0"), "body.mas",
       {"unknown key", "did you mean body.mass?"}, "mas = 1200.0"},
      {"unknown top-level key gravty", line("", "gravity", "gravty = 9.81"), "gravty",
       {"unknown key", "did you mean gravity?"}, "gravty = 9.81"},
      {"unknown key rear_tyre.Q3", line("rear_tyre", "q3", "Q3 = 61115.0"), "rear_tyre.Q3",
       {"unknown key", "did you mean rear_tyre.q3?"}, "Q3 = 61115.0"},
      {"unknown key without a close match", add("body", "mass", "colour = \"red\""), "body.colour",
       {"unknown key", "exactly the keys of the schema"}, "colour = \"red\"", "did you mean"},
      {"unknown table [aero]", [](const std::string& t) { return t + "\n[aero]\ncd = 0.3\n"; }, "aero",
       {"unknown table [aero]"}, "[aero]"},
      // Wrong types.
      {"a number for a table", [](const std::string& t) {
         return replace_line(remove_table(t, "body"), "", "gravity", "gravity = 9.81\nbody = 5");
       },
       "body", {"expected the table [body]", "got an integer"}, "body = 5"},
      {"an array of tables for a table", [](const std::string& t) {
         return remove_table(t, "rear_tyre") + "\n[[rear_tyre]]\nq1 = -1.5e-5\n";
       },
       "rear_tyre", {"expected the table [rear_tyre]", "got an array"}, "[[rear_tyre]]"},
      {"a table for a number", [](const std::string& t) { return remove_key(t, "", "gravity") + "\n[gravity]\ng = 9.81\n"; },
       "gravity", {"expected gravitational acceleration g [m/s^2]", "got a table"}, "[gravity]", "unknown"},
      {"string for a number", set("body", "mass", "\"1200\""), "body.mass",
       {"vehicle mass m [kg] as a number", "got a string"}, "mass = \"1200\""},
      {"boolean for a number", set("", "gravity", "true"), "gravity", {"as a number", "got a boolean"},
       "gravity = true"},
      {"array for a number", set("front_axle", "track", "[1.45, 1.45]"), "front_axle.track",
       {"as a number", "got an array"}, "track = [1.45, 1.45]"},
      {"date for a number", set("rear_tyre", "q4", "1979-05-27"), "rear_tyre.q4", {"as a number", "got a date"},
       "q4 = 1979-05-27"},
      {"number for a string", set("", "name", "42"), "name", {"a non-empty string", "got an integer"}, "name = 42"},
      {"number for the differential", set("drivetrain", "differential", "1.0"), "drivetrain.differential",
       {"\"locked\", \"open\" or \"limited-slip\"", "got a number"}, "differential = 1.0"},
      {"empty name", set("", "name", "\"\""), "name", {"non-empty string"}, "name = \"\""},
      // Ranges.
      {"negative mass", set("body", "mass", "-1200.0"), "body.mass", {"vehicle mass m [kg] > 0", "got -1200"},
       "mass = -1200.0"},
      {"zero gravity", set("", "gravity", "0"), "gravity", {"> 0", "got 0"}, "gravity = 0"},
      {"zero yaw inertia", set("body", "yaw_inertia", "0.0"), "body.yaw_inertia",
       {"yaw moment of inertia J [kg m^2] > 0", "got 0"}, "yaw_inertia = 0.0"},
      {"negative yaw inertia", set("body", "yaw_inertia", "-1700.0"), "body.yaw_inertia", {"> 0", "got -1700"},
       "yaw_inertia = -1700.0"},
      {"zero cg height", set("body", "cg_height", "0.0"), "body.cg_height", {"height h of G [m] > 0", "got 0"},
       "cg_height = 0.0"},
      {"zero front track", set("front_axle", "track", "0.0"), "front_axle.track", {"front track t1 [m] > 0", "got 0"},
       "track = 0.0"},
      {"zero rear rolling radius", set("rear_axle", "rolling_radius", "0"), "rear_axle.rolling_radius",
       {"rear rolling radius R2 [m] > 0", "got 0"}, "rolling_radius = 0"},
      {"rear roll centre above the cg", set("rear_axle", "roll_centre_height", "0.6"), "rear_axle.roll_centre_height",
       {"the roll centre must lie below the centre of mass", "body.cg_height = 0.55 m", "got 0.6 m"},
       "roll_centre_height = 0.6"},
      {"front roll centre at the cg height", set("front_axle", "roll_centre_height", "0.55"),
       "front_axle.roll_centre_height", {"the roll centre must lie below the centre of mass", "got 0.55 m"},
       "roll_centre_height = 0.55"},
      {"negative roll stiffness", set("front_axle", "roll_stiffness", "-36000.0"), "front_axle.roll_stiffness",
       {"front roll stiffness k1 [N m/rad] > 0", "got -36000"}, "roll_stiffness = -36000.0"},
      {"negative drag area", set("body", "drag_area", "-0.1"), "body.drag_area", {"drag area", ">= 0", "got -0.1"},
       "drag_area = -0.1"},
      {"q1 > 0", set("front_tyre", "q1", "1e-5"), "front_tyre.q1", {"friction slope q1 [1/N] <= 0", "got 1e-05"},
       "q1 = 1e-5"},
      {"q2 = 0", set("rear_tyre", "q2", "0.0"), "rear_tyre.q2", {"friction at zero load q2 [-] > 0", "got 0"},
       "q2 = 0.0"},
      {"q2 < 0", set("front_tyre", "q2", "-1.1"), "front_tyre.q2", {"> 0", "got -1.1"}, "q2 = -1.1"},
      {"q3 = 0", set("front_tyre", "q3", "0"), "front_tyre.q3", {"largest slip stiffness q3 [N/rad] > 0", "got 0"},
       "q3 = 0"},
      {"q4 < 0", set("rear_tyre", "q4", "-3739.0"), "rear_tyre.q4", {"q4 [N] > 0", "got -3739"}, "q4 = -3739.0"},
      {"C = 0", set("front_tyre", "C", "0.0"), "front_tyre.C", {"shape factor C [-] in (0, 2)", "got 0"}, "C = 0.0"},
      {"C = 2", set("rear_tyre", "C", "2.0"), "rear_tyre.C", {"in (0, 2)", "got 2"}, "C = 2.0"},
      {"E > 1", set("front_tyre", "E", "1.5"), "front_tyre.E", {"curvature factor E [-] <= 1", "got 1.5"},
       "E = 1.5"},
      // Non-finite numbers: TOML spells them inf and nan.
      {"infinite mass", set("body", "mass", "inf"), "body.mass", {"finite", "got inf"}, "mass = inf"},
      {"nan q3", set("rear_tyre", "q3", "nan"), "rear_tyre.q3", {"finite", "got nan"}, "q3 = nan"},
      {"-inf roll-centre height", set("front_axle", "roll_centre_height", "-inf"), "front_axle.roll_centre_height",
       {"as a finite number", "got -inf"}, "roll_centre_height = -inf"},
      // Friction that vanishes before the axle load.
      {"front friction vanishes", set("front_tyre", "q1", "-1e-3"), "front_tyre.q1",
       {"friction q1 Fz + q2 must stay > 0 up to the axle load", "q1 = -0.001"}, "q1 = -1e-3"},
      {"rear friction vanishes", set("rear_tyre", "q1", "-2.1e-4"), "rear_tyre.q1",
       {"friction q1 Fz + q2 must stay > 0 up to the axle load", "q1 = -0.00021"}, "q1 = -2.1e-4"},
      // Drivetrain words.
      {"limited-slip differential", set("drivetrain", "differential", "\"limited\""), "drivetrain.differential",
       {"expected \"locked\", \"open\" or \"limited-slip\"", "got \"limited\""}, "differential = \"limited\""},
      {"front-wheel drive", set("drivetrain", "driven_axle", "\"front\""), "drivetrain.driven_axle",
       {"expected \"rear\"", "got \"front\""}, "driven_axle = \"front\""},
      // TOML syntax errors: no key, but a line and a column.
      {"duplicate key", add("body", "mass", "mass = 1300.0"), "", {"TOML syntax error"}, "mass = 1300.0"},
      {"duplicate table", [](const std::string& t) { return t + "\n[body]\n"; }, "", {"TOML syntax error"},
       "[body]"},
      {"missing value", set("front_axle", "track", "= 1.45"), "", {"TOML syntax error"}, "track = = 1.45"},
      {"unterminated string", set("", "name", "\"compact"), "", {"TOML syntax error"}, "name = \"compact"},
      {"bad number", set("rear_axle", "track", "1.4.5"), "", {"TOML syntax error"}, "track = 1.4.5"},
      // Nothing at all: the first key is missing.
      {"empty file", [](const std::string&) { return std::string(); }, "name", {"missing key", "vehicle name"}, ""},
      {"comments only", [](const std::string&) { return std::string("# nothing\n\n"); }, "name", {"missing key"},
       ""},
  };
}

/// Checks one error against a row; `text` is the file's text (for the line).
void check_error(const VehicleFileError& e, const BadFile& row, const std::string& text, const std::string& source) {
  const std::string what = e.what();
  CAPTURE(what);
  CHECK(e.key() == row.key);
  CHECK(e.file() == source);
  CHECK(what.rfind(source, 0) == 0);  // starts with the file name
  if (!row.key.empty()) CHECK(what.find(row.key + ": ") != std::string::npos);
  for (const std::string& p : row.phrases) {
    CAPTURE(p);
    CHECK(what.find(p) != std::string::npos);
  }
  if (!row.absent.empty()) CHECK(what.find(row.absent) == std::string::npos);
  CHECK(what.find('\n') == std::string::npos);  // one line
  if (row.locate.empty()) {
    CHECK(e.line() == 0);
  } else {
    // The line that is exactly `locate` (the last one, for a repeated header).
    int expected = 0;
    const std::vector<std::string> lines = lines_of(text);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (lines[i] == row.locate) expected = static_cast<int>(i) + 1;
    }
    REQUIRE(expected > 0);
    CHECK(e.line() == expected);
    CHECK(e.column() > 0);
    CHECK(what.find(source + ":" + std::to_string(e.line()) + ":" + std::to_string(e.column()) + ": ") == 0);
  }
}

}  // namespace

TEST_CASE("malformed vehicle files are rejected with the key and what was expected", "[vehicle_file]") {
  const std::vector<BadFile> rows = bad_files();
  REQUIRE(rows.size() >= 30);
  const std::string reference = test::read_file(test::data_file("vehicles/compact_rwd.toml"));
  REQUIRE(!reference.empty());
  test::TempDir dir;
  int n = 0;
  for (const BadFile& row : rows) {
    CAPTURE(row.what);
    const std::string text = row.edit(reference);
    REQUIRE(text != reference);

    // Read from a file...
    const std::string path = dir.write("bad" + std::to_string(n++) + ".toml", text);
    bool thrown = false;
    try {
      cornering::read_vehicle_file(path);
    } catch (const VehicleFileError& e) {
      thrown = true;
      check_error(e, row, text, path);
    }
    CHECK(thrown);

    // ... and from text: the same error.
    thrown = false;
    try {
      cornering::parse_vehicle(text, "<text>");
    } catch (const VehicleFileError& e) {
      thrown = true;
      check_error(e, row, text, "<text>");
    }
    CHECK(thrown);
  }
}

TEST_CASE("vehicle files that cannot be read name the path", "[vehicle_file]") {
  test::TempDir dir;
  const std::string regular = dir.write("regular.toml", reference_text());
  struct Row {
    std::string what;
    std::string path;
    std::string phrase;
  };
  std::vector<Row> rows = {
      {"a directory", dir.path().string(), "is a directory, not a vehicle file"},
      {"a nonexistent file", dir.file("nonexistent.toml"), "cannot open the vehicle file: No such file or directory"},
      {"a path through a regular file", regular + "/x.toml", "cannot open the vehicle file: Not a directory"},
      {"an empty path", "", "cannot open the vehicle file"},
  };
  const std::string locked = dir.write("locked.toml", reference_text());
  if (::geteuid() != 0) {  // root reads anything
    REQUIRE(::chmod(locked.c_str(), 0) == 0);
    rows.push_back({"an unreadable file", locked, "cannot open the vehicle file: Permission denied"});
  }
  CHECK_NOTHROW(cornering::read_vehicle_file(regular));
  for (const Row& row : rows) {
    CAPTURE(row.what);
    bool thrown = false;
    try {
      cornering::read_vehicle_file(row.path);
    } catch (const VehicleFileError& e) {
      thrown = true;
      const std::string what = e.what();
      CAPTURE(what);
      CHECK(e.key().empty());
      CHECK(e.file() == row.path);
      CHECK(e.line() == 0);
      CHECK(what.rfind(row.path + ": ", 0) == 0);
      CHECK(what.find(row.phrase) != std::string::npos);
    }
    CHECK(thrown);
  }
}

// ---------------------------------------------------------------------------
// Overrides.

TEST_CASE("overrides change one value", "[vehicle_file]") {
  const Vehicle ref = cornering::reference_vehicle();
  const std::string text = reference_text();

  SECTION("a number") {
    const Vehicle v = cornering::parse_vehicle(text, "<x>", {{"rear_axle.roll_stiffness", "30000"}});
    CHECK(v.rear_axle.roll_stiffness == 30000.0);
    Vehicle expected = ref;
    expected.rear_axle.roll_stiffness = 30000.0;
    require_same(v, expected);
  }
  SECTION("several, the last one of a key wins") {
    const Vehicle v = cornering::parse_vehicle(
        text, "<x>", {{"body.mass", "1300"}, {"front_tyre.E", "0.25"}, {"gravity", "9.80665"}, {"body.mass", "1250.5"}});
    CHECK(v.body.mass == 1250.5);
    CHECK(v.front_tyre.isotropic.E == 0.25);
    CHECK(v.gravity == 9.80665);
    CHECK(v.rear_tyre.isotropic.E == -0.5);
  }
  SECTION("a word, with or without quotes") {
    CHECK(cornering::parse_vehicle(text, "<x>", {{"drivetrain.differential", "open"}}).differential ==
          cornering::Differential::open);
    CHECK(cornering::parse_vehicle(text, "<x>", {{"drivetrain.differential", "\"open\""}}).differential ==
          cornering::Differential::open);
    CHECK(cornering::parse_vehicle(text, "<x>", {{"name", "renamed"}}).name == "renamed");
  }
  SECTION("a key missing from the file is supplied by the override") {
    const std::string no_mass = remove_key(text, "body", "mass");
    CHECK_THROWS_AS(cornering::parse_vehicle(no_mass, "<x>"), VehicleFileError);
    CHECK(cornering::parse_vehicle(no_mass, "<x>", {{"body.mass", "1200"}}).body.mass == 1200.0);
  }
  SECTION("through read_vehicle_file") {
    const Vehicle v =
        cornering::read_vehicle_file(test::data_file("vehicles/compact_rwd.toml"), {{"front_tyre.q3", "41000.5"}});
    CHECK(v.front_tyre.isotropic.q3 == 41000.5);
    CHECK(v.rear_tyre.isotropic.q3 == ref.rear_tyre.isotropic.q3);
  }
}

TEST_CASE("bad overrides name the key", "[vehicle_file]") {
  struct Row {
    KeyOverride set;
    std::string key;
    std::vector<std::string> phrases;
  };
  const std::vector<Row> rows = {
      {{"body.mas", "1200"}, "body.mas", {"unknown key", "did you mean body.mass?"}},
      {{"unknown.key", "1"}, "unknown.key", {"unknown key"}},
      {{"body", "1"}, "body", {"unknown key"}},
      {{"body.mass", "abc"}, "body.mass", {"vehicle mass m [kg] as a number", "got \"abc\""}},
      {{"body.mass", "12kg"}, "body.mass", {"as a number", "got \"12kg\""}},
      {{"body.mass", ""}, "body.mass", {"as a number", "got \"\""}},
      {{"body.mass", "1e999"}, "body.mass", {"as a number", "got \"1e999\""}},
      {{"body.mass", "-3"}, "body.mass", {"vehicle mass m [kg] > 0", "got -3"}},
      {{"body.mass", "0"}, "body.mass", {"> 0", "got 0"}},
      {{"body.mass", "inf"}, "body.mass", {"finite", "got inf"}},
      {{"front_axle.roll_centre_height", "nan"}, "front_axle.roll_centre_height", {"as a finite number", "got nan"}},
      {{"rear_tyre.C", "2"}, "rear_tyre.C", {"in (0, 2)", "got 2"}},
      {{"front_tyre.q1", "0.001"}, "front_tyre.q1", {"<= 0", "got 0.001"}},
  };
  for (const Row& row : rows) {
    CAPTURE(row.set.first, row.set.second);
    bool thrown = false;
    try {
      cornering::parse_vehicle(reference_text(), "<x>", {row.set}, "--set");
    } catch (const VehicleFileError& e) {
      thrown = true;
      const std::string what = e.what();
      CAPTURE(what);
      CHECK(e.key() == row.key);
      CHECK(e.file() == "--set " + row.set.first + "=" + row.set.second);
      CHECK(what.find(row.key + ": ") != std::string::npos);
      for (const std::string& p : row.phrases) CHECK(what.find(p) != std::string::npos);
    }
    CHECK(thrown);
  }

  SECTION("an override that breaks a cross-check or a word is caught when the file is checked") {
    struct Late {
      KeyOverride set;
      std::string key;
      std::string phrase;
    };
    const std::vector<Late> late = {
        {{"front_axle.roll_centre_height", "1"}, "front_axle.roll_centre_height", "must lie below the centre of mass"},
        {{"front_tyre.q1", "-0.001"}, "front_tyre.q1", "must stay > 0 up to the axle load"},
        {{"drivetrain.differential", "limited"}, "drivetrain.differential", "got \"limited\""},
        {{"drivetrain.driven_axle", "front"}, "drivetrain.driven_axle", "got \"front\""},
        {{"name", "\"\""}, "name", "non-empty string"},
    };
    for (const Late& row : late) {
      CAPTURE(row.set.first, row.set.second);
      bool thrown = false;
      try {
        cornering::parse_vehicle(reference_text(), "<x>", {row.set}, "--set");
      } catch (const VehicleFileError& e) {
        thrown = true;
        CAPTURE(e.what());
        CHECK(e.key() == row.key);
        CHECK(std::string(e.what()).find(row.phrase) != std::string::npos);
      }
      CHECK(thrown);
    }
  }
}

// ---------------------------------------------------------------------------
// validate() on vehicles built in code.

TEST_CASE("validate rejects a vehicle built in code, naming the key", "[vehicle_file]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Row {
    const char* what;
    std::function<void(Vehicle&)> breaks;
    std::string key;
    std::string phrase;
  };
  const std::vector<Row> rows = {
      {"empty name", [](Vehicle& v) { v.name.clear(); }, "name", "non-empty string"},
      {"nan gravity", [=](Vehicle& v) { v.gravity = nan; }, "gravity", "got nan"},
      {"negative mass", [](Vehicle& v) { v.body.mass = -1.0; }, "body.mass", "> 0"},
      {"zero yaw inertia", [](Vehicle& v) { v.body.yaw_inertia = 0.0; }, "body.yaw_inertia", "> 0"},
      {"zero a2", [](Vehicle& v) { v.body.cg_to_rear_axle = 0.0; }, "body.cg_to_rear_axle", "> 0"},
      {"infinite drag", [=](Vehicle& v) { v.body.drag_area = inf; }, "body.drag_area", "got inf"},
      {"zero rear track", [](Vehicle& v) { v.rear_axle.track = 0.0; }, "rear_axle.track", "> 0"},
      {"roll centre above G", [](Vehicle& v) { v.rear_axle.roll_centre_height = 1.0; }, "rear_axle.roll_centre_height",
       "must lie below the centre of mass"},
      {"zero roll stiffness", [](Vehicle& v) { v.front_axle.roll_stiffness = 0.0; }, "front_axle.roll_stiffness",
       "> 0"},
      {"C = 2", [](Vehicle& v) { v.front_tyre.isotropic.C = 2.0; }, "front_tyre.C", "in (0, 2)"},
      {"E > 1", [](Vehicle& v) { v.rear_tyre.isotropic.E = 1.01; }, "rear_tyre.E", "<= 1"},
      {"q4 = 0", [](Vehicle& v) { v.rear_tyre.isotropic.q4 = 0.0; }, "rear_tyre.q4", "> 0"},
      {"friction vanishing", [](Vehicle& v) { v.rear_tyre.isotropic.q1 = -1e-3; }, "rear_tyre.q1",
       "must stay > 0 up to the axle load"},
      {"heavier car: friction vanishing", [](Vehicle& v) { v.body.mass = 100000.0; }, "front_tyre.q1",
       "must stay > 0 up to the axle load"},
  };
  CHECK_NOTHROW(cornering::validate(cornering::reference_vehicle()));
  for (const Row& row : rows) {
    CAPTURE(row.what);
    Vehicle v = cornering::reference_vehicle();
    row.breaks(v);
    bool thrown = false;
    try {
      cornering::validate(v);
    } catch (const VehicleFileError& e) {
      thrown = true;
      const std::string what = e.what();
      CAPTURE(what);
      CHECK(e.key() == row.key);
      CHECK(e.file() == "<vehicle>");
      CHECK(e.line() == 0);
      CHECK(what.rfind("<vehicle>: " + row.key + ": ", 0) == 0);
      CHECK(what.find(row.phrase) != std::string::npos);
    }
    CHECK(thrown);
    // The source names the vehicle in the message.
    try {
      cornering::validate(v, "my car");
      FAIL("validate accepted " << row.what);
    } catch (const VehicleFileError& e) {
      CHECK(e.file() == "my car");
      CHECK(std::string(e.what()).rfind("my car: ", 0) == 0);
    }
  }
}

TEST_CASE("vehicle show prints a vehicle file that reads back to the same car", "[vehicle_file][cli]") {
  test::TempDir dir;
  const std::string sports = test::data_file("vehicles/sports_rwd_mf61.toml");
  struct Case {
    std::vector<std::string> model;
  };
  const std::vector<Case> cases = {
      {{}},
      {{"--set", "body.mass=1234.5", "--set", "name=say \"hi\" \\ there", "--set", "body.wheelbase=2.9"}},
      {{"--vehicle", sports, "--set", "rear_axle.roll_stiffness=31000"}},
      {{"--differential", "open"}},
  };
  int n = 0;
  for (const Case& c : cases) {
    CAPTURE(n);
    std::vector<std::string> show = {"vehicle", "show"};
    show.insert(show.end(), c.model.begin(), c.model.end());
    const test::CliResult shown = test::run_cli(show);
    REQUIRE(shown.exit_code == 0);
    // Written into another folder than the car's: the tyre file is found all the same.
    const std::string file = dir.write("shown" + std::to_string(n++) + ".toml", shown.out);
    // The same car: the same curve, byte for byte, from the file as from the options.
    std::vector<std::string> direct = {"sweep", "--speed", "20", "--ay-max", "6"};
    direct.insert(direct.end(), c.model.begin(), c.model.end());
    const test::CliResult a = test::run_cli(direct);
    const test::CliResult b = test::run_cli({"sweep", "--speed", "20", "--ay-max", "6", "--vehicle", file});
    REQUIRE(a.exit_code == 0);
    CHECK(b.exit_code == 0);
    CHECK(a.out == b.out);
    CHECK(!a.out.empty());
    // And showing the shown file prints it again, unchanged but for nothing.
    const test::CliResult again = test::run_cli({"vehicle", "show", "--vehicle", file});
    CHECK(again.out == shown.out);
  }
  const cornering::Vehicle parsed =
      cornering::read_vehicle_file(dir.file("shown1.toml"));
  CHECK(parsed.name == "say \"hi\" \\ there");
  CHECK(parsed.body.mass == 1234.5);

  // A line break in the name stays inside its string: the comment above it cannot end early.
  const Vehicle tricky = cornering::apply_overrides(cornering::reference_vehicle(),
                                                    {{"name", "x\n[body]\nmass = 1.0"}}, "<test>", "--set");
  const Vehicle back = cornering::parse_vehicle(cornering::vehicle_file_text(tricky), "<shown>");
  CHECK(back.name == tricky.name);
  CHECK(back.body.mass == 1200.0);

  const test::CliResult bad = test::run_cli({"vehicle", "show", "--differential", "limited"});
  CHECK(bad.exit_code == 2);
  const test::CliResult none = test::run_cli({"vehicle"});
  CHECK(none.exit_code == 2);
}

TEST_CASE("derived keys: body.wheelbase keeps the weight distribution, body.front_weight_fraction the wheelbase",
          "[vehicle_file]") {
  const Vehicle base = cornering::reference_vehicle();  // a1 = 1.16, a2 = 1.34, l = 2.5
  const Vehicle longer = cornering::apply_overrides(base, {{"body.wheelbase", "3"}}, "<test>", "--set");
  CHECK(longer.body.cg_to_front_axle + longer.body.cg_to_rear_axle == Approx(3.0).epsilon(1e-15));
  CHECK(longer.body.cg_to_rear_axle / 3.0 == Approx(1.34 / 2.5).epsilon(1e-15));
  const Vehicle front = cornering::apply_overrides(base, {{"body.front_weight_fraction", "0.4"}}, "<test>", "--set");
  CHECK(front.body.cg_to_rear_axle == Approx(1.0).epsilon(1e-15));
  CHECK(front.body.cg_to_front_axle == Approx(1.5).epsilon(1e-15));
  CHECK(cornering::vehicle_value(front, "body.front_weight_fraction") == Approx(0.4).epsilon(1e-15));
  CHECK(cornering::vehicle_value(longer, "body.wheelbase") == Approx(3.0).epsilon(1e-15));
  // Only those two keys move; the derived keys come after the file's keys,
  // whatever their order on the command line.
  const Vehicle both = cornering::apply_overrides(
      base, {{"body.wheelbase", "2.0"}, {"body.cg_to_front_axle", "1.0"}, {"body.mass", "1500"}}, "<test>", "--set");
  CHECK(both.body.mass == 1500.0);
  CHECK(both.body.cg_to_front_axle == Approx(2.0 * 1.0 / 2.34).epsilon(1e-14));
  CHECK(both.body.yaw_inertia == base.body.yaw_inertia);
  // From TOML text (--set on a file) as from a vehicle in memory (--vary).
  const Vehicle parsed = cornering::parse_vehicle(cornering::reference_vehicle_toml(), "<text>",
                                                  {{"body.front_weight_fraction", "0.4"}});
  CHECK(parsed.body.cg_to_rear_axle == front.body.cg_to_rear_axle);
  CHECK(parsed.body.cg_to_front_axle == front.body.cg_to_front_axle);
  // Out of range: named with what is expected.
  CHECK_THROWS_WITH(cornering::apply_overrides(base, {{"body.front_weight_fraction", "1"}}, "<test>", "--vary"),
                    Catch::Contains("body.front_weight_fraction") && Catch::Contains("in (0, 1)"));
  CHECK_THROWS_WITH(cornering::apply_overrides(base, {{"body.wheelbase", "-2"}}, "<test>", "--set"),
                    Catch::Contains("body.wheelbase") && Catch::Contains("> 0"));
  // A study over them: the column holds the varied value; the curve moves.
  const test::CliResult r =
      test::run_cli({"solve", "--speed", "20", "--ay", "4", "--vary", "body.front_weight_fraction=0.45:0.55:3"});
  REQUIRE(r.exit_code == 0);
  const test::Csv csv = test::parse_csv(r.out);
  REQUIRE(csv.rows.size() == 3);
  CHECK(csv.number(0, "body.front_weight_fraction") == 0.45);
  CHECK(csv.number(2, "body.front_weight_fraction") == 0.55);
  // More weight on the front axle: more understeer, a larger delta - l rho at the same ay.
  CHECK(csv.number(0, "delta_minus_l_rho") < csv.number(1, "delta_minus_l_rho"));
  CHECK(csv.number(1, "delta_minus_l_rho") < csv.number(2, "delta_minus_l_rho"));
  const test::CliResult bad = test::run_cli({"solve", "--speed", "20", "--ay", "4", "--set", "body.wheelbase=abc"});
  CHECK(bad.exit_code == 3);
  CHECK(bad.err.find("body.wheelbase") != std::string::npos);
}
