#include "cli/options.hpp"

#include "cli/files.hpp"
#include "cli/signals.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

namespace cornering::cli {

namespace {

/// The names of an enum's values (enums.hpp), those of `except` left out:
/// the command line spells every value as the library names it.
template <class E>
std::vector<std::string> names_of(std::initializer_list<E> except = {}) {
  std::vector<std::string> names;
  for (const E e : enum_values<E>()) {
    if (std::find(except.begin(), except.end(), e) == except.end()) names.emplace_back(to_string(e));
  }
  return names;
}

std::string joined(const std::vector<std::string>& names, const char* separator) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

/// What --differential accepts: the built-in differentials (a law of a
/// program's own, Differential::custom, is set in code).
std::vector<std::string> differential_names() { return names_of<Differential>({Differential::custom}); }

const std::string kTyreNames = joined(names_of<TyreModel>(), "|");

}  // namespace

void add_vehicle_options(CLI::App& app, ModelArgs& args) {
  app.add_option("--vehicle", args.vehicle, "Vehicle file (TOML); default: the built-in compact_rwd.toml")
      ->type_name("FILE");
  app.add_option("--set", args.set, "Override a vehicle-file key, e.g. rear_axle.roll_stiffness=30000 (repeatable)")
      ->type_name("KEY=VALUE")
      ->take_all()
      ->allow_extra_args(false);
}

void add_model_options(CLI::App& app, ModelArgs& args) {
  add_vehicle_options(app, args);
  app.add_option("--tyre", args.tyre, std::string("Tyre model: ") + kTyreNames)
      ->check(CLI::IsMember(names_of<TyreModel>()))
      ->default_str("magic-formula")
      ->type_name("MODEL");
  app.add_option("--differential", args.differential,
                 joined(differential_names(), "|") +
                     " (with the vehicle file's [limited_slip]); default: the vehicle file's")
      ->check(CLI::IsMember(differential_names()))
      ->type_name("KIND");
  app.add_flag("--no-mz2-load-coupling", args.no_mz2_load_coupling,
               "Drop the Mz2 terms of the load transfer, eq. (16) (the paper's simpler model)")
      ->disable_flag_override();
  app.add_option("--stability", args.stability,
                 "How `stable` is judged: motion (eigenvalues of the equations of motion, steer and drive torque "
                 "held) or spin-held (sideslip and yaw with the speed and the rear axle speed held: optimistic)")
      ->check(CLI::IsMember({"motion", "spin-held"}))
      ->default_str("motion")
      ->type_name("CRITERION");
  app.add_option("--kinematics", args.kinematics,
                 "The slips: linear (the paper's, eq. (9), small angles) or exact (each wheel's velocity, atan and "
                 "practical slip, sin/cos of delta); default: linear, exact when the vehicle has .tir tyres")
      ->check(CLI::IsMember({"linear", "exact"}))
      ->type_name("KIND");
  app.add_option("--max-slip", args.max_slip,
                 "The model's range: the largest |xi| of a rear wheel [-] (default 1)")
      ->type_name("X");
  app.add_option("--max-angle-deg", args.max_angle_deg,
                 "The model's range: the largest |beta| and |delta| [deg] (default 28.6, i.e. 0.5 rad)")
      ->type_name("D");
  app.add_option("--pitch-transfer", args.pitch_transfer,
                 "The longitudinal load transfer: paper (m ax h / l) or full (with -m v r and the drag at "
                 "body.drag_height; not 0 at ax = 0: the quasi-steady model)")
      ->check(CLI::IsMember({"paper", "full"}))
      ->default_str("paper")
      ->type_name("BALANCE");
}

std::vector<KeyOverride> parse_overrides(const std::vector<std::string>& items, const char* option) {
  std::vector<KeyOverride> out;
  for (const std::string& item : items) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw Failure(kUsageError, std::string(option) + " " + item + ": expected KEY=VALUE, e.g. " +
                                     "rear_axle.roll_stiffness=30000");
    }
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return out;
}

