"""Steady-state cornering of road vehicles with a locked, open or limited-slip differential.

The C++ library `cornering` from Python: the commands of the `cornering` CLI as functions whose
keywords are the CLI's option names (``--steer-deg`` -> ``steer_deg``), returning a :class:`Result`,
numpy arrays keyed by the CSV's column names with the CSV's units (SI, radians)::

    import cornering
    car = cornering.Vehicle.builtin("compact_rwd")
    r = cornering.sweep(car, speed=[10, 20, 30], differential="open")
    r["ay"], r["delta_minus_l_rho"]        # m/s^2, rad
    r.curves["stop"]                       # how each curve ended

Errors are exceptions derived from :class:`Error` with the library's message: :class:`VehicleError`
(a vehicle or tyre file, or a key of one), :class:`OptionsError` (a keyword's value, a model a command refuses),
:class:`NoSteadyState` (a requested steady state that does not exist). The long calls release the
GIL (two threads run in parallel) and stop on Ctrl-C with KeyboardInterrupt. docs/python.md has
the whole of it.
"""

from collections.abc import Mapping
import warnings

import numpy as np

from ._cornering import Error, OptionsError, Vehicle, VehicleError, version as __version__
from . import _cornering

__all__ = [
    "Error", "OptionsError", "VehicleError", "NoSteadyState", "Vehicle", "Result",
    "solve", "sweep", "metrics", "map", "simulate", "tyre", "ymd", "gg",
]


class NoSteadyState(Error):
    """A requested steady state does not exist (or was not found): what the CLI exits 4 for.

    ``result`` holds what did solve, and ``result.failures`` every request that did not, with the
    library's message.
    """

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


class Result(Mapping):
    """The rows of a command's CSV as columns: ``result[name]`` is a numpy array.

    The names, order, units and values are the CSV's (docs/results.md): numbers as float64 (SI,
    radians), whole numbers as int64, flags as bool, words as numpy str arrays. A column that the
    CSV leaves empty somewhere (an optional number such as ``understeer_gradient`` at a fold, the
    steady-state columns of a map node without one) is a ``numpy.ma.MaskedArray``, masked there:
    no array holds a NaN. ``units[name]`` and ``meanings[name]`` describe each column.
    Other outputs of a command are attributes (``curves``, ``failures``, ``stop``, ...).
    """

    def __init__(self, command, columns):
        self.command = command
        self._arrays = {}
        self.units, self.meanings, self.types = {}, {}, {}
        for name, unit, meaning, kind, values in columns:
            self._arrays[name] = values
            self.units[name], self.meanings[name], self.types[name] = unit, meaning, kind

    def __getitem__(self, name):
        return self._arrays[name]

    def __iter__(self):
        return iter(self._arrays)

    def __len__(self):
        return len(self._arrays)

    @property
    def rows(self):
        """The number of rows."""
        return len(next(iter(self._arrays.values()))) if self._arrays else 0

    def where(self, mask):
        """A Result of the rows where the boolean array ``mask`` is true (e.g. ``r["curve"] == 0``)."""
        mask = np.asarray(mask, dtype=bool)
        if mask.shape != (self.rows,):
            raise ValueError(f"where: expected a mask of {self.rows} rows, got shape {mask.shape}")
        picked = Result(self.command, [])
        for name, values in self._arrays.items():
            picked._arrays[name] = values[mask]
        picked.units, picked.meanings, picked.types = dict(self.units), dict(self.meanings), dict(self.types)
        return picked

    def to_pandas(self):
        """The columns as a pandas DataFrame (masked values become pandas' missing values).

        Raises ImportError when pandas is not installed.
        """
        try:
            import pandas
        except ImportError as e:
            raise ImportError("Result.to_pandas() needs pandas, which is not installed "
                              "(apt install python3-pandas, or pip install pandas); "
                              "the columns are numpy arrays already: dict(result)") from e
        data = {}
        for name, values in self._arrays.items():
            if isinstance(values, np.ma.MaskedArray):
                mask = np.ma.getmaskarray(values)
                kind = {"f": "Float64", "i": "Int64", "b": "boolean"}[values.dtype.kind]
                column = pandas.array(np.ma.getdata(values), dtype=kind)
                column[mask] = pandas.NA
                data[name] = column
            else:
                data[name] = values
        return pandas.DataFrame(data)

    def __repr__(self):
        names = ", ".join(list(self._arrays)[:8]) + (", ..." if len(self._arrays) > 8 else "")
        return f"<cornering.Result of {self.command}: {self.rows} rows, {len(self)} columns: {names}>"


