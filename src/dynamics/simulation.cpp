// Transient simulation with SUNDIALS CVODE (see simulation.hpp).
//
// The integrated state is X = (x, zT, zd): the equations of motion's x (u, v,
// r and the wheel spins, internal/dynamics.hpp) and the two integrators of
// the driver: the speed controller's on the drive torque and the path
// controller's on the steer angle. The loads' algebraic loop (ay, Mz2) is
// solved at every right-hand-side evaluation from its last value; the
// Jacobian is exact (AD through the loop by the implicit function theorem).
#include "cornering/dynamics/simulation.hpp"
#include "cornering/error.hpp"

#include "cornering/continuation/continuation.hpp"
#include "cornering/internal/drivetrain/differentials.hpp"
#include "cornering/internal/dynamics/dynamics.hpp"
#include "cornering/internal/steady_state/steady_state_report.hpp"
#include "cornering/io/text.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace cornering {

std::string_view to_string(SimulationStop s) {
  switch (s) {
    case SimulationStop::max_time: return "time";
    case SimulationStop::ay_reached: return "ay reached";
    case SimulationStop::loss_of_control: return "loss of control";
    case SimulationStop::start_failed: return "no start";
    case SimulationStop::integration_failed: return "integration failed";
    case SimulationStop::interrupted: return "interrupted";
    case SimulationStop::invalid_request: return "invalid request";
  }
  return "?";
}

bool SimulationResult::complete() const {
  return stop == SimulationStop::max_time || stop == SimulationStop::ay_reached ||
         stop == SimulationStop::loss_of_control;
}

double default_max_time(SimulationTest test, double ramp_ay) {
  if (test == SimulationTest::step_steer) return 5.0;
  return std::min(15.0 / ramp_ay + 10.0, 1e5);
}

double default_output_interval(SimulationTest test) { return test == SimulationTest::step_steer ? 0.002 : 0.05; }

std::string SimulationOptions::invalid_reason() const {
  auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  switch (test) {
    case SimulationTest::ramp_radius:
      if (!std::isfinite(held) || std::abs(held) < 2.0) return "the radius must be finite with |R| >= 2 m";
      break;
    case SimulationTest::ramp_steer:
      if (!std::isfinite(held) || held == 0.0) return "the steer angle must be finite and not 0";
      break;
    case SimulationTest::ramp_speed:
    case SimulationTest::step_steer:
    case SimulationTest::hold:
      if (!positive(held)) return "the speed must be finite and > 0";
      break;
  }
  if (test == SimulationTest::hold) {
    if (!std::isfinite(perturbation) || std::abs(perturbation) > 0.1) return "the perturbation must be finite, |p| <= 0.1 rad";
  } else if (test != SimulationTest::step_steer) {
    if (!positive(ramp_ay)) return "the ramp rate of ay must be finite and > 0";
    if (!(std::abs(ay_start) > 0.0) || !std::isfinite(ay_start)) return "the start ay must be finite and not 0";
    // A ramp starts at |ay_start| and only grows: an end at or below it is never reached.
    if (!(ay_end > std::abs(ay_start))) return "the end ay must be above the start ay, where the ramp starts";
  } else {
    if (!std::isfinite(step_steer) || step_steer == 0.0) return "the step steer angle must be finite and not 0";
    if (!positive(step_time)) return "the step time must be finite and > 0";
    if (!std::isfinite(step_from_ay)) return "the ay a step starts from must be finite";
    if (!(settle_band > 0.0 && settle_band < 1.0)) return "the settling band must be in (0, 1)";
    if (!positive(settle_time)) return "the settling time must be finite and > 0";
  }
  if (!(ay_end > 0.0)) return "the end ay must be > 0";
  if (!positive(max_time) || max_time > 1e5) return "the time bound must be in (0, 1e5] s";
  if (!positive(output_interval) || output_interval > max_time) return "the output interval must be in (0, max_time]";
  if (max_time / output_interval > 1e7) return "at most 1e7 samples";
  if (!positive(max_abs_beta) || !positive(max_curvature_error)) return "the loss-of-control bounds must be > 0";
  if (!(relative_tolerance > 1e-14 && relative_tolerance < 1e-2)) return "the relative tolerance must be in (1e-14, 1e-2)";
  return {};
}