Vehicle load_vehicle(const ModelArgs& args, const std::vector<KeyOverride>& extra) {
  std::vector<KeyOverride> overrides = parse_overrides(args.set, "--set");
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  Vehicle v;
  try {
    if (args.vehicle.empty()) {
      v = overrides.empty() ? reference_vehicle()
                            : parse_vehicle(reference_vehicle_toml(), kReferenceVehicleSource, overrides, "--set");
    } else {
      v = read_vehicle_file(args.vehicle, overrides, "--set");
    }
  } catch (const VehicleFileError& e) {
    throw Failure(kVehicleError, e.what());
  }
  // A tyre file that cannot carry combined slip as it is (no RBX1/RCX1/RBY1/RCY1):
  // said once per run, however often the vehicle is read.
  for (const TyreSpec* tyre : {&v.front_tyre, &v.rear_tyre}) warn_once(tyre->combined_slip_warning());
  if (args.differential == "limited-slip" && !v.has_limited_slip) {
    throw Failure(kVehicleError, (args.vehicle.empty() ? std::string(kReferenceVehicleSource) : args.vehicle) +
                                     ": --differential limited-slip needs the table [limited_slip] with "
                                     "viscous_coefficient [N m s/rad], preload [N m] and torque_bias_ratio [-]");
  }
  return v;
}

ModelOptions model_options(const ModelArgs& args) {
  ModelOptions o;
  const std::optional<TyreModel> tyre = from_string<TyreModel>(args.tyre);
  if (!tyre) throw Failure(kUsageError, "--tyre " + args.tyre + ": expected one of " + kTyreNames);
  o.tyre = *tyre;
  if (!args.differential.empty()) {
    const std::optional<Differential> d = from_string<Differential>(args.differential);
    if (!d || *d == Differential::custom) {
      throw Failure(kUsageError, "--differential " + args.differential + ": expected one of " +
                                     joined(differential_names(), ", "));
    }
    o.differential = *d;
  }
  o.mz2_load_coupling = !args.no_mz2_load_coupling;
  o.pitch_transfer = args.pitch_transfer == "full" ? PitchTransfer::full : PitchTransfer::paper;
  o.longitudinal = args.longitudinal;
  o.stability = args.stability == "spin-held" ? StabilityCriterion::spin_held : StabilityCriterion::motion;
  if (args.kinematics == "exact") o.kinematics = SlipKinematics::exact;
  if (args.kinematics == "linear") o.kinematics = SlipKinematics::linear;
  if (args.max_slip) {
    if (!(*args.max_slip > 0.0 && *args.max_slip <= 10.0)) {
      throw Failure(kUsageError, "--max-slip " + format_double(*args.max_slip) + ": expected a bound in (0, 10]");
    }
    o.range.max_abs_xi = *args.max_slip;
  }
  if (args.max_angle_deg) {
    if (!(*args.max_angle_deg > 0.0 && *args.max_angle_deg <= 60.0)) {
      throw Failure(kUsageError, "--max-angle-deg " + format_double(*args.max_angle_deg) + ": expected a bound in (0, 60] deg");
    }
    o.range.max_abs_beta = o.range.max_abs_delta = radians_from_degrees(*args.max_angle_deg);
  }
  return o;
}

std::vector<NamedFile> model_inputs(const ModelArgs& args) {
  std::vector<NamedFile> inputs;
  if (!args.vehicle.empty()) inputs.push_back({"--vehicle", args.vehicle});
  // The tyre property files the vehicle names (in its file or by --set) are
  // inputs too: an output must never replace one.
  const Vehicle v = load_vehicle(args);
  for (const auto& [key, tyre] : {std::pair<const char*, const TyreSpec*>{"front_tyre.property_file", &v.front_tyre},
                                  {"rear_tyre.property_file", &v.rear_tyre}}) {
    if (tyre->kind != TyreKind::property_file) continue;
    inputs.push_back({key, tyre->property_path.empty() ? tyre->property_file : tyre->property_path});
  }
  return inputs;
}