def _result(command, out):
    result = Result(command, out["columns"])
    if out.get("dropped"):
        warnings.warn(f"cornering.{command}: {out['dropped']} rows held a value that is not finite; "
                      "they are left out, as the CSV leaves them out", RuntimeWarning, stacklevel=3)
    return result


def _values(name, values):
    """A keyword's list of numbers: a number, a sequence or an array."""
    if values is None:
        return None
    array = np.atleast_1d(np.asarray(values, dtype=float))
    if array.ndim != 1:
        raise OptionsError(f"{name}: expected a number or a list of numbers")
    return [float(x) for x in array]


def _number(name, value):
    """A keyword's number, or None."""
    if value is None:
        return None
    try:
        return float(value)
    except (TypeError, ValueError):
        raise OptionsError(f"{name}: expected a number, got {value!r}") from None


def _grid(name, values):
    """A grid keyword as the CLI's grid option takes it: a str of comma-separated items, each a
    number or "A:B:N" (N values from A to B, both included), or a number, a sequence or an array
    (whose items may be such strs too). Numbers pass as their shortest round-trip text, which the
    library reads back to the same double."""
    if values is None:
        raise OptionsError(f"{name}: expected a number, a list of numbers or 'A:B:N'")
    if isinstance(values, str):
        return [values]
    if np.ndim(values) > 1:
        raise OptionsError(f"{name}: expected a number, a list of numbers or 'A:B:N'")
    items = []
    for x in np.atleast_1d(np.asarray(values, dtype=object)):
        if isinstance(x, str):
            items.append(x)
        else:
            try:
                items.append(repr(float(x)))
            except (TypeError, ValueError):
                raise OptionsError(f"{name}: expected a number, a list of numbers or 'A:B:N', "
                                   f"got {values!r}") from None
    return items


def _whole(name, value):
    """A keyword's whole number."""
    try:
        whole = not isinstance(value, bool) and float(value).is_integer()
    except (TypeError, ValueError):
        whole = False
    if not whole:
        raise OptionsError(f"{name}: expected a whole number, got {value!r}")
    return int(value)


def _manoeuvre(speed, steer_deg, radius):
    given = [(k, v) for k, v in (("speed", speed), ("steer_deg", steer_deg), ("radius", radius)) if v is not None]
    if len(given) != 1:
        raise OptionsError("give exactly one of speed, steer_deg, radius")
    kind, values = given[0]
    return kind, _values(kind, values)


def _vehicle(vehicle):
    if vehicle is None:
        return Vehicle.builtin("compact_rwd")
    if isinstance(vehicle, str):
        return Vehicle.load(vehicle)
    if not isinstance(vehicle, Vehicle):
        raise OptionsError(f"vehicle: expected a cornering.Vehicle or a path, got {type(vehicle).__name__}")
    return vehicle


def _model(tyre, differential, no_mz2_load_coupling, stability, kinematics, max_slip, max_angle_deg, pitch_transfer):
    return _cornering.ModelChoices(tyre, differential or "", bool(no_mz2_load_coupling), stability,
                                   kinematics or "", max_slip, max_angle_deg, pitch_transfer)


def _vary(vary):
    if isinstance(vary, str):
        return [vary]
    return list(vary)


def solve(vehicle=None, *, speed=None, steer_deg=None, radius=None, ax=None, ay, vary=(), jobs=0,
          tyre="magic-formula", differential=None, no_mz2_load_coupling=False, stability="motion",
          kinematics=None, max_slip=None, max_angle_deg=None, pitch_transfer="paper"):
    """Steady states of a manoeuvre at lateral accelerations ``ay`` [m/s^2]: ``cornering solve``.

    One manoeuvre kind: ``speed`` [m/s], ``steer_deg`` [deg] or ``radius`` [m] (a number or a list).
    ``vary``: study keys "KEY=START:STOP:N" (every combination, a column each); ``jobs``: threads
    for the variants (0: all cores). ``ax`` [m/s^2] (``--ax``, with ``speed`` only): the longitudinal
    acceleration held, quasi-steady states (``stable`` is then masked: not judged). The model keywords
    are those of every command, ``pitch_transfer`` "paper" or "full" too (docs/python.md).
    Returns the CSV's columns, one row per solved state, in request order. Raises NoSteadyState
    when a request has no steady state (its ``result`` has the rest, ``result.failures`` why).
    """
    kind, held = _manoeuvre(speed, steer_deg, radius)
    out = _cornering.solve(_vehicle(vehicle), _model(tyre, differential, no_mz2_load_coupling, stability,
                                                     kinematics, max_slip, max_angle_deg, pitch_transfer),
                           kind, held, _number("ax", ax), _values("ay", ay), _vary(vary), int(jobs))
    result = _result("solve", out)
    result.failures = Result("solve failures", out["failures"])
    if result.failures.rows:
        messages = list(result.failures["message"])
        more = f" (and {len(messages) - 1} more)" if len(messages) > 1 else ""
        raise NoSteadyState(f"{len(messages)} of {len(messages) + result.rows} requested steady states did not "
                            f"solve: {messages[0]}{more}", result)
    return result


