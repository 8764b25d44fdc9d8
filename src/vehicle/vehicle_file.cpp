// Vehicle files (TOML, toml++): a schema of every key, its type, unit and range.
#include "cornering/vehicle/vehicle_file.hpp"
#include "cornering/error.hpp"

#include "cornering/drivetrain/differential_law.hpp"
#include "cornering/io/input_file.hpp"
#include "cornering/io/text.hpp"
#include "cornering/tyres/tyre_interface.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

namespace cornering {

VehicleFileError::VehicleFileError(std::string file, std::string key, const std::string& message, int line,
                                   int column)
    : Error([&] {
        std::string where = file;
        if (line > 0) where += ":" + std::to_string(line) + (column > 0 ? ":" + std::to_string(column) : "");
        return printable_line(where + ": " + (key.empty() ? "" : key + ": ") + message);
      }()),
      file_(std::move(file)),
      key_(std::move(key)),
      line_(line),
      column_(column) {}

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// An allowed interval, open or closed at each end.
struct Range {
  double lo = -inf;
  bool lo_open = true;
  double hi = inf;
  bool hi_open = true;

  bool contains(double x) const {
    if (!std::isfinite(x)) return false;
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (hi_open ? !(x < hi) : !(x <= hi)) return false;
    return true;
  }
  std::string text() const {
    auto num = [](double x) { return format_short(x); };
    if (lo != -inf && hi != inf) {
      return "in " + std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
    }
    if (lo != -inf) return std::string(lo_open ? "> " : ">= ") + num(lo);
    if (hi != inf) return std::string(hi_open ? "< " : "<= ") + num(hi);
    return "finite";
  }
};

constexpr Range positive{0.0, true, inf, true};
constexpr Range non_negative{0.0, false, inf, true};
constexpr Range non_positive{-inf, true, 0.0, false};
constexpr Range any_finite{};

enum class Kind { number, text };

struct KeySpec {
  const char* key;
  Kind kind;
  const char* what;  // meaning and unit, for messages
  Range range;       // what physics allows (a mass is > 0)
  double* (*field)(Vehicle&);
  Range scale = {};  // what a road vehicle plausibly has: keeps the numbers finite
  const char* missing_hint = nullptr;  // what to add, where a missing key needs more than its name
  /// Where the key may be absent: a table the file may leave out (then none
  /// of its keys is read; --set on its keys needs the table, except for a
  /// table of one key), or the key alone.
  enum class Optional : unsigned char { no, limited_slip, brakes, key };
  Optional optional = Optional::no;
};

#define CORNERING_FIELD(expr) [](Vehicle& v) -> double* { return &v.expr; }

// Every key of a vehicle file, in file order. Ranges carry a physical reason:
// masses, inertia, lengths and stiffnesses are positive; friction falls with
// load (q1 <= 0) from a positive value (q2 > 0); the slip stiffness peaks at a
// positive load (q3, q4 > 0); the Magic Formula shape needs 0 < C < 2 for a
// force that rises and saturates, and E <= 1 for a curve that does not fold.
const KeySpec kSchema[] = {
    {"name", Kind::text, "vehicle name (a non-empty string)", any_finite, nullptr},
    {"gravity", Kind::number, "gravitational acceleration g [m/s^2]", positive, CORNERING_FIELD(gravity), Range{0.1, false, 100.0, false}},
    {"body.mass", Kind::number, "vehicle mass m [kg]", positive, CORNERING_FIELD(body.mass), Range{1.0, false, 1e6, false}},
    {"body.yaw_inertia", Kind::number, "yaw moment of inertia J [kg m^2]", positive,
     CORNERING_FIELD(body.yaw_inertia), Range{1e-2, false, 1e9, false}},
    {"body.cg_to_front_axle", Kind::number, "distance a1 of G from the front axle [m]", positive,
     CORNERING_FIELD(body.cg_to_front_axle), Range{1e-2, false, 100.0, false}},
    {"body.cg_to_rear_axle", Kind::number, "distance a2 of G from the rear axle [m]", positive,
     CORNERING_FIELD(body.cg_to_rear_axle), Range{1e-2, false, 100.0, false}},
    {"body.cg_height", Kind::number, "height h of G [m]", positive, CORNERING_FIELD(body.cg_height), Range{1e-2, false, 100.0, false}},
    {"body.drag_area", Kind::number, "drag area rho*S*Cx [kg/m]", non_negative, CORNERING_FIELD(body.drag_area), Range{-inf, true, 1e3, false}},
    {"body.drag_height", Kind::number,
     "height h_a of the drag's line of action [m] (the full pitch balance; default: the centre of mass's height)",
     non_negative, CORNERING_FIELD(body.drag_height), Range{-inf, true, 100.0, false}, nullptr, KeySpec::Optional::key},
    {"front_axle.track", Kind::number, "front track t1 [m]", positive, CORNERING_FIELD(front_axle.track), Range{1e-2, false, 100.0, false}},
    {"front_axle.roll_centre_height", Kind::number, "front roll-centre height d1 [m]", any_finite,
     CORNERING_FIELD(front_axle.roll_centre_height), Range{-100.0, false, 100.0, false}},
    {"front_axle.roll_stiffness", Kind::number, "front roll stiffness k1 [N m/rad]", positive,
     CORNERING_FIELD(front_axle.roll_stiffness), Range{1.0, false, 1e10, false}},
    {"front_axle.rolling_radius", Kind::number, "front rolling radius R1 [m]", positive,
     CORNERING_FIELD(front_axle.rolling_radius), Range{1e-2, false, 100.0, false}},
    {"rear_axle.track", Kind::number, "rear track t2 [m]", positive, CORNERING_FIELD(rear_axle.track), Range{1e-2, false, 100.0, false}},
    {"rear_axle.roll_centre_height", Kind::number, "rear roll-centre height d2 [m]", any_finite,
     CORNERING_FIELD(rear_axle.roll_centre_height), Range{-100.0, false, 100.0, false}},
    {"rear_axle.roll_stiffness", Kind::number, "rear roll stiffness k2 [N m/rad]", positive,
     CORNERING_FIELD(rear_axle.roll_stiffness), Range{1.0, false, 1e10, false}},
    {"rear_axle.rolling_radius", Kind::number, "rear rolling radius R2 [m]", positive,
     CORNERING_FIELD(rear_axle.rolling_radius), Range{1e-2, false, 100.0, false}},
    {"rear_axle.spin_inertia", Kind::number, "spin inertia Jw of one rear wheel with its half-shaft [kg m^2]",
     positive, CORNERING_FIELD(rear_axle.spin_inertia), Range{1e-3, false, 1e3, false},
     "add it to [rear_axle], e.g. spin_inertia = 1.2: the equations of motion behind `stable` and `simulate` need it"},
    {"drivetrain.driven_axle", Kind::text, "driven axle (\"rear\": the model is rear-wheel drive)", any_finite,
     nullptr},
    {"drivetrain.differential", Kind::text, "differential (\"locked\", \"open\" or \"limited-slip\")", any_finite,
     nullptr},
    {"limited_slip.viscous_coefficient", Kind::number, "limited-slip viscous coefficient c [N m s/rad]",
     non_negative, CORNERING_FIELD(limited_slip.viscous_coefficient), Range{-inf, true, 1e5, false}, nullptr,
     KeySpec::Optional::limited_slip},
    {"limited_slip.preload", Kind::number, "limited-slip preload T0 [N m]", non_negative,
     CORNERING_FIELD(limited_slip.preload), Range{-inf, true, 1e5, false}, nullptr, KeySpec::Optional::limited_slip},
    {"limited_slip.torque_bias_ratio", Kind::number, "limited-slip torque-bias ratio TBR [-]",
     Range{1.0, false, inf, true}, CORNERING_FIELD(limited_slip.torque_bias_ratio), Range{-inf, true, 100.0, false},
     nullptr, KeySpec::Optional::limited_slip},
    {"brakes.front_share", Kind::number, "brake balance: the front axle's share phi of the brake torque [-]",
     Range{0.0, true, 1.0, true}, CORNERING_FIELD(brakes.front_share), {}, nullptr, KeySpec::Optional::brakes},
    {"front_tyre.q1", Kind::number, "front tyre friction slope q1 [1/N]", non_positive, CORNERING_FIELD(front_tyre.isotropic.q1), Range{-1.0, false, inf, true}},
    {"front_tyre.q2", Kind::number, "front tyre friction at zero load q2 [-]", positive, CORNERING_FIELD(front_tyre.isotropic.q2), Range{1e-3, false, 100.0, false}},
    {"front_tyre.q3", Kind::number, "front tyre largest slip stiffness q3 [N/rad]", positive,
     CORNERING_FIELD(front_tyre.isotropic.q3), Range{1.0, false, 1e9, false}},
    {"front_tyre.q4", Kind::number, "front tyre load of largest slip stiffness q4 [N]", positive,
     CORNERING_FIELD(front_tyre.isotropic.q4), Range{1.0, false, 1e9, false}},
    {"front_tyre.C", Kind::number, "front tyre shape factor C [-]", Range{0.0, true, 2.0, true},
     CORNERING_FIELD(front_tyre.isotropic.C)},
    {"front_tyre.E", Kind::number, "front tyre curvature factor E [-]", Range{-inf, true, 1.0, false},
     CORNERING_FIELD(front_tyre.isotropic.E), Range{-1e3, false, inf, true}},
    {"front_tyre.property_file", Kind::text,
     "front tyre property file (a .tir file of MF 5.2, 6.1 or 6.2, relative to the vehicle file)", any_finite,
     nullptr},
    {"front_tyre.camber", Kind::number, "front static camber [rad] (> 0: the tops of the wheels outward)", any_finite,
     CORNERING_FIELD(front_tyre.camber), Range{-0.2, false, 0.2, false}},
    {"front_tyre.combined_slip", Kind::text,
     "front tyre combined slip (\"auto\", \"magic-formula\" or \"friction-ellipse\")", any_finite, nullptr},
    {"front_tyre.inflation_pressure", Kind::number, "front tyre inflation pressure [Pa]", positive,
     CORNERING_FIELD(front_tyre.inflation_pressure), Range{1e4, false, 1e7, false}},
    {"rear_tyre.q1", Kind::number, "rear tyre friction slope q1 [1/N]", non_positive, CORNERING_FIELD(rear_tyre.isotropic.q1), Range{-1.0, false, inf, true}},
    {"rear_tyre.q2", Kind::number, "rear tyre friction at zero load q2 [-]", positive, CORNERING_FIELD(rear_tyre.isotropic.q2), Range{1e-3, false, 100.0, false}},
    {"rear_tyre.q3", Kind::number, "rear tyre largest slip stiffness q3 [N/rad]", positive,
     CORNERING_FIELD(rear_tyre.isotropic.q3), Range{1.0, false, 1e9, false}},
    {"rear_tyre.q4", Kind::number, "rear tyre load of largest slip stiffness q4 [N]", positive,
     CORNERING_FIELD(rear_tyre.isotropic.q4), Range{1.0, false, 1e9, false}},
    {"rear_tyre.C", Kind::number, "rear tyre shape factor C [-]", Range{0.0, true, 2.0, true},
     CORNERING_FIELD(rear_tyre.isotropic.C)},
    {"rear_tyre.E", Kind::number, "rear tyre curvature factor E [-]", Range{-inf, true, 1.0, false},
     CORNERING_FIELD(rear_tyre.isotropic.E), Range{-1e3, false, inf, true}},
    {"rear_tyre.property_file", Kind::text,
     "rear tyre property file (a .tir file of MF 5.2, 6.1 or 6.2, relative to the vehicle file)", any_finite,
     nullptr},
    {"rear_tyre.camber", Kind::number, "rear static camber [rad] (> 0: the tops of the wheels outward)", any_finite,
     CORNERING_FIELD(rear_tyre.camber), Range{-0.2, false, 0.2, false}},
    {"rear_tyre.combined_slip", Kind::text,
     "rear tyre combined slip (\"auto\", \"magic-formula\" or \"friction-ellipse\")", any_finite, nullptr},
    {"rear_tyre.inflation_pressure", Kind::number, "rear tyre inflation pressure [Pa]", positive,
     CORNERING_FIELD(rear_tyre.inflation_pressure), Range{1e4, false, 1e7, false}},
};

#undef CORNERING_FIELD

/// A key no file holds (derived_vehicle_keys): its spec, for the messages and
/// the range, and how it moves the file's keys.
struct DerivedKey {
  KeySpec spec;
  void (*apply)(Vehicle&, double);
  double (*value)(const Vehicle&);
};

const DerivedKey kDerived[] = {
    {{"body.wheelbase", Kind::number, "wheelbase l = a1 + a2 [m] (both axles move, the weight distribution a2/l kept)",
      positive, nullptr},
     [](Vehicle& v, double l) {
       const double f = v.body.cg_to_rear_axle / (v.body.cg_to_front_axle + v.body.cg_to_rear_axle);
       v.body.cg_to_front_axle = (1.0 - f) * l;
       v.body.cg_to_rear_axle = f * l;
     },
     [](const Vehicle& v) { return v.body.cg_to_front_axle + v.body.cg_to_rear_axle; }},
    {{"body.front_weight_fraction", Kind::number,
      "static front weight fraction a2/l [-] (the centre of mass moves, the wheelbase kept)", Range{0.0, true, 1.0, true},
      nullptr},
     [](Vehicle& v, double f) {
       const double l = v.body.cg_to_front_axle + v.body.cg_to_rear_axle;
       v.body.cg_to_front_axle = (1.0 - f) * l;
       v.body.cg_to_rear_axle = f * l;
     },
     [](const Vehicle& v) { return v.body.cg_to_rear_axle / (v.body.cg_to_front_axle + v.body.cg_to_rear_axle); }},
};

const DerivedKey* find_derived(std::string_view key) {
  for (const DerivedKey& d : kDerived) {
    if (key == d.spec.key) return &d;
  }
  return nullptr;
}

const char* const kSections[] = {"body",       "front_axle", "rear_axle", "drivetrain",
                                 "limited_slip", "brakes",     "front_tyre", "rear_tyre"};

/// True for a key of an optional table ([limited_slip], [brakes]).
bool in_optional_table(const KeySpec& s) {
  return s.optional == KeySpec::Optional::limited_slip || s.optional == KeySpec::Optional::brakes;
}

/// Whether the vehicle has the optional table of key s.
bool has_table(const Vehicle& v, const KeySpec& s) {
  return s.optional == KeySpec::Optional::brakes ? v.has_brakes : v.has_limited_slip;
}

/// A tyre key's group: 1 the isotropic coefficients q1..E, 2 a property
/// file's (required with one), 3 a property file's (optional), 0 not a tyre
/// key. A tyre has one kind or the other.
int tyre_group(std::string_view key) {
  const std::size_t dot = key.find('.');
  if (dot == std::string_view::npos) return 0;
  const std::string_view section = key.substr(0, dot), leaf = key.substr(dot + 1);
  if (section != "front_tyre" && section != "rear_tyre") return 0;
  if (leaf == "property_file" || leaf == "camber") return 2;
  if (leaf == "inflation_pressure" || leaf == "combined_slip") return 3;
  return 1;
}

/// The tyre spec a tyre key belongs to.
TyreSpec& tyre_of(Vehicle& v, std::string_view key) { return key.rfind("front_tyre.", 0) == 0 ? v.front_tyre : v.rear_tyre; }
const TyreSpec& tyre_of(const Vehicle& v, std::string_view key) {
  return key.rfind("front_tyre.", 0) == 0 ? v.front_tyre : v.rear_tyre;
}

/// Whether a vehicle has the key at all: keys of an absent optional table,
/// and a tyre's keys of the other kind, are not there.
bool has_key(const Vehicle& v, const KeySpec& s) {
  if (in_optional_table(s)) return has_table(v, s);
  if (s.optional == KeySpec::Optional::key) return std::isfinite(*s.field(const_cast<Vehicle&>(v)));
  const int group = tyre_group(s.key);
  if (group == 0) return true;
  const bool file = tyre_of(v, s.key).kind == TyreKind::property_file;
  if (group == 1) return tyre_of(v, s.key).kind == TyreKind::isotropic_magic_formula;  // a custom tyre has no keys
  if (group == 2) return file;
  const TyreSpec& t = tyre_of(v, s.key);
  if (s.kind == Kind::text) return file && t.combined_slip != CombinedSlip::automatic;  // combined_slip
  return file && t.inflation_pressure > 0.0;
}

const KeySpec* find_spec(std::string_view key) {
  for (const KeySpec& s : kSchema) {
    if (key == s.key) return &s;
  }
  return nullptr;
}

bool is_section(std::string_view name) {
  return std::find(std::begin(kSections), std::end(kSections), name) != std::end(kSections);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string unknown_key_message(std::string_view key) {
  // (The schema's keys are those of vehicle_keys(), in file order.)
  std::string best;
  std::size_t best_distance = 4;  // suggest only close matches
  for (const KeySpec& s : kSchema) {
    const std::size_t d = edit_distance(key, s.key);
    if (d < best_distance) {
      best_distance = d;
      best = s.key;
    }
  }
  std::string m = "unknown key";
  if (!best.empty()) m += " (did you mean " + best + "?)";
  return m + "; a vehicle file holds exactly the keys of the schema, each once";
}

std::string format_value(double x) { return format_short(x, 10); }

std::string node_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

/// Where each key was found, for messages ({-1, -1}: from an override), and
/// what the caller calls its overrides ("--set" on the command line).
struct LineMap : std::map<std::string, std::pair<int, int>> {
  std::string option = "an override";
};

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& message,
                       const LineMap* lines = nullptr) {
  int line = 0, column = 0;
  std::string text = message;
  if (lines) {
    auto it = lines->find(key);
    if (it != lines->end()) std::tie(line, column) = it->second;
  }
  if (line < 0) {  // the value came from an override, not from the file
    text += " (the value given with " + lines->option + ")";
    line = column = 0;
  }
  throw VehicleFileError(source, key, text, line, column);
}

/// Rejects every key or table the schema does not know.
void check_unknown_keys(const toml::table& root, const std::string& source) {
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    const int line = static_cast<int>(node.source().begin.line);
    const int column = static_cast<int>(node.source().begin.column);
    if (is_section(key) && !node.is_table()) {
      throw VehicleFileError(source, key, "expected the table [" + key + "], got " + node_type_name(node), line,
                             column);
    }
    if (const toml::table* section = node.as_table()) {
      if (const KeySpec* spec = find_spec(key)) {
        throw VehicleFileError(source, key, "expected " + std::string(spec->what) + ", got a table", line, column);
      }
      if (!is_section(key)) throw VehicleFileError(source, key, "unknown table [" + key + "]", line, column);
      for (const auto& [k2, node2] : *section) {
        const std::string dotted = key + "." + std::string(k2.str());
        if (!find_spec(dotted)) {
          throw VehicleFileError(source, dotted, unknown_key_message(dotted),
                                 static_cast<int>(node2.source().begin.line),
                                 static_cast<int>(node2.source().begin.column));
        }
      }
    } else if (!find_spec(key)) {
      throw VehicleFileError(source, key, unknown_key_message(key), line, column);
    }
  }
}