namespace {

std::string format_number(double x) { return format_short(x, 6); }

/// ISO 7401's characteristic values of a step steer (StepResponse in
/// simulation.hpp), measured sample by sample so that no history is kept:
/// the response x = (r - r0) / (r_ss - r0) against the library's steady
/// yaw rate r_ss, with times from t50, the instant of half the steer change.
class StepResponseMeter {
 public:
  StepResponseMeter() = default;
  StepResponseMeter(double r0, double r_ss, double t50, double band) : r0_(r0), r_ss_(r_ss), t50_(t50), band_(band) {}

  void observe(double t, double r) {
    const double x = (r - r0_) / (r_ss_ - r0_);
    if (std::isnan(t90_) && x >= 0.9) {  // the first time x reaches 0.9, between this sample and the last
      t90_ = n_ == 0 || !(x > x_last_) ? t : t_last_ + (0.9 - x_last_) / (x - x_last_) * (t - t_last_);
    }
    if (n_ == 0 || x > x_peak_) {
      x_peak_ = x;
      t_peak_ = t;
    }
    if (!(std::abs(x - 1.0) <= band_)) t_outside_ = t;  // NaN counts as outside
    t_last_ = t;
    x_last_ = x;
    ++n_;
  }

  /// The values, or why there are none, for a run that ended at t_end with
  /// `stop`, the steer having stopped moving at t_steady, the response
  /// required to stay in the band over the last `window` seconds.
  void finish(SimulationStop stop, double t_end, double t_steady, double window, StepResponse& out) const {
    out.measured = false;
    if (stop == SimulationStop::loss_of_control) {
      out.why_not = "the car lost control at t = " + format_number(t_end) + " s: the response never settled";
      return;
    }
    if (stop != SimulationStop::max_time) {
      out.why_not = "the run ended before its time bound, at t = " + format_number(t_end) + " s (" +
                    std::string(to_string(stop)) + ")";
      return;
    }
    if (t_end - window < t_steady) {
      out.why_not = "the run of " + format_number(t_end) + " s is too short to see the response settle: it must last the " +
                    format_number(t_steady) + " s of the steer's change and " + format_number(window) +
                    " s more within the band";
      return;
    }
    if (!(t_outside_ < t_end - window)) {
      out.why_not = "the yaw rate did not settle to the steady state's " + format_number(r_ss_) + " rad/s: at t = " +
                    format_number(t_end) + " s it is " + format_number(r0_ + x_last_ * (r_ss_ - r0_)) + " rad/s, " +
                    format_number(100.0 * std::abs(x_last_ - 1.0)) + " % of the change away (the band: " +
                    format_number(100.0 * band_) + " % over the last " + format_number(window) + " s)";
      return;
    }
    out.measured = true;
    out.why_not.clear();
    out.response_time = t90_ - t50_;
    out.overshoot = std::max(0.0, x_peak_ - 1.0);
    out.peak_response_time = x_peak_ > 1.0 ? t_peak_ - t50_ : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  double r0_ = 0.0, r_ss_ = 1.0, t50_ = 0.0, band_ = 0.01;
  long n_ = 0;
  double t90_ = std::numeric_limits<double>::quiet_NaN();
  double x_peak_ = 0.0, t_peak_ = 0.0;
  double t_outside_ = std::numeric_limits<double>::infinity();  // the last sample outside the band
  double t_last_ = 0.0, x_last_ = 0.0;
};

template <class Diff>
class Simulator {
 public:
  using Mo = detail::Motion<Diff>;
  static constexpr int NX = Mo::NX;
  static constexpr int NE = NX + 2;  // + the torque and steer integrators
  static constexpr int kTorque = NX;
  static constexpr int kSteer = NX + 1;
  /// The differential's law in a transient: for a limited-slip differential a
  /// smooth clutch (it passes through stuck and slipping); ignored by the others.
  static constexpr int kRegime = -1;
  template <class T>
  using Ext = Eigen::Matrix<T, NE, 1>;

  Simulator(const Model& model, const SimulationOptions& o, const SimulationSink& sink)
      : model_(model), o_(o), sink_(sink) {
    const Vehicle& v = model.vehicle();
    R2_ = v.rear_axle.rolling_radius;
    m_ = v.body.mass;
    // Speed controller: m R2 du/dt ~ T, a PI with both poles at -2 rad/s.
    kp_torque_ = 4.0 * m_ * R2_;
    ki_torque_ = 4.0 * m_ * R2_;
    // Path controller: curvature ~ delta / (l + F), an integrator at 2 rad/s.
    ki_steer_ = 2.0 * (model.derived().l + model.derived().F);
  }