def sweep(vehicle=None, *, speed=None, steer_deg=None, radius=None, ax=None, ay_max=None, vary=(), jobs=0,
          tyre="magic-formula", differential=None, no_mz2_load_coupling=False, stability="motion",
          kinematics=None, max_slip=None, max_angle_deg=None, pitch_transfer="paper"):
    """Whole handling curves through their folds: ``cornering sweep``.

    One curve per value of ``speed`` [m/s], ``steer_deg`` [deg] or ``radius`` [m] (and per variant of
    ``vary``); ``ay_max`` [m/s^2] stops each curve there; ``ax`` [m/s^2] as in :func:`solve`. Returns
    the CSV's columns, one row per point (``curve``, the state, ``understeer_gradient`` [rad s^2/m],
    ``point``: regular, start, fold, end, stability, stick, slip; vehicle, differential, tyre, the
    varied keys). ``result.curves``: one row per curve (curve, manoeuvre, held, labels, varied keys,
    stop, stop_message, complete). A curve cut short is not an exception: its ``complete`` is False.
    """
    kind, held = _manoeuvre(speed, steer_deg, radius)
    out = _cornering.sweep(_vehicle(vehicle), _model(tyre, differential, no_mz2_load_coupling, stability,
                                                     kinematics, max_slip, max_angle_deg, pitch_transfer),
                           kind, held, _number("ax", ax), _number("ay_max", ay_max), _vary(vary), int(jobs))
    result = _result("sweep", out)
    result.curves = Result("sweep curves", out["curves"])
    return result


def metrics(vehicle=None, *, speed=None, steer_deg=None, radius=None, ax=None, ay_max=None, at_ay=(), vary=(),
            jobs=0, tyre="magic-formula", differential=None, no_mz2_load_coupling=False, stability="motion",
            kinematics=None, max_slip=None, max_angle_deg=None, pitch_transfer="paper"):
    """Handling metrics, one row per curve: ``cornering metrics``.

    The curves as in :func:`sweep` (``ax`` too); ``at_ay`` [m/s^2]: the per-ay metrics, columns ``*_at_A`` with A
    the value in its shortest form (4.0 -> ``delta_at_4``). Units as in the CSV (docs/commands.md).
    """
    kind, held = _manoeuvre(speed, steer_deg, radius)
    out = _cornering.metrics(_vehicle(vehicle), _model(tyre, differential, no_mz2_load_coupling, stability,
                                                       kinematics, max_slip, max_angle_deg, pitch_transfer),
                             kind, held, _number("ax", ax), _number("ay_max", ay_max), _values("at_ay", at_ay),
                             _vary(vary), int(jobs))
    return _result("metrics", out)


_MAP_PLANES = {
    ("steer_deg", "speed"): "steer-speed",
    ("radius", "speed"): "radius-speed",
    ("ay", "speed"): "ay-speed",
    ("ay", "radius"): "ay-radius",
}