const toml::node* lookup(const toml::table& root, std::string_view dotted) {
  return root.at_path(dotted).node();
}

/// "expected WHAT RANGE", saying "a finite number" where the range alone
/// would not rule the value out (inf is > 0) or has no bounds to state.
std::string range_expectation(const KeySpec& s, double value) {
  const std::string expected = s.range.text();
  if (expected == "finite") return "expected " + std::string(s.what) + " as a finite number";
  if (!std::isfinite(value)) return "expected " + std::string(s.what) + " as a finite number " + expected;
  return "expected " + std::string(s.what) + " " + expected;
}

void check_range(const KeySpec& s, double value, const std::string& source, const LineMap* lines,
                 bool plausible_scale = true) {
  if (!s.range.contains(value)) fail(source, s.key, range_expectation(s, value) + ", got " + format_value(value), lines);
  if (plausible_scale && !s.scale.contains(value)) {
    fail(source, s.key,
         "expected " + std::string(s.what) + " " + s.scale.text() + " (the plausible scale of a road vehicle), got " +
             format_value(value),
         lines);
  }
}

/// Cross-checks between keys, after each is in range.
void check_derived(const DerivedQuantities& q, const std::string& source);

void check_consistency(const Vehicle& v, const DerivedQuantities& q, const std::string& source, const LineMap* lines) {
  const double h = v.body.cg_height;
  if (!(v.front_axle.roll_centre_height < h)) {
    fail(source, "front_axle.roll_centre_height",
         "the roll centre must lie below the centre of mass (body.cg_height = " + format_value(h) + " m), got " +
             format_value(v.front_axle.roll_centre_height) + " m",
         lines);
  }
  if (!(v.rear_axle.roll_centre_height < h)) {
    fail(source, "rear_axle.roll_centre_height",
         "the roll centre must lie below the centre of mass (body.cg_height = " + format_value(h) + " m), got " +
             format_value(v.rear_axle.roll_centre_height) + " m",
         lines);
  }
  // Friction mu = q1 Fz + q2 must stay positive over every load a tyre can
  // carry in steady state: up to the whole axle load, when the other wheel lifts.
  const struct {
    const char* key;
    const TyreParameters& tyre;
    double axle_load;
  } tyres[] = {{"front_tyre.q1", v.front_tyre.isotropic, 2.0 * q.Fz0_1},
               {"rear_tyre.q1", v.rear_tyre.isotropic, 2.0 * q.Fz0_2}};
  for (const char* section : {"front_tyre.", "rear_tyre."}) {  // a user's tyre: finite, with friction
    const TyreSpec& spec = tyre_of(v, section);
    if (spec.kind != TyreKind::custom || !spec.custom) continue;
    const double static_load = section[0] == 'f' ? q.Fz0_1 : q.Fz0_2;
    const std::string table(section, std::string(section).size() - 1);
    if (const std::optional<std::string> bad = tyre_not_finite(spec, static_load)) {
      fail(source, table, "the tyre " + spec.custom->name() + " gives a non-finite " + *bad, lines);
    }
    const double load = 2.0 * static_load;
    const double mu = peak_friction(spec, load);
    if (!(mu > 0.0) || !std::isfinite(mu)) {
      fail(source, table,
           "the tyre " + spec.custom->name() + "'s friction must be > 0 at the axle's static load on one wheel, Fz = " +
               format_value(load) + " N, but it is " + format_value(mu) + " there",
           lines);
    }
  }
  for (const char* section : {"front_tyre.", "rear_tyre."}) {  // a property file's tyre: its own peak friction
    const TyreSpec& spec = tyre_of(v, section);
    if (spec.kind != TyreKind::property_file || !spec.property) continue;
    // Finite at the static load and the pressure it runs at (the reader checked the file at its own INFLPRES only).
    const double static_load = section[0] == 'f' ? q.Fz0_1 : q.Fz0_2;
    if (const std::optional<std::string> bad = tyre_not_finite(spec, static_load)) {
      const bool own_pressure = spec.inflation_pressure > 0.0;
      fail(source, std::string(section) + (own_pressure ? "inflation_pressure" : "property_file"),
           "the tyre property file " + spec.property->source + " gives a non-finite " + *bad +
               (own_pressure ? ": its pressure terms (PPX*, PPY*, PPZ*) break down at this inflation pressure" : ""),
           lines);
    }
    const double load = 2.0 * (section[0] == 'f' ? q.Fz0_1 : q.Fz0_2);
    const double mu = peak_friction(spec, load);
    if (!(mu > 0.0) || !std::isfinite(mu)) {
      fail(source, std::string(section) + "property_file",
           "the tyre's friction must stay > 0 up to the axle load Fz = " + format_value(load) + " N, but it is " +
               format_value(mu) + " there",
           lines);
    }
  }
  for (const auto& t : tyres) {
    if (tyre_of(v, t.key).kind != TyreKind::isotropic_magic_formula) continue;
    const double mu = friction_coefficient(t.tyre, t.axle_load);
    if (!(mu > 0.0)) {
      fail(source, t.key,
           "friction q1 Fz + q2 must stay > 0 up to the axle load Fz = " + format_value(t.axle_load) +
               " N, but it is " + format_value(mu) + " there (q1 = " + format_value(t.tyre.q1) +
               ", q2 = " + format_value(t.tyre.q2) + ")",
           lines);
    }
  }
}