void add_manoeuvre_options(CLI::App& app, ManoeuvreArgs& args, bool lists, bool with_ax) {
  const std::string many = lists ? "[,...]" : "";
  auto* speed = app.add_option("--speed", args.speed, "Constant-speed manoeuvre at forward speed U [m/s], 0 < U <= 150")
                    ->type_name("U" + many);
  auto* steer = app.add_option("--steer-deg", args.steer_deg,
                               "Constant-steer manoeuvre at steer angle D [deg], 0 < |D| <= 28.6; D < 0 turns right")
                    ->type_name("D" + many);
  auto* radius = app.add_option("--radius", args.radius,
                                "Constant-radius manoeuvre on radius R [m], |R| >= 2; R < 0 turns right")
                     ->type_name("R" + many);
  for (CLI::Option* o : {speed, steer, radius}) {
    if (lists) {
      o->delimiter(',')->expected(1, std::numeric_limits<int>::max());  // counted in manoeuvres()
    } else {
      o->expected(1);
    }
  }
  speed->excludes(steer)->excludes(radius);
  steer->excludes(radius);
  if (with_ax) {
    app.add_option("--ax", args.ax,
                   "With --speed: the longitudinal acceleration A [m/s^2] held (> 0 accelerating, < 0 braking, which "
                   "needs [brakes] front_share): quasi-steady states, du/dt = A; `stable` is then empty")
        ->type_name("A");
  }
}

std::vector<Manoeuvre> manoeuvres(const ManoeuvreArgs& args, const ModelRange& range) {
  const int given = !args.speed.empty() + !args.steer_deg.empty() + !args.radius.empty();
  if (given != 1) throw Failure(kUsageError, "give exactly one of --speed, --steer-deg, --radius");
  for (const auto& [name, list] : {std::pair<const char*, const std::vector<double>*>{"--speed", &args.speed},
                                   {"--steer-deg", &args.steer_deg},
                                   {"--radius", &args.radius}}) {
    if (list->size() > kMaxManoeuvres) {
      throw Failure(kUsageError, std::string(name) + ": " + std::to_string(list->size()) + " values; at most " +
                                     std::to_string(kMaxManoeuvres) + " (one curve each) are allowed");
    }
  }
  std::vector<Manoeuvre> out;
  if (args.ax) {
    if (args.speed.empty()) {
      throw Failure(kUsageError, "--ax needs the constant-speed manoeuvre (--speed): at constant steer or radius "
                                 "the speed would change");
    }
    if (!std::isfinite(*args.ax) || std::abs(*args.ax) > 100.0) {
      throw Failure(kUsageError, "--ax " + format_double(*args.ax) + ": expected an acceleration in [-100, 100] m/s^2");
    }
  }
  for (double u : args.speed) {
    if (!std::isfinite(u) || u <= 0.0 || u > range.max_speed) {
      throw Failure(kUsageError, "--speed " + format_double(u) + ": expected a speed in (0, " +
                                     format_short(range.max_speed) + "] m/s");
    }
    out.push_back(Manoeuvre::constant_speed(u, args.ax.value_or(0.0)));
  }
  for (double d : args.steer_deg) {
    const double max_deg = degrees_from_radians(range.max_abs_delta);
    if (!std::isfinite(d) || d == 0.0 || std::abs(d) > max_deg) {
      throw Failure(kUsageError, "--steer-deg " + format_double(d) + ": expected a steer angle with 0 < |D| <= " +
                                     format_short(max_deg, 3) + " deg (" + format_short(range.max_abs_delta) +
                                     " rad, the small-angle model)");
    }
    const double rad = radians_from_degrees(d);
    if (!std::isnormal(rad)) {  // 5e-324 deg is > 0 but 0 rad
      throw Failure(kUsageError, "--steer-deg " + format_double(d) + ": the steer angle is too small to represent in radians");
    }
    out.push_back(Manoeuvre::constant_steer(rad));
  }
  for (double r : args.radius) {
    if (!std::isfinite(r) || std::abs(r) < 2.0) {
      throw Failure(kUsageError, "--radius " + format_double(r) + ": expected a radius with |R| >= 2 m");
    }
    out.push_back(Manoeuvre::constant_radius(r));
  }
  return out;
}