  SimulationResult run() {
    SimulationResult result;
    if (start(result)) integrate(result);
    if (o_.test == SimulationTest::step_steer && !result.response.measured && result.response.why_not.empty()) {
      result.response.why_not = result.message;  // no start
    }
    return result;
  }

 private:
  /// The reference of ay at time t (ramps).
  double ay_ref(double t) const { return sign_ * (std::abs(o_.ay_start) + o_.ramp_ay * t); }

  /// What the driver does at (t, X): steer angle, drive torque, the speed it
  /// aims at, and the curvature it holds (NaN where the test holds none).
  template <class T>
  struct Controls {
    T delta, torque, u_ref;
    double rho_ref = std::numeric_limits<double>::quiet_NaN();
  };

  template <class T>
  Controls<T> controls(double t, const Ext<T>& X) const {
    const T& u = X[0];
    Controls<T> c{X[kSteer], T(torque0_), u, std::numeric_limits<double>::quiet_NaN()};
    double du_ref = 0.0;
    switch (o_.test) {
      case SimulationTest::ramp_radius: {
        const double ur = std::sqrt(ay_ref(t) * o_.held);  // ay R > 0
        c.u_ref = T(ur);
        du_ref = o_.ramp_ay * std::abs(o_.held) / (2.0 * ur);
        c.rho_ref = 1.0 / o_.held;
        break;
      }
      case SimulationTest::ramp_steer: {
        // The speed that gives the ramp's ay on the curvature the car has now.
        const T rho = X[2] / u;
        const T rho_safe = value_of(rho) * sign_ > 1e-9 ? rho : T(sign_ * 1e-9);
        c.u_ref = sqrt(T(ay_ref(t) / rho_safe));
        du_ref = o_.ramp_ay / (2.0 * std::max(std::abs(value_of(rho)) * value_of(u), 1e-6));
        c.delta = T(o_.held);
        break;
      }
      case SimulationTest::ramp_speed:
        c.u_ref = T(o_.held);
        c.rho_ref = ay_ref(t) / (o_.held * o_.held);
        break;
      case SimulationTest::step_steer:
        c.delta = T(delta0_ + o_.step_steer * std::min(1.0, t / o_.step_time));
        c.u_ref = T(o_.held);  // the speed held
        break;
      case SimulationTest::hold:
        c.delta = T(delta0_);
        return c;  // both held
    }
    const double drag = model_.vehicle().body.drag_area / 2.0;
    const T feedforward = R2_ * (drag * c.u_ref * c.u_ref + m_ * du_ref);
    c.torque = feedforward + kp_torque_ * (c.u_ref - u) + X[kTorque];
    return c;
  }

  /// dX/dt at (t, X) with the loop values (ay, Mz2), and the loop's residual.
  template <class T>
  Feasibility rhs(double t, const Ext<T>& X, const T& ay, const T& Mz2, Ext<T>& Xdot, Eigen::Matrix<T, 2, 1>& g,
                  detail::Forces<T>* forces = nullptr) const {
    const Controls<T> c = controls(t, X);
    const typename Mo::template State<T> x = X.template head<NX>();
    typename Mo::template State<T> xdot;
    const Feasibility f = Mo::rates(model_, kRegime, x, c.delta, c.torque, ay, Mz2, xdot, g, forces);
    if (!f.ok()) return f;
    Xdot.template head<NX>() = xdot;
    const bool torque_held = o_.test == SimulationTest::hold;
    Xdot[kTorque] = torque_held ? T(0.0) : T(ki_torque_ * (c.u_ref - X[0]));
    Xdot[kSteer] = std::isnan(c.rho_ref) ? T(0.0) : T(ki_steer_ * (c.rho_ref - X[2] / X[0]));
    return {};
  }

  /// dX/dt in doubles, the loop solved from its last value.
  bool rates(double t, const Ext<double>& X, Ext<double>& Xdot, detail::Forces<double>* forces = nullptr) {
    const Controls<double> c = controls(t, X);
    const typename Mo::template State<double> x = X.template head<NX>();
    typename Mo::Loop w = loop_;
    if (!Mo::solve_loop(model_, kRegime, x, c.delta, c.torque, w)) return false;
    Eigen::Matrix<double, 2, 1> g;
    if (!rhs(t, X, w[0], w[1], Xdot, g, forces).ok() || !Xdot.allFinite()) return false;
    loop_ = w;
    return true;
  }