void validate_impl(const Vehicle& v, const std::string& source, const LineMap* lines, bool plausible_scale = true) {
  if (v.name.empty()) fail(source, "name", "expected a non-empty string", lines);
  Vehicle copy = v;
  for (const KeySpec& s : kSchema) {
    if (!has_key(v, s)) continue;
    if (s.field) check_range(s, *s.field(copy), source, lines, plausible_scale);
  }
  for (const char* section : {"front_tyre.", "rear_tyre."}) {
    const TyreSpec& t = tyre_of(v, section);
    if (t.kind == TyreKind::property_file && !t.property) {
      fail(source, std::string(section) + "property_file", "the tyre has no coefficients (no property file was read)",
           lines);
    }
    if (t.kind == TyreKind::custom && !t.custom) {
      fail(source, std::string(section, std::string(section).size() - 1),
           "a custom tyre (TyreKind::custom) needs its model in TyreSpec::custom", lines);
    }
  }
  if (v.differential == Differential::custom && !v.differential_law) {
    fail(source, "drivetrain.differential",
         "a custom differential (Differential::custom) needs its law in Vehicle::differential_law", lines);
  }
  if (v.differential == Differential::limited_slip && !v.has_limited_slip) {
    fail(source, "drivetrain.differential",
         "a limited-slip differential needs the table [limited_slip] with viscous_coefficient [N m s/rad], preload "
         "[N m] and torque_bias_ratio [-]",
         lines);
  }
  const DerivedQuantities q = derive(v);  // once per vehicle: both checks use it
  check_consistency(v, q, source, lines);
  check_derived(q, source);
}

