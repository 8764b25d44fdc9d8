// Tyre models, docs/model.md section 4.
#include "support.hpp"

using namespace cornering;

namespace {

const TyreParameters& rear() {
  static const Vehicle v = reference_vehicle();
  return v.rear_tyre.isotropic;
}

const TyreParameters& front() {
  static const Vehicle v = reference_vehicle();
  return v.front_tyre.isotropic;
}

// Far from the reference tyres: strongly negative E, C near 2, a peak load
// q4 below the loads tried.
const TyreParameters& unusual() {
  static const TyreParameters p{-2e-5, 1.3, 9e4, 1200.0, 1.9, -2.0};
  return p;
}

// Ft(s) straight from eq. (12), independently of the library's s^2 form.
double magic_formula_direct(const TyreParameters& p, double s, double Fz) {
  const double D = (p.q1 * Fz + p.q2) * Fz;
  const double BCD = p.q3 * std::sin(2.0 * std::atan(Fz / p.q4));
  const double B = BCD / (p.C * D);
  const double x = B * s;
  return D * std::sin(p.C * std::atan(x - p.E * (x - std::atan(x))));
}

}  // namespace

TEST_CASE("Magic Formula secant stiffness tends to BCD at zero slip", "[tyre]") {
  const TyreParameters& p = rear();
  const double Fz = 2731.0;
  const double BCD = p.q3 * std::sin(2.0 * std::atan(Fz / p.q4));
  CHECK(magic_formula_secant_stiffness(p, 0.0, Fz) == Approx(BCD).epsilon(1e-15));
  // Ft(s)/s = BCD (1 - (B s)^2 ((1 + E)/3 + C^2/6)) + O(s^4): the gap closes like s^2.
  const double D = (p.q1 * Fz + p.q2) * Fz;
  const double B = BCD / (p.C * D);
  const double c2 = B * B * ((1.0 + p.E) / 3.0 + p.C * p.C / 6.0);
  for (double s : {1e-8, 1e-6, 1e-4, 1e-3, 1e-2}) {
    const double secant = magic_formula_force(p, s, Fz) / s;
    INFO("s = " << s);
    CHECK(std::isfinite(secant));
    CHECK(std::abs((1.0 - secant / BCD) - c2 * s * s) <= 0.05 * c2 * s * s + 1e-15);
  }
}

TEST_CASE("Magic Formula: the s^2 series and the closed form join smoothly", "[tyre]") {
  const TyreParameters& p = rear();
  const double Fz = 3100.0;
  // Compare the library (series below (B s)^2 = 1e-8) with eq. (12) evaluated directly.
  for (double s : {1e-7, 4e-6, 5e-6, 6e-6, 1e-5, 1e-3, 0.02, 0.1, 0.3}) {
    const double direct = magic_formula_direct(p, s, Fz);
    INFO("s = " << s);
    CHECK(test::close(magic_formula_force(p, s, Fz), direct, 1e-12));
  }
}

TEST_CASE("Magic Formula peak force is D = mu Fz for C > 1", "[tyre]") {
  const TyreParameters& p = rear();
  const double Fz = 2500.0;
  double peak = 0.0;
  for (double s = 0.0; s < 1.0; s += 1e-4) peak = std::max(peak, magic_formula_force(p, s, Fz));
  const double D = (p.q1 * Fz + p.q2) * Fz;
  CHECK(peak == Approx(D).epsilon(1e-6));
}

TEST_CASE("Magic Formula: exact AD derivatives match central differences", "[tyre]") {
  const TyreParameters& p = rear();
  using AD = Dual<2>;
  for (double s : {0.0, 1e-6, 0.01, 0.05, 0.2}) {
    for (double Fz : {1500.0, 2731.0, 4500.0}) {
      const AD s2(s * s, 2, 0);
      const AD fz(Fz, 2, 1);
      const AD c = magic_formula_secant_stiffness(p, s2, fz);
      const double h2 = 1e-7 * std::max(s * s, 1e-6);
      const double hF = 1e-3;
      const double d_s2 = (magic_formula_secant_stiffness(p, s * s + h2, Fz) -
                           magic_formula_secant_stiffness(p, std::max(s * s - h2, 0.0), Fz)) /
                          (s * s + h2 - std::max(s * s - h2, 0.0));
      const double d_Fz = (magic_formula_secant_stiffness(p, s * s, Fz + hF) -
                           magic_formula_secant_stiffness(p, s * s, Fz - hF)) /
                          (2.0 * hF);
      INFO("s = " << s << ", Fz = " << Fz);
      CHECK(test::close(c.value(), magic_formula_secant_stiffness(p, s * s, Fz), 1e-15));
      CHECK(test::close(c.derivatives()[0], d_s2, 1e-5, 1.0));
      CHECK(test::close(c.derivatives()[1], d_Fz, 1e-7, 1e-3));
    }
  }
}

TEST_CASE("Magic Formula: the hand-written partials equal forward-mode AD of the formula", "[tyre]") {
  // Independent of the closed form: forward-mode AD (Dual) through every operation
  // of eqs. (12)-(14), on both sides of the small-slip series and past the peak.
  using AD = Dual<2>;
  for (const TyreParameters* tyre : {&front(), &rear(), &unusual()}) {
    const TyreParameters& p = *tyre;
    for (double s : {0.0, 1e-7, 3e-5, 1e-4, 1e-3, 0.01, 0.08, 0.3, 1.0}) {
      for (double Fz : {300.0, 1500.0, 2731.0, 4500.0, 7000.0}) {
        const AD reference = detail::magic_formula_secant_stiffness_impl(p, AD(s * s, 2, 0), AD(Fz, 2, 1));
        const SecantStiffness c = magic_formula_secant_stiffness_partials(p, s * s, Fz);
        INFO("s = " << s << ", Fz = " << Fz);
        CHECK(c.value == magic_formula_secant_stiffness(p, s * s, Fz));  // the residual's value, bit for bit
        CHECK(test::close(c.value, reference.value(), 1e-15));
        // d/d(s^2) holds (g' y' x - g) / x^2, x = B s: both ways of computing it
        // round to about 1e-16 / x^2 relative just above the series (x^2 >= 1e-8).
        const double B = slip_stiffness(p, Fz) / (p.C * friction_coefficient(p, Fz) * Fz);
        const double x2 = B * B * s * s;
        CHECK(test::close(c.d_s2, reference.derivatives()[0], 1e-12 + (x2 >= 1e-8 ? 1e-15 / x2 : 0.0)));
        CHECK(test::close(c.d_Fz, reference.derivatives()[1], 1e-13));
      }
    }
  }
}

TEST_CASE("Linear tyre stiffness and load sensitivity, eq. (15)", "[tyre]") {
  const TyreParameters& p = rear();
  const double Fz0 = 2731.0;
  const double h = 1e-2;
  const double numerical = (slip_stiffness(p, Fz0 + h) - slip_stiffness(p, Fz0 - h)) / (2.0 * h);
  CHECK(slip_stiffness_load_sensitivity(p, Fz0) == Approx(numerical).epsilon(1e-8));
  // The slip stiffness peaks at Fz = q4: there k = 0 and BCD = q3.
  CHECK(std::abs(slip_stiffness_load_sensitivity(p, p.q4)) < 1e-12);
  CHECK(slip_stiffness(p, p.q4) == Approx(p.q3).epsilon(1e-15));
}