double list_number(const std::string& item, const std::string& text, const char* expected) {
  // strtod, not stod: stod refuses a number that underflows (5e-324 is a
  // valid double, subnormal); an overflow gives inf, refused below.
  const char* begin = text.c_str();
  char* end = nullptr;
  const double x = text.empty() || std::isspace(static_cast<unsigned char>(text[0])) ? 0.0 : std::strtod(begin, &end);
  if (end == nullptr || end == begin || end != begin + text.size() || !std::isfinite(x)) {
    throw std::invalid_argument(printable_line(item) + ": expected " + expected);
  }
  return x;
}

std::vector<double> expand_value_list(const std::vector<std::string>& items, double scale, std::size_t max_values) {
  auto number = [](const std::string& item, const std::string& text) {
    return list_number(item, text, "a number or START:STOP:STEP");
  };
  // An option given as one string ("1,,2") is split here, not by CLI11, which drops empty items.
  std::vector<std::string> split;
  for (const std::string& given : items) {
    for (std::size_t begin = 0;;) {
      const std::size_t comma = given.find(',', begin);
      split.push_back(given.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
      if (split.back().empty()) {
        throw std::invalid_argument(printable_line(given) + ": an empty item; expected a number or START:STOP:STEP "
                                                            "between every two commas");
      }
      if (comma == std::string::npos) break;
      begin = comma + 1;
    }
  }
  std::vector<double> values;
  for (const std::string& item : split) {
    const std::size_t c1 = item.find(':');
    if (c1 == std::string::npos) {
      values.push_back(number(item, item) * scale);
    } else {
      const std::size_t c2 = item.find(':', c1 + 1);
      if (c2 == std::string::npos || item.find(':', c2 + 1) != std::string::npos) {
        throw std::invalid_argument(printable_line(item) + ": expected START:STOP:STEP");
      }
      const double start = number(item, item.substr(0, c1));
      const double stop = number(item, item.substr(c1 + 1, c2 - c1 - 1));
      const double step = number(item, item.substr(c2 + 1));
      if (!(step > 0.0)) throw std::invalid_argument(printable_line(item) + ": expected a STEP > 0");
      if (stop < start) throw std::invalid_argument(printable_line(item) + ": expected STOP >= START");
      const double steps = std::floor((stop - start) / step + 1e-9);
      if (steps + 1.0 + static_cast<double>(values.size()) > static_cast<double>(max_values)) {
        throw std::invalid_argument(printable_line(item) + ": more than " + std::to_string(max_values) + " values");
      }
      // start + i step, not a running sum: no drift over long ranges.
      for (double i = 0.0; i <= steps; i += 1.0) values.push_back((start + i * step) * scale);
    }
    if (values.size() > max_values) {
      throw std::invalid_argument(printable_line(item) + ": more than " + std::to_string(max_values) + " values");
    }
  }
  return values;
}

void add_study_options(CLI::App& app, StudyArgs& args) {
  app.add_option("--vary", args.vary,
                 "Vary a vehicle key: N values from START to STOP, e.g. rear_axle.roll_stiffness=20000:40000:5 "
                 "(repeatable: every combination)")
      ->type_name("KEY=START:STOP:N");
  app.add_option("--jobs", args.jobs, "Threads for the variants of a study; 0: all cores")
      ->check(CLI::Range(0, 1024))
      ->default_str("0")
      ->type_name("N");
  app.add_option("--shard", args.shard,
                 "Run only the K-th of N balanced slices of the study's curves (solve: variants), K = 0..N-1, "
                 "numbered as in the whole study, for `cornering merge` (CSV only)")
      ->type_name("K/N");
  app.add_flag("--quiet", args.quiet,
               "No progress line and no line per curve on a terminal; warnings and the summary line stay");
}

Study make_study(const ModelArgs& model, const StudyArgs& args) {
  Study s;
  std::vector<VaryRange> ranges;
  for (const std::string& v : args.vary) {
    try {
      ranges.push_back(parse_vary(v));
    } catch (const OptionsError& e) {
      throw Failure(kUsageError, std::string("--vary ") + e.what());
    }
    for (const std::string& k : s.keys) {
      if (k == ranges.back().key) throw Failure(kUsageError, "--vary " + v + ": the key " + k + " is varied twice");
    }
    s.keys.push_back(ranges.back().key);
  }
  // Refuse a product of counts no one means (two --vary of 100000 values
  // would ask for 1e10 variants).
  constexpr double kMaxVariants = 1e6;
  double count = 1.0;
  std::string product;
  for (const VaryRange& r : ranges) {
    count *= r.count;
    product += (product.empty() ? "" : " x ") + std::to_string(r.count);
  }
  if (count > kMaxVariants) {
    throw Failure(kUsageError, "--vary: the study would have " + product + " = " + format_double(count) +
                                   " variants; at most 1000000 are allowed");
  }
  s.design = StudyDesign(ranges);
  // The file (with its --set) is read once; each variant is a checked copy,
  // built again when it is solved. Every one is checked here, before any
  // work, and none is kept: memory does not grow with the study.
  s.base = load_vehicle(model);
  s.source = model.vehicle.empty() ? kReferenceVehicleSource : model.vehicle;
  if (!ranges.empty()) {
    // In parallel, but the first bad variant in study order is the one named.
    const std::size_t slots = in_flight_limit(args.jobs);
    std::vector<std::vector<double>> scratch(slots);
    std::vector<std::optional<Failure>> failure(slots);
    parallel_for(
        s.size(), args.jobs,
        [&](std::size_t i, int) {
          failure[i % slots].reset();
          try {
            (void)s.vehicle(i, scratch[i % slots]);
          } catch (const Failure& f) {
            failure[i % slots] = f;
          }
        },
        [&](std::size_t i) {
          if (failure[i % slots]) throw *failure[i % slots];
          if (interrupt_flag().load()) throw Failure(kInterrupted, "interrupted while reading the variants; nothing was solved");
        });
  }
  return s;
}

Vehicle Study::vehicle(std::size_t i, std::vector<double>& values) const {
  try {
    return design.vehicle(base, i, source, &values, "--vary");
  } catch (const VehicleFileError& e) {
    throw Failure(kVehicleError, e.what());
  }
}

std::string describe(const Manoeuvre& m) {
  switch (m.kind) {
    case ManoeuvreKind::constant_speed: return "speed u = " + format_double(m.held) + " m/s";
    case ManoeuvreKind::constant_steer: {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "steer delta = %.6g deg", degrees_from_radians(m.held));
      return buffer;
    }
    case ManoeuvreKind::constant_radius: return "radius R = " + format_double(m.held) + " m";
  }
  return "?";
}