/// A last safety net: every derived quantity must be finite, so no NaN can
/// reach a result whatever the combination of in-range values.
void check_derived(const DerivedQuantities& q, const std::string& source) {
  const std::pair<const char*, double> values[] = {
      {"l", q.l},   {"Fz0_1", q.Fz0_1}, {"Fz0_2", q.Fz0_2}, {"d", q.d},   {"roll_stiffness", q.roll_stiffness},   {"B1", q.B1},
      {"B2", q.B2}, {"C1", q.C1},       {"C2", q.C2},       {"k1", q.k1}, {"k2", q.k2}, {"A", q.A},
      {"Cc", q.Cc}, {"K0", q.K0},       {"G", q.G},         {"F", q.F}};
  for (const auto& [name, value] : values) {
    if (!std::isfinite(value)) {
      throw VehicleFileError(source, "", std::string("the derived quantity ") + name + " = " + format_value(value) +
                                             " is not finite: the values are out of any physical scale");
    }
  }
  if (!(q.C1 > 0.0 && q.C2 > 0.0)) {
    throw VehicleFileError(source, "", "the tyre slip stiffnesses at the static loads must be > 0 (C1 = " +
                                           format_value(q.C1) + " N/rad, C2 = " + format_value(q.C2) + " N/rad)");
  }
}