def map(vehicle=None, *, steer_deg=None, speed=None, radius=None, ay=None, ax=None, no_curves=False, jobs=0,
        tyre="magic-formula", differential=None, no_mz2_load_coupling=False, stability="motion",
        kinematics=None, max_slip=None, max_angle_deg=None, pitch_transfer="paper"):
    """Every steady state over two inputs: ``cornering map``.

    Two of ``steer_deg`` [deg], ``speed`` [m/s], ``radius`` [m], ``ay`` [m/s^2], each a list of grid
    values: steer_deg and speed (the MAP), radius and speed, ay and speed, ay and radius (the handling
    surface). Returns the CSV's rows: the nodes (``kind`` node, ``status`` solved or why not: the
    state's columns are masked where there is none), then the points of the limit (fold), stability
    and edge curves unless ``no_curves``. ``result.plane``, ``result.notes`` (one line per curve),
    ``result.complete`` (False when a curve was cut short by the numerics). ``jobs``: threads for the
    grid lines. ``ax`` [m/s^2] (``--ax``, speed lines only): the longitudinal acceleration held on every
    line (the quasi-steady model; no stability curve then).
    """
    given = tuple(k for k, v in (("steer_deg", steer_deg), ("radius", radius), ("ay", ay), ("speed", speed))
                  if v is not None)
    order = {"steer_deg": 0, "ay": 0, "radius": 1, "speed": 2}
    given = tuple(sorted(given, key=lambda k: order[k]))
    if given == ("ay", "radius", "speed") or given not in _MAP_PLANES:
        raise OptionsError("map takes two inputs: steer_deg and speed (the MAP), radius and speed, ay and speed, "
                           "or ay and radius (the handling surface)")
    values = {"steer_deg": steer_deg, "radius": radius, "ay": ay, "speed": speed}
    out = _cornering.map(_vehicle(vehicle), _model(tyre, differential, no_mz2_load_coupling, stability,
                                                   kinematics, max_slip, max_angle_deg, pitch_transfer),
                         _MAP_PLANES[given], _values(given[0], values[given[0]]),
                         _values(given[1], values[given[1]]), _number("ax", ax), bool(no_curves), int(jobs))
    result = _result("map", out)
    result.plane = out["plane"]
    result.notes = {"fold": out["fold_note"], "stability": out["stability_note"], "edge": out["edge_note"]}
    result.complete = out["complete"]
    return result


def simulate(vehicle=None, *, speed=None, steer_deg=None, radius=None, ramp_ay=None, step_steer_deg=None,
             step_time=None, step_from_ay=None, ay_start=None, ay_end=None, max_time=None, output_interval=None,
             tyre="magic-formula", differential=None, no_mz2_load_coupling=False, stability="motion",
             kinematics=None, max_slip=None, max_angle_deg=None, pitch_transfer="paper"):
    """A transient test of the equations of motion (CVODE): ``cornering simulate``.

    One of ``speed`` [m/s], ``steer_deg`` [deg], ``radius`` [m] (a number), and one test: a slow ramp,
    ``ramp_ay`` [m/s^2 per s] from ``ay_start`` (0.5) to ``ay_end`` [m/s^2]; or a step steer (ISO
    7401, needs speed) of ``step_steer_deg`` [deg] over ``step_time`` [s] (0.05) from the steady
    turn at ``step_from_ay`` [m/s^2] (0). ``max_time`` [s] (ramps 15/rate + 10, step 5),
    ``output_interval`` [s] (ramps 0.05, step 0.002). Returns the time history (the CSV's columns);
    ``result.stop``, ``result.message``, ``result.complete``, ``result.steps`` and for a step steer
    ``result.response`` (yaw_rate_steady [rad/s], response_time [s], peak_response_time [s],
    overshoot [-], None where not measured).
    """
    kind, held = _manoeuvre(speed, steer_deg, radius)
    if len(held) != 1:
        raise OptionsError(f"{kind}: simulate takes one value")
    number = lambda x: None if x is None else float(x)  # noqa: E731
    out = _cornering.simulate(_vehicle(vehicle), _model(tyre, differential, no_mz2_load_coupling, stability,
                                                        kinematics, max_slip, max_angle_deg, pitch_transfer),
                              kind, held[0], number(ramp_ay), number(step_steer_deg), number(step_time),
                              number(step_from_ay), number(ay_start), number(ay_end), number(max_time),
                              number(output_interval))
    result = _result("simulate", out)
    result.stop, result.message, result.complete, result.steps = (out["stop"], out["message"], out["complete"],
                                                                  out["steps"])
    result.response = out.get("response")
    return result


def tyre(tir=None, *, vehicle=None, axle=None, fz=None, kappa=None, alpha_deg=None, gamma_deg=None, vx=None,
         combined_slip=None):
    """One tyre on its own: ``cornering tyre``.

    Either ``tir``, a tyre property file (MF 5.2, 6.1, 6.2), or ``vehicle`` and ``axle`` ("front" or
    "rear"). Lists: ``fz`` [N] (default FNOMIN, or the static wheel load), ``kappa`` [-] (0),
    ``alpha_deg`` [deg] (0), ``gamma_deg`` [deg] (0, or the left wheel's of the axle's camber), ``vx``
    [m/s] (LONGVL, or 20); every combination, kappa fastest. ``combined_slip``: auto, magic-formula or
    friction-ellipse (property files). Returns Fz, kappa, alpha, gamma, Vx, Fx, Fy, Mz, tyre_limit
    (SI, radians, ISO-W); ``result.warning`` what the CLI warns of the file's combined slip.
    """
    if vehicle is not None or axle is not None:
        vehicle = _vehicle(vehicle)
    out = _cornering.tyre(tir, vehicle, axle or "", _values("fz", fz), _values("kappa", kappa) or [],
                          _values("alpha_deg", alpha_deg) or [], _values("gamma_deg", gamma_deg),
                          _values("vx", vx), combined_slip or "")
    result = _result("tyre", out)
    result.warning = out["warning"]
    return result