  /// d(dX/dt)/dX, exact: AD over (X, w), the loop eliminated.
  bool jacobian(double t, const Ext<double>& X, Eigen::Matrix<double, NE, NE>& J) {
    const Controls<double> c = controls(t, X);
    typename Mo::Loop w = loop_;
    if (!Mo::solve_loop(model_, kRegime, X.template head<NX>(), c.delta, c.torque, w)) return false;
    constexpr int K = NE + 2;
    using D = Dual<K>;
    Ext<D> Xd;
    for (int i = 0; i < NE; ++i) Xd[i] = D(X[i], K, i);
    const D ay(w[0], K, NE), mz(w[1], K, NE + 1);
    Ext<D> Xdot;
    Eigen::Matrix<D, 2, 1> g;
    if (!rhs(t, Xd, ay, mz, Xdot, g).ok()) return false;
    Eigen::Matrix<double, NE, NE> fx;
    Eigen::Matrix<double, NE, 2> fw;
    Eigen::Matrix<double, 2, NE> gx;
    Eigen::Matrix2d gw;
    for (int i = 0; i < NE; ++i) {
      fx.row(i) = Xdot[i].derivatives().template head<NE>().transpose();
      fw.row(i) = Xdot[i].derivatives().template tail<2>().transpose();
    }
    for (int i = 0; i < 2; ++i) {
      gx.row(i) = g[i].derivatives().template head<NE>().transpose();
      gw.row(i) = g[i].derivatives().template tail<2>().transpose();
    }
    J = fx - fw * gw.partialPivLu().solve(gx);
    return J.allFinite();
  }

  /// The sample at (t, X).
  bool sample(double t, const Ext<double>& X, SimulationSample& s) {
    detail::Forces<double> f;
    Ext<double> Xdot;
    if (!rates(t, X, Xdot, &f)) return false;
    const Controls<double> c = controls(t, X);
    s.t = t;
    s.u = X[0];
    s.v = X[1];
    s.r = X[2];
    s.omega21 = X[3];
    s.omega22 = NX == 5 ? X[4] : X[3];
    s.delta = c.delta;
    s.torque = c.torque;
    s.ay = loop_[0];
    s.Mz2 = loop_[1];
    s.beta = s.v / s.u;
    s.rho = s.r / s.u;
    s.xi21 = s.omega21 * R2_ / s.u - 1.0;
    s.xi22 = s.omega22 * R2_ / s.u - 1.0;
    s.Fz11 = f.Fz.Fz11;
    s.Fz12 = f.Fz.Fz12;
    s.Fz21 = f.Fz.Fz21;
    s.Fz22 = f.Fz.Fz22;
    s.delta_minus_l_rho = s.delta - model_.derived().l * s.rho;
    return true;
  }

  /// The initial state: the steady state the test starts from.
  bool start(SimulationResult& result) {
    Manoeuvre man;
    double ay0 = o_.ay_start;
    switch (o_.test) {
      case SimulationTest::ramp_radius:
        man = Manoeuvre::constant_radius(o_.held);
        sign_ = o_.held > 0.0 ? 1.0 : -1.0;
        break;
      case SimulationTest::ramp_steer:
        man = Manoeuvre::constant_steer(o_.held);
        sign_ = o_.held > 0.0 ? 1.0 : -1.0;
        break;
      case SimulationTest::ramp_speed:
        man = Manoeuvre::constant_speed(o_.held);
        sign_ = o_.ay_start > 0.0 ? 1.0 : -1.0;
        break;
      case SimulationTest::step_steer:
        man = Manoeuvre::constant_speed(o_.held);
        ay0 = o_.step_from_ay;  // 0: straight running
        sign_ = o_.step_steer > 0.0 ? 1.0 : -1.0;
        break;
      case SimulationTest::hold:
        man = Manoeuvre::constant_speed(o_.held);
        sign_ = o_.ay_start >= 0.0 ? 1.0 : -1.0;
        break;
    }
    if (o_.test != SimulationTest::step_steer) ay0 = sign_ * std::abs(ay0);
    SteadyStateSolver solver(model_, man);
    const SolveResult r = solver.solve(ay0);
    if (!r.summary.converged() || !(r.state.u > 0.0)) {
      result.stop = SimulationStop::start_failed;
      result.message = "no steady state to start from at ay = " + format_number(ay0) +
                       " m/s^2: " + (r.summary.converged() ? "the speed is 0 there" : r.summary.message);
      return false;
    }
    const detail::Kinematics<double> k = detail::kinematics_of(r.state);
    detail::Forces<double> f;
    detail::evaluate_forces(model_, k, f);
    x0_.setZero();
    x0_.template head<NX>() = Mo::state_of(model_, k);
    torque0_ = Mo::torque_of(model_, f);
    delta0_ = k.delta;
    loop_ = {k.ay, k.Mz2};
    if (o_.test == SimulationTest::hold) x0_[1] += o_.perturbation * x0_[0];  // beta + perturbation
    // The integrators start where the controllers give the steady inputs.
    x0_[kSteer] = k.delta;
    if (o_.test != SimulationTest::hold) x0_[kTorque] = torque0_ - controls(0.0, x0_).torque;
    if (o_.test == SimulationTest::step_steer) target(result, k);
    return true;
  }