/// Parses an override value: a number for numeric keys, the text itself for
/// string keys (quotes optional).
/// The number an override gives a numeric key: strict decimal (no leading
/// spaces, no hexadecimal, nothing left over) and within the key's range.
double override_number(const KeySpec& spec, const KeyOverride& o, const char* option) {
  const std::string source = std::string(option) + " " + o.first + "=" + o.second;
  double x = 0.0;
  const char* begin = o.second.data();
  const char* end = begin + o.second.size();
  const auto parsed = std::from_chars(begin, end, x);
  if (o.second.empty() || parsed.ec != std::errc() || parsed.ptr != end) {
    throw VehicleFileError(source, o.first, "expected " + std::string(spec.what) + " as a number, got \"" +
                                                o.second + "\"");
  }
  if (!spec.range.contains(x)) throw VehicleFileError(source, o.first, range_expectation(spec, x) + ", got " + o.second);
  return x;
}

/// The text an override gives a string key (quotes optional).
std::string override_text(const KeyOverride& o) {
  const std::string& t = o.second;
  return t.size() >= 2 && t.front() == '"' && t.back() == '"' ? t.substr(1, t.size() - 2) : t;
}

const KeySpec& override_spec(const KeyOverride& o, const char* option) {
  const KeySpec* spec = find_spec(o.first);
  if (!spec) {
    throw VehicleFileError(std::string(option) + " " + o.first + "=" + o.second, o.first, unknown_key_message(o.first));
  }
  return *spec;
}