def ymd(vehicle=None, *, speed, beta_deg, steer_deg, trim=True, jobs=0,
        tyre="magic-formula", differential=None, no_mz2_load_coupling=False, stability="motion",
        kinematics=None, max_slip=None, max_angle_deg=None, pitch_transfer="paper"):
    """The yaw moment diagram (Milliken moment method) at one speed: ``cornering ymd``.

    ``speed`` [m/s], a number. ``beta_deg`` [deg], the sideslip angles (the nodes along each line),
    and ``steer_deg`` [deg], the road steer angles (one constant-steer line each): each a list of
    numbers or a str as the CLI's option takes it, "A:B:N" (N values from A to B) or "1,2,3".
    ``trim=False`` is ``--no-trim`` (the nodes only); ``jobs``: threads for the lines (0: all cores).
    The diagram is drawn at ax = 0 with the paper's pitch balance (``pitch_transfer="full"`` raises
    OptionsError). Returns the CSV's rows, per constant-steer line its nodes then its trim points:
    kind (node, trim), i, j, beta, delta [rad], u [m/s], ay [m/s^2], N [N m], Cn [-], the state,
    dN_dbeta, dN_ddelta [N m/rad], status, message (a node without a balance has its state masked).
    ``result.metrics``: one row, the ``--metrics`` CSV (trim_ay_max [m/s^2], limit_Cn, the moment
    derivatives [N m/rad], solved, empty, ...).
    """
    def _speed(u):
        if u is None:
            raise OptionsError("speed: ymd draws the diagram at one speed [m/s]")
        return _number("speed", u)

    out = _cornering.ymd(_vehicle(vehicle), _model(tyre, differential, no_mz2_load_coupling, stability,
                                                   kinematics, max_slip, max_angle_deg, pitch_transfer),
                         _speed(speed),
                         _grid("beta_deg", beta_deg), _grid("steer_deg", steer_deg), bool(trim), int(jobs))
    result = _result("ymd", out)
    result.metrics = Result("ymd metrics", out["metrics"]) if out["metrics"] is not None else None
    return result


def gg(vehicle=None, *, speed, directions=72, jobs=0,
       tyre="magic-formula", differential=None, no_mz2_load_coupling=False, stability="motion",
       kinematics=None, max_slip=None, max_angle_deg=None, pitch_transfer="paper"):
    """The g-g envelope under traction and braking (the g-g-V diagram): ``cornering gg``.

    ``speed`` [m/s]: one envelope per speed, a number, a list or a str "A:B:N" / "10,20" as the CLI's
    option takes it. ``directions``: rays per envelope, equally spaced from theta = 0 (traction; pi
    is braking). ``jobs``: threads for the speeds (0: all cores). The quasi-steady model (the CLI
    sets it for gg); ``pitch_transfer``: "paper" (m ax h / l) or "full". The vehicle needs [brakes]
    (front_share): OptionsError with the library's message otherwise. Returns the CSV's rows, one per
    direction: speed [m/s], theta [rad], ay, ax, r [m/s^2] (masked where the ray found no limit), end
    (fold, physical-limit, outside-range, not-converged), the quasi-steady state there, message.
    ``result.metrics``: one row per speed (speed, area [m^2/s^4], ax_traction, ax_braking, ay_max,
    ax_at_ay_max [m/s^2]); ``result.complete``: False when a ray was cut short by the numerics (what
    the CLI exits 4 for), not an exception.
    """
    out = _cornering.gg(_vehicle(vehicle), _model(tyre, differential, no_mz2_load_coupling, stability,
                                                  kinematics, max_slip, max_angle_deg, pitch_transfer),
                        _grid("speed", speed), _whole("directions", directions), int(jobs))
    result = _result("gg", out)
    result.metrics = Result("gg metrics", out["metrics"])
    result.complete = out["complete"]
    return result