/// The values of a grid option: A:B:N (N values from A to B, both included)
/// or a comma-separated list of numbers, times `scale`.
std::vector<double> grid_values(const std::vector<std::string>& items, const char* option, double scale) {
  std::vector<double> values;
  auto number = [&](const std::string& text, const std::string& item) {
    try {
      return list_number(item, text, "a number or A:B:N");
    } catch (const std::invalid_argument& e) {
      throw Failure(kUsageError, std::string(option) + " " + e.what());
    }
  };
  for (const std::string& item : items) {
    const std::size_t c1 = item.find(':');
    if (c1 == std::string::npos) {
      values.push_back(number(item, item) * scale);
      continue;
    }
    const std::size_t c2 = item.find(':', c1 + 1);
    if (c2 == std::string::npos || item.find(':', c2 + 1) != std::string::npos) {
      throw Failure(kUsageError, std::string(option) + " " + printable_line(item) + ": expected A:B:N (N values from A to B)");
    }
    const double a = number(item.substr(0, c1), item), b = number(item.substr(c1 + 1, c2 - c1 - 1), item);
    const double n = number(item.substr(c2 + 1), item);
    if (!(n >= 1 && n <= 100000 && n == std::floor(n))) {
      throw Failure(kUsageError, std::string(option) + " " + printable_line(item) + ": N must be a whole number from 1 to 100000");
    }
    if (n == 1 && a != b) {
      throw Failure(kUsageError, std::string(option) + " " + printable_line(item) + ": one value needs A = B");
    }
    const int count = static_cast<int>(n);
    for (int k = 0; k < count; ++k) values.push_back((count == 1 ? a : a + (b - a) * k / (count - 1)) * scale);
  }
  if (values.size() > 100000) throw Failure(kUsageError, std::string(option) + ": at most 100000 values");
  return values;
}

}  // namespace cornering::cli