void apply_override(toml::table& root, const KeyOverride& o, const char* option) {
  const std::string source = std::string(option) + " " + o.first + "=" + o.second;
  const KeySpec* spec = &override_spec(o, option);
  const std::size_t dot = o.first.find('.');
  toml::table* table = &root;
  std::string leaf = o.first;
  if (dot != std::string::npos) {
    const std::string section = o.first.substr(0, dot);
    leaf = o.first.substr(dot + 1);
    if (!root.contains(section)) root.insert(section, toml::table{});
    table = root[section].as_table();
    if (!table) throw VehicleFileError(source, section, "is not a table in the vehicle file");
  }
  if (spec->kind == Kind::text) {
    if (tyre_group(spec->key) == 2) {  // a property file replaces the tyre: its isotropic coefficients go
      for (const KeySpec& s : kSchema) {
        const std::string key(s.key);
        if (tyre_group(key) == 1 && key.rfind(o.first.substr(0, dot + 1), 0) == 0) table->erase(key.substr(dot + 1));
      }
    }
    table->insert_or_assign(leaf, override_text(o));
    return;
  }
  table->insert_or_assign(leaf, override_number(*spec, o, option));
}

/// Sets a string key, checking its value.
void assign_text(Vehicle& v, const KeySpec& s, const std::string& value, const std::string& source,
                 const LineMap* lines) {
  const std::string key(s.key);
  if (key == "name") {
    v.name = value;
  } else if (key == "drivetrain.driven_axle") {
    if (value != "rear") {
      fail(source, s.key, "expected \"rear\" (the model drives the rear axle), got \"" + value + "\"", lines);
    }
  } else if (tyre_group(key) == 2) {  // property_file: read the .tir, relative to the vehicle file
    TyreSpec& tyre = tyre_of(v, key);
    tyre.kind = TyreKind::property_file;
    tyre.property_file = value;
    // Relative to the vehicle file; a path given on the command line
    // (--set, --vary) is relative to the working directory, as a shell user expects.
    std::filesystem::path path(value);
    const auto at = lines ? lines->find(s.key) : LineMap::const_iterator{};
    const bool from_command_line = lines && at != lines->end() && at->second.first < 0;
    if (path.is_relative() && !from_command_line) path = std::filesystem::path(source).parent_path() / path;
    tyre.property_path = path.string();
    try {
      tyre.property = std::make_shared<const MagicFormulaCoefficients>(read_tir_file(path.string()));
    } catch (const TirFileError& e) {
      fail(source, s.key, "cannot use the tyre property file: " + std::string(e.what()), lines);
    }
  } else if (tyre_group(key) == 3) {  // combined_slip
    const std::optional<CombinedSlip> method = combined_slip_from_string(value);
    if (!method) fail(source, s.key, "expected \"auto\", \"magic-formula\" or \"friction-ellipse\", got \"" + value + "\"", lines);
    tyre_of(v, key).combined_slip = *method;
  } else if (key == "drivetrain.differential") {
    if (value == "locked") {
      v.differential = Differential::locked;
    } else if (value == "open") {
      v.differential = Differential::open;
    } else if (value == "limited-slip") {
      v.differential = Differential::limited_slip;
    } else {
      fail(source, s.key, "expected \"locked\", \"open\" or \"limited-slip\", got \"" + value + "\"", lines);
    }
  }
}

Vehicle from_table(const toml::table& root, const std::string& source, const std::vector<KeyOverride>& overrides,
                   const char* option) {
  check_unknown_keys(root, source);
  LineMap lines;
  lines.option = option;
  Vehicle v;
  v.has_limited_slip = root.contains("limited_slip");
  v.has_brakes = root.contains("brakes");
  for (const char* section : {"front_tyre", "rear_tyre"}) {
    const toml::table* t = root[section].as_table();
    const bool file = t && t->contains("property_file");
    tyre_of(v, section + std::string(".")).kind = file ? TyreKind::property_file : TyreKind::isotropic_magic_formula;
  }
  for (const KeySpec& s : kSchema) {
    if (in_optional_table(s) && !has_table(v, s)) continue;  // an optional table the file does not have
    const toml::node* node = lookup(root, s.key);
    if (!node && s.optional == KeySpec::Optional::key) continue;  // an optional key: its default
    if (const int group = tyre_group(s.key)) {
      const bool file = tyre_of(v, s.key).kind == TyreKind::property_file;
      const std::string key(s.key);
      const std::string leaf = key.substr(key.find('.') + 1);
      if (group == 1 && file) {
        if (node) {
          throw VehicleFileError(source, key, "a tyre with a property_file takes its coefficients from the file: remove " +
                                                  leaf, static_cast<int>(node->source().begin.line),
                                 static_cast<int>(node->source().begin.column));
        }
        continue;
      }
      if (group >= 2 && !file) {
        if (node) {
          throw VehicleFileError(source, key, "only a tyre with a property_file (a .tir file) takes " + leaf,
                                 static_cast<int>(node->source().begin.line),
                                 static_cast<int>(node->source().begin.column));
        }
        continue;
      }
      if (group == 3 && !node) continue;  // optional: the file's own pressure
    }
    if (!node) {
      const std::string key(s.key);
      const std::size_t dot = key.find('.');
      const std::string section = dot == std::string::npos ? "" : key.substr(0, dot);
      std::string hint = section.empty() || root.contains(section)
                             ? ""
                             : " (the whole table [" + section + "] is missing)";
      if (s.missing_hint && hint.empty()) hint = std::string("; ") + s.missing_hint;
      if (tyre_group(key) == 2) {
        for (const KeyOverride& o : overrides) {
          if (o.first == section + ".property_file") hint += "; give it with " + lines.option + " " + key + "=...";
        }
      }
      fail(source, s.key, "missing key: " + std::string(s.what) + hint);
    }
    lines[s.key] = {static_cast<int>(node->source().begin.line), static_cast<int>(node->source().begin.column)};
    for (const KeyOverride& o : overrides) {
      if (o.first == s.key) lines[s.key] = {-1, -1};  // messages then say the value came from an override
    }
    if (s.kind == Kind::text) {
      const auto* text = node->as_string();
      if (!text) fail(source, s.key, "expected " + std::string(s.what) + ", got " + node_type_name(*node), &lines);
      assign_text(v, s, text->get(), source, &lines);
      continue;
    }
    double value = 0.0;
    if (const auto* f = node->as_floating_point()) {
      value = f->get();
    } else if (const auto* i = node->as_integer()) {
      value = static_cast<double>(i->get());
    } else {
      fail(source, s.key, "expected " + std::string(s.what) + " as a number, got " + node_type_name(*node),
           &lines);
    }
    check_range(s, value, source, &lines);
    *s.field(v) = value;
  }
  validate_impl(v, source, &lines);
  return v;
}

}  // namespace