  /// Step steer: the steady state at the same speed and the final steer
  /// angle, on the principal branch, which the response is measured against.
  void target(SimulationResult& result, const detail::Kinematics<double>& k) {
    StepResponse& out = result.response;
    const double delta_end = delta0_ + o_.step_steer;
    CurveTracer tracer(model_);
    const std::vector<SolveResult> at =
        tracer.solve_on_branch(Manoeuvre::constant_speed(o_.held), BranchParameter::steer, {delta_end});
    out.yaw_rate_start = k.rho * std::sqrt(k.u2);
    if (at.empty() || !at.front().summary.converged()) {
      const std::string where = "u = " + format_number(o_.held) + " m/s and delta = " + format_number(delta_end) + " rad";
      out.why_not = at.empty() || at.front().summary.message.empty()
                        ? "no steady state at " + where + " to measure the response against"
                        : "nothing to measure the response against at " + where + ": " + at.front().summary.message;
      return;
    }
    out.steady = at.front().state;
    out.steady_found = true;
    out.yaw_rate_steady = out.steady.rho * out.steady.u;
    const double change = out.yaw_rate_steady - out.yaw_rate_start;
    // A change of the yaw rate lost in the integration's error is none to measure.
    if (!(std::abs(change) > 1e-6 * (std::abs(out.yaw_rate_start) + o_.held / model_.derived().l))) {
      out.why_not = "the yaw rate does not change between the start and the steady state at delta = " +
                    format_number(delta_end) + " rad: no response to measure";
      return;
    }
    meter_ = StepResponseMeter(out.yaw_rate_start, out.yaw_rate_steady, 0.5 * o_.step_time, o_.settle_band);
    metering_ = true;
  }

  /// Hands a sample over and measures it.
  void emit(SimulationResult& result, const SimulationSample& s) {
    if (result.sample_count == 0) result.first = s;
    result.last = s;
    ++result.sample_count;
    if (metering_) meter_.observe(s.t, s.r);
    if (sink_) sink_(s);
  }

  // CVODE callbacks.
  static int f_cb(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Simulator*>(user);
    const Ext<double> X = Eigen::Map<const Ext<double>>(N_VGetArrayPointer(y));
    Ext<double> Xdot;
    if (!self->rates(t, X, Xdot)) return 1;  // recoverable: CVODE tries a smaller step
    Eigen::Map<Ext<double>>(N_VGetArrayPointer(ydot)) = Xdot;
    return 0;
  }
  static int jac_cb(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Simulator*>(user);
    const Ext<double> X = Eigen::Map<const Ext<double>>(N_VGetArrayPointer(y));
    Eigen::Matrix<double, NE, NE> A;
    if (!self->jacobian(t, X, A)) return 1;
    Eigen::Map<Eigen::Matrix<double, NE, NE>>(SUNDenseMatrix_Data(J)) = A;  // column-major, contiguous
    return 0;
  }
  static int root_cb(realtype t, N_Vector y, realtype* g, void* user) {
    auto* self = static_cast<Simulator*>(user);
    const Ext<double> X = Eigen::Map<const Ext<double>>(N_VGetArrayPointer(y));
    const Controls<double> c = self->controls(t, X);
    const double u = X[0];
    g[0] = self->o_.max_abs_beta - std::abs(X[1] / u);
    g[1] = std::isnan(c.rho_ref) ? 1.0
                                 : self->o_.max_curvature_error * std::abs(c.rho_ref) - std::abs(X[2] / u - c.rho_ref);
    // |ay| at the end value: the loop's ay of the last evaluation is accurate
    // enough to find the crossing, which CVODE then refines.
    typename Mo::Loop w = self->loop_;
    Mo::solve_loop(self->model_, kRegime, X.template head<NX>(), c.delta, c.torque, w);
    g[2] = std::isfinite(self->o_.ay_end) ? self->o_.ay_end - std::abs(w[0]) : 1.0;
    return 0;
  }
  static void error_cb(int, const char*, const char*, char* msg, void* user) {
    static_cast<Simulator*>(user)->cvode_message_ = msg ? msg : "";
  }