namespace {

/// Deeper than this a file is not a vehicle file (which nests two levels):
/// toml++ parses nesting by recursion and overflows the stack at some tens of
/// thousands of levels, so the depth is bounded before it parses.
constexpr int kMaxNesting = 32;

bool bare_key_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

/// A cheap scan for nesting the parser should never see: brackets or braces
/// nested deeper than kMaxNesting, or a dotted key (a.b.c, also inside
/// [a.b.c]) of more than kMaxNesting parts. Strings and comments are skipped.
/// Returns the line of the first such place, or 0.
int excessive_nesting(std::string_view text) {
  int line = 1, depth = 0, chain = 0;
  bool after_part = false;  // the last token was a key part (a chain may go on with a dot)
  bool after_dot = false;
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      after_part = after_dot = false;
      chain = 0;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    if (c == '#') {  // a comment, to the end of the line
      while (i + 1 < n && text[i + 1] != '\n') ++i;
      continue;
    }
    auto key_part = [&] {
      chain = after_dot ? chain + 1 : 1;
      after_part = true;
      after_dot = false;
      return chain > kMaxNesting;
    };
    if (c == '"' || c == '\'') {
      const bool multi = i + 2 < n && text[i + 1] == c && text[i + 2] == c;
      const std::size_t open = multi ? 3 : 1;
      std::size_t j = i + open;
      for (; j < n; ++j) {
        if (text[j] == '\n') ++line;
        if (c == '"' && text[j] == '\\') {
          ++j;
          if (j < n && text[j] == '\n') ++line;
          continue;
        }
        if (text[j] == c && (!multi || (j + 2 < n && text[j + 1] == c && text[j + 2] == c))) break;
        if (!multi && text[j] == '\n') break;  // unterminated: the parser says so
      }
      i = std::min(n - 1, j + (multi ? 2 : 0));
      if (key_part()) return line;
      continue;
    }
    if (bare_key_char(c)) {
      while (i + 1 < n && bare_key_char(text[i + 1])) ++i;
      if (key_part()) return line;
      continue;
    }
    if (c == '.' && after_part) {
      after_dot = true;
      after_part = false;
      continue;
    }
    after_part = after_dot = false;
    if (c == '[' || c == '{') {
      if (++depth > kMaxNesting) return line;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return 0;
}

}  // namespace

Vehicle parse_vehicle(std::string_view text, const std::string& source, const std::vector<KeyOverride>& overrides,
                      const char* option) {
  if (const int line = excessive_nesting(text)) {
    throw VehicleFileError(source, "", "keys or tables are nested more than " + std::to_string(kMaxNesting) +
                                           " levels deep: not a vehicle file", line);
  }
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw VehicleFileError(source, "", "TOML syntax error: " + std::string(e.description()),
                           static_cast<int>(e.source().begin.line), static_cast<int>(e.source().begin.column));
  }
  // The derived keys move the file's keys once those are read.
  std::vector<KeyOverride> derived;
  for (const KeyOverride& o : overrides) {
    if (find_derived(o.first)) {
      derived.push_back(o);
    } else {
      apply_override(root, o, option);
    }
  }
  Vehicle v = from_table(root, source, overrides, option);
  return derived.empty() ? v : apply_overrides(v, derived, source, option);
}

Vehicle read_vehicle_file(const std::string& path, const std::vector<KeyOverride>& overrides, const char* option) {
  // A vehicle file is a few kB; at most 1 MiB is read, so /dev/zero or a wrong
  // path to a huge file is an error, not an exhausted memory, and only a
  // regular file is read (a FIFO with no writer would block for ever).
  std::string text;
  try {
    text = read_input_file(path, std::size_t{1} << 20, "vehicle file");
  } catch (const InputError& e) {
    throw VehicleFileError(path, "", e.reason());
  }
  return parse_vehicle(text, path, overrides, option);
}

void validate(const Vehicle& vehicle, const std::string& source, bool plausible_scale) {
  validate_impl(vehicle, source, nullptr, plausible_scale);
}

Vehicle apply_overrides(const Vehicle& base, const std::vector<KeyOverride>& overrides, const std::string& source,
                        const char* option) {
  Vehicle v = base;
  LineMap lines;
  lines.option = option;
  for (const KeyOverride& o : overrides) {  // the file's keys first, then the derived ones
    if (find_derived(o.first)) continue;
    const KeySpec& spec = override_spec(o, option);
    if (spec.optional == KeySpec::Optional::brakes) v.has_brakes = true;  // a table of one key: --set gives it
    if (in_optional_table(spec) && !has_table(v, spec)) {
      throw VehicleFileError(std::string(option) + " " + o.first + "=" + o.second, o.first,
                             "the vehicle has no [limited_slip] table; add it to the vehicle file (viscous_coefficient, "
                             "preload, torque_bias_ratio)");
    }
    const bool replaces_tyre = std::string_view(spec.key).find(".property_file") != std::string_view::npos;
    if (tyre_group(spec.key) != 0 && !has_key(v, spec) && !replaces_tyre &&
        !(tyre_group(spec.key) == 3 && tyre_of(v, spec.key).kind == TyreKind::property_file)) {
      const TyreKind kind = tyre_of(v, spec.key).kind;
      throw VehicleFileError(std::string(option) + " " + o.first + "=" + o.second, o.first,
                             kind == TyreKind::property_file ? "the tyre is a property-file tyre: its coefficients come from the file"
                             : kind == TyreKind::custom      ? "the tyre is a user's tyre (TyreKind::custom): it has no file keys"
                                                             : "only a tyre with a property_file (a .tir file) takes this key");
    }
    lines[spec.key] = {-1, -1};  // messages then say the value came from an override
    if (spec.kind == Kind::text) {
      assign_text(v, spec, override_text(o), source, &lines);
    } else {
      *spec.field(v) = override_number(spec, o, option);
    }
  }
  for (const KeyOverride& o : overrides) {
    if (const DerivedKey* d = find_derived(o.first)) {
      d->apply(v, override_number(d->spec, o, option));
      lines["body.cg_to_front_axle"] = lines["body.cg_to_rear_axle"] = {-1, -1};
    }
  }
  validate_impl(v, source, &lines);
  return v;
}

Vehicle reference_vehicle() { return parse_vehicle(reference_vehicle_toml(), kReferenceVehicleSource); }

bool vehicle_has_key(const Vehicle& vehicle, std::string_view key) {
  const KeySpec* s = find_spec(key);
  return s && has_key(vehicle, *s);
}

std::vector<std::string> vehicle_keys() {
  std::vector<std::string> keys;
  for (const KeySpec& s : kSchema) keys.emplace_back(s.key);
  return keys;
}

std::vector<std::string> derived_vehicle_keys() {
  std::vector<std::string> keys;
  for (const DerivedKey& d : kDerived) keys.emplace_back(d.spec.key);
  return keys;
}

namespace {

/// A TOML basic string: quotes, backslashes and control characters escaped.
std::string toml_string(std::string_view text) {
  std::string s = "\"";
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (u < 0x20 || u == 0x7f) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04X", u);
      s += buffer;
    } else {
      s += c;
    }
  }
  return s + '"';
}

/// A number as TOML reads it back exactly: the shortest round-trip form, with
/// a decimal point so that a whole number stays a float.
std::string toml_number(double x) {
  std::string s = format_double(x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::string vehicle_file_text(const Vehicle& vehicle) {
  // What no file can hold: a model that lives in a program.
  for (const auto& [table, tyre] : {std::pair<const char*, const TyreSpec*>{"front_tyre", &vehicle.front_tyre},
                                    {"rear_tyre", &vehicle.rear_tyre}}) {
    if (tyre->kind == TyreKind::custom) {
      throw OptionsError(vehicle.name + ": " + table + ": " +
                                  (tyre->custom ? tyre->custom->name() : std::string("a user's tyre")) +
                                  " (TyreKind::custom) lives in the program that made it: a vehicle file cannot hold it");
    }
  }
  if (vehicle.differential == Differential::custom) {
    throw OptionsError(vehicle.name + ": drivetrain.differential: " +
                                (vehicle.differential_law ? vehicle.differential_law->name()
                                                          : std::string("a user's differential law")) +
                                " (Differential::custom) lives in the program that made it: a vehicle file cannot "
                                "hold it");
  }
  // The name in a comment: a line break there would end the comment and
  // make the rest of the name TOML, so every control character is a '?'.
  std::string name = vehicle.name;
  for (char& c : name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  std::string text = "# " + name + ", as cornering read it (every --set applied). SI units, radians.\n";
  std::string section;
  Vehicle copy = vehicle;
  for (const KeySpec& s : kSchema) {
    if (!has_key(vehicle, s)) continue;
    const std::string key(s.key);
    const std::size_t dot = key.find('.');
    const std::string table = dot == std::string::npos ? "" : key.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
    if (table != section) {
      text += "\n[" + table + "]\n";
      section = table;
    }
    std::string value;
    if (s.kind == Kind::number) {
      value = toml_number(*s.field(copy));
    } else if (key == "name") {
      value = toml_string(vehicle.name);
    } else if (key == "drivetrain.driven_axle") {
      value = toml_string("rear");
    } else if (key == "drivetrain.differential") {
      value = toml_string(to_string(vehicle.differential));
    } else if (tyre_group(key) == 3) {
      value = toml_string(to_string(tyre_of(vehicle, key).combined_slip));
    } else {  // a tyre property file: where it was read from, absolute
      const TyreSpec& tyre = tyre_of(vehicle, key);
      std::error_code ec;
      const std::string& read = tyre.property_path.empty() ? tyre.property_file : tyre.property_path;
      const std::filesystem::path absolute = std::filesystem::absolute(read, ec);
      value = toml_string(ec ? read : absolute.lexically_normal().string());
    }
    std::string line = leaf + " = " + value;
    if (line.size() < 30) line.resize(30, ' ');
    text += line + " # " + s.what + "\n";
  }
  return text;
}

double vehicle_value(const Vehicle& vehicle, std::string_view key) {
  if (const DerivedKey* d = find_derived(key)) return d->value(vehicle);
  const KeySpec* s = find_spec(key);
  if (!s || !s->field) throw VehicleFileError("<vehicle>", std::string(key), "is not a numeric vehicle key");
  if (!has_key(vehicle, *s)) throw VehicleFileError("<vehicle>", std::string(key), "the vehicle has no such key");
  Vehicle copy = vehicle;
  return *s->field(copy);
}

}  // namespace cornering