  void integrate(SimulationResult& result) {
    SUNContext ctx = nullptr;
    if (SUNContext_Create(nullptr, &ctx) != 0) throw Error("SUNDIALS: cannot create a context");
    N_Vector y = N_VNew_Serial(NE, ctx);
    N_Vector atol = N_VNew_Serial(NE, ctx);
    SUNMatrix A = SUNDenseMatrix(NE, NE, ctx);
    SUNLinearSolver LS = y && A ? SUNLinSol_Dense(y, A, ctx) : nullptr;
    void* cv = CVodeCreate(CV_BDF, ctx);
    struct Release {
      SUNContext& ctx;
      N_Vector& y;
      N_Vector& atol;
      SUNMatrix& A;
      SUNLinearSolver& LS;
      void*& cv;
      ~Release() {
        if (cv) CVodeFree(&cv);
        if (LS) SUNLinSolFree(LS);
        if (A) SUNMatDestroy(A);
        if (atol) N_VDestroy(atol);
        if (y) N_VDestroy(y);
        if (ctx) SUNContext_Free(&ctx);
      }
    } release{ctx, y, atol, A, LS, cv};
    if (!y || !atol || !A || !LS || !cv) throw std::bad_alloc();
    Eigen::Map<Ext<double>>(N_VGetArrayPointer(y)) = x0_;
    // Absolute tolerances: the relative one times each state's scale.
    Ext<double> scale;
    const double u0 = std::max(1.0, x0_[0]);
    scale.setConstant(u0);
    scale[1] = u0;
    scale[2] = u0 / model_.derived().l;
    for (int i = 3; i < NX; ++i) scale[i] = u0 / R2_;
    scale[kTorque] = m_ * model_.vehicle().gravity * R2_;
    scale[kSteer] = 1.0;
    Eigen::Map<Ext<double>>(N_VGetArrayPointer(atol)) = o_.relative_tolerance * 1e-2 * scale;
    bool ok = CVodeInit(cv, &Simulator::f_cb, 0.0, y) == CV_SUCCESS;
    ok = ok && CVodeSetUserData(cv, this) == CV_SUCCESS;
    ok = ok && CVodeSVtolerances(cv, o_.relative_tolerance, atol) == CV_SUCCESS;
    ok = ok && CVodeSetLinearSolver(cv, LS, A) == CV_SUCCESS;
    ok = ok && CVodeSetJacFn(cv, &Simulator::jac_cb) == CV_SUCCESS;
    ok = ok && CVodeSetMaxNumSteps(cv, 200000) == CV_SUCCESS;
    // A slow ramp stays honest: no step longer than a sample.
    ok = ok && CVodeSetMaxStep(cv, o_.output_interval) == CV_SUCCESS;
    ok = ok && CVodeRootInit(cv, 3, &Simulator::root_cb) == CV_SUCCESS;
    ok = ok && CVodeSetErrHandlerFn(cv, &Simulator::error_cb, this) == CV_SUCCESS;
    if (o_.test == SimulationTest::step_steer) ok = ok && CVodeSetStopTime(cv, o_.step_time) == CV_SUCCESS;
    if (!ok) throw Error("CVODE: set-up failed");

    SimulationSample s;
    if (!sample(0.0, x0_, s)) {
      result.stop = SimulationStop::start_failed;
      result.message = "the start state cannot be evaluated";
      return;
    }
    emit(result, s);
    result.stop = SimulationStop::max_time;
    const long n = static_cast<long>(std::floor(o_.max_time / o_.output_interval + 1e-9));
    double t = 0.0;
    for (long i = 1; i <= n; ++i) {
      if (o_.cancel && o_.cancel->load()) {
        result.stop = SimulationStop::interrupted;
        result.message = "interrupted at t = " + format_number(t) + " s";
        break;
      }
      const double tout = i * o_.output_interval;
      int flag = CVode(cv, tout, y, &t, CV_NORMAL);
      while (flag == CV_TSTOP_RETURN) {  // the end of the steer step: carry on past the kink
        CVodeSetStopTime(cv, o_.max_time * 2.0);
        flag = CVode(cv, tout, y, &t, CV_NORMAL);
      }
      const Ext<double> X = Eigen::Map<const Ext<double>>(N_VGetArrayPointer(y));
      if (flag < 0) {
        result.stop = SimulationStop::integration_failed;
        result.message = "CVODE failed at t = " + format_number(t) + " s: " + printable_line(cvode_message_);
        break;
      }
      if (!sample(t, X, s)) {
        result.stop = SimulationStop::integration_failed;
        result.message = "the state at t = " + format_number(t) + " s cannot be evaluated";
        break;
      }
      emit(result, s);
      if (flag == CV_ROOT_RETURN) {
        int roots[3] = {0, 0, 0};
        CVodeGetRootInfo(cv, roots);
        if (roots[2] != 0) {
          result.stop = SimulationStop::ay_reached;
          result.message = "|ay| reached " + format_number(o_.ay_end) + " m/s^2 at t = " + format_number(t) + " s";
        } else {
          result.stop = SimulationStop::loss_of_control;
          result.message = std::string(roots[0] != 0 ? "|beta| passed " + format_number(o_.max_abs_beta) + " rad"
                                                     : "the curvature left its reference by " +
                                                           format_number(100.0 * o_.max_curvature_error) + " %") +
                           " at t = " + format_number(t) + " s, ay = " + format_number(s.ay) + " m/s^2";
        }
        break;
      }
    }
    if (result.stop == SimulationStop::max_time) result.message = "reached t = " + format_number(t) + " s";
    long steps = 0;
    CVodeGetNumSteps(cv, &steps);
    result.steps = steps;
    if (metering_) meter_.finish(result.stop, result.last.t, o_.step_time, o_.settle_time, result.response);
  }

  const Model& model_;
  const SimulationOptions& o_;
  const SimulationSink& sink_;
  StepResponseMeter meter_;
  bool metering_ = false;
  double R2_ = 0.0, m_ = 0.0;
  double kp_torque_ = 0.0, ki_torque_ = 0.0, ki_steer_ = 0.0;
  double sign_ = 1.0;
  double torque0_ = 0.0;
  double delta0_ = 0.0;
  Ext<double> x0_ = Ext<double>::Zero();
  typename Mo::Loop loop_ = Mo::Loop::Zero();
  std::string cvode_message_;
};

}  // namespace

SimulationResult simulate(const Model& model, const SimulationOptions& options, const SimulationSink& sink) {
  const std::string why = options.invalid_reason();
  if (!why.empty()) throw OptionsError("SimulationOptions: " + why);
  if (model.longitudinal()) {
    throw OptionsError("simulate runs the equations of motion of the paper's model: use a model without "
                       "ModelOptions::longitudinal (no --ax, --pitch-transfer paper)");
  }
  return detail::with_differential(model.differential(), [&](auto policy) {
    using Policy = decltype(policy);
    if constexpr (std::is_same_v<Policy, detail::CustomDifferential>) {
      // A user's law that always holds the wheels together moves them as one:
      // the locked equations of motion (two spin states would need its torque).
      const DifferentialLaw& law = *model.differential_law();
      if (law.regimes() == 1 && law.wheels_together(0)) {
        Simulator<detail::LockedDifferential> sim(model, options, sink);
        return sim.run();
      }
    }
    Simulator<Policy> sim(model, options, sink);
    return sim.run();
  });
}

SimulationResult simulate(const Model& model, const SimulationOptions& options) {
  std::vector<SimulationSample> samples;
  SimulationResult result = simulate(model, options, [&samples](const SimulationSample& s) { samples.push_back(s); });
  result.samples = std::move(samples);
  return result;
}

}  // namespace cornering
