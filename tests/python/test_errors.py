"""The library's errors as Python exceptions with the library's messages; never a crash, never a NaN."""
import os

import numpy as np
import pytest

import cornering
from conftest import DATA


def test_exception_hierarchy():
    for e in (cornering.VehicleError, cornering.OptionsError, cornering.NoSteadyState):
        assert issubclass(e, cornering.Error)
    assert issubclass(cornering.Error, Exception)


def test_bad_vehicle_file(tmp_path):
    path = tmp_path / "car.toml"
    path.write_text("[body]\nmass = 1\n")
    with pytest.raises(cornering.VehicleError, match="car.toml"):
        cornering.Vehicle.load(str(path))
    with pytest.raises(cornering.VehicleError, match="no-such.toml"):
        cornering.Vehicle.load(str(tmp_path / "no-such.toml"))


def test_unknown_builtin_names_the_ones_there_are():
    with pytest.raises(cornering.VehicleError, match="compact_rwd"):
        cornering.Vehicle.builtin("no_such_car")


def test_set_checks_as_the_command_line_does(car):
    v = cornering.Vehicle.builtin("compact_rwd")
    with pytest.raises(cornering.VehicleError, match=r"rear_axle\.roll_stiffness.*> 0, got -3"):
        v.set("rear_axle.roll_stiffness", -3)
    with pytest.raises(cornering.VehicleError, match="rear_axle.no_such_key"):
        v.with_(**{"rear_axle.no_such_key": 1})
    assert v.get("rear_axle.roll_stiffness") == car.get("rear_axle.roll_stiffness")  # unchanged on error
    with pytest.raises(cornering.OptionsError, match="expected a number"):
        v.set("body.mass", [1, 2])


def test_set_and_with_change_the_vehicle(car):
    stiff = car.with_(**{"rear_axle.roll_stiffness": 30000})
    assert stiff.get("rear_axle.roll_stiffness") == 30000 and car.get("rear_axle.roll_stiffness") != 30000
    v = cornering.Vehicle.builtin("compact_rwd")
    v.set("body.mass", 0.1 + 1300)  # a double, passed exactly
    assert v.get("body.mass") == 0.1 + 1300
    v.set("drivetrain.differential", "open")
    assert v.differential == "open"
    assert "rear_axle.roll_stiffness" in cornering.Vehicle.keys()



def test_to_toml_reads_back_to_the_same_car(tmp_path):
    v = cornering.Vehicle.builtin("compact_rwd").with_(**{"body.mass": 1234.5678, "drivetrain.differential": "open"})
    path = tmp_path / "car.toml"
    path.write_text(v.to_toml())
    again = cornering.Vehicle.load(str(path))
    assert again.differential == "open" and again.get("body.mass") == 1234.5678
    for key in cornering.Vehicle.keys():
        if v.has_key(key) and key not in ("name", "differential") and not key.endswith(("combined_slip", "file")):
            try:
                assert again.get(key) == v.get(key), key
            except cornering.VehicleError:  # a key that is not numeric
                pass


@pytest.mark.parametrize("call, match", [
    (lambda car: cornering.sweep(car, speed=[10], tyre="brush"), "tyre=brush: expected one of magic-formula"),
    (lambda car: cornering.sweep(car, speed=[10], differential="custom"), "differential=custom"),
    (lambda car: cornering.sweep(car, speed=[10], stability="maybe"), "stability=maybe"),
    (lambda car: cornering.sweep(car), "exactly one of speed, steer_deg, radius"),
    (lambda car: cornering.sweep(car, speed=[10], radius=[30]), "exactly one"),
    (lambda car: cornering.sweep(car, speed=[-5]), "speed must be > 0"),
    (lambda car: cornering.sweep(car, steer_deg=[40]), "steer angle must be within"),
    (lambda car: cornering.sweep(car, speed=[10], max_slip=-1), "must be finite and > 0"),
    (lambda car: cornering.sweep(car, speed=[10], vary="body.mass=1:2"), "vary"),
    (lambda car: cornering.solve(car, radius=30, ay=[-2]), "sign of the radius"),
    (lambda car: cornering.map(car, speed=[10]), "map takes two inputs"),
    (lambda car: cornering.simulate(car, speed=20), "exactly one of ramp_ay and step_steer_deg"),
    (lambda car: cornering.simulate(car, radius=35, step_steer_deg=2), "needs speed"),
    (lambda car: cornering.metrics(car, speed=[20], at_ay=[4, 4.0]), "given twice"),
    (lambda car: cornering.tyre(), "give tir=FILE"),
    (lambda car: cornering.tyre(fz=[-1], vehicle=car, axle="front"), "fz=-1"),
    (lambda car: cornering.solve(car, steer_deg=2, ax=1, ay=[2]), "ax needs the constant-speed manoeuvre"),
    (lambda car: cornering.sweep(car, radius=[40], ax=0), "ax needs the constant-speed manoeuvre"),
    (lambda car: cornering.metrics(car, speed=[20], ax=200), r"ax=200: expected an acceleration in \[-100, 100\]"),
    (lambda car: cornering.solve(car, speed=20, ax="fast", ay=[2]), "ax: expected a number"),
    (lambda car: cornering.sweep(car, speed=[20], pitch_transfer="half"), "pitch_transfer=half: expected one of"),
    (lambda car: cornering.map(car, ay=[1, 2], radius=[50, 100], ax=1), "ax needs speed lines"),
    (lambda car: cornering.map(car, steer_deg=[1, 2], speed=[10, 20], ax=200), r"ax=200: expected an acceleration"),
    (lambda car: cornering.simulate(car, radius=35, ramp_ay=1, pitch_transfer="full"),
     "simulate runs the equations of motion of the paper's model"),
    (lambda car: cornering.ymd(car, speed=20, beta_deg="1:2", steer_deg=[1]), r"beta_deg 1:2: expected A:B:N"),
    (lambda car: cornering.ymd(car, speed=20, beta_deg="1:2:1", steer_deg=[1]), "one value needs A = B"),
    (lambda car: cornering.ymd(car, speed=20, beta_deg=[0], steer_deg="0:4:2.5"), "N must be a whole number"),
    (lambda car: cornering.ymd(car, speed=20, beta_deg=[0], steer_deg="x"), "steer_deg x: expected a number"),
    (lambda car: cornering.ymd(car, speed=20, beta_deg=[0, 0.0], steer_deg=[1]), "given twice"),
    (lambda car: cornering.ymd(car, speed=20, beta_deg=[], steer_deg=[1]), "no sideslip angles"),
    (lambda car: cornering.ymd(car, speed=[20], beta_deg=[0], steer_deg=[1]), "speed: expected a number"),
    (lambda car: cornering.ymd(car, speed=-1, beta_deg=[0], steer_deg=[1]), "speed must be a number > 0"),
    (lambda car: cornering.gg(car, speed=20, directions=1), r"directions=1: expected a whole number in \[2"),
    (lambda car: cornering.gg(car, speed=20, directions=2.5), "directions: expected a whole number"),
    (lambda car: cornering.gg(car, speed=[0]), r"speed=0: expected a speed in \(0, 150\]"),
    (lambda car: cornering.gg(car, speed=[]), "give speed=U"),
])
def test_bad_options(car, call, match):
    with pytest.raises(cornering.OptionsError, match=match):
        call(car)


def test_limited_slip_needs_its_table(tmp_path, car):
    # A vehicle file without [limited_slip]: the library refuses the model, naming the table.
    text = car.to_toml()
    start = text.index("[limited_slip]")
    end = text.find("\n[", start + 1)
    path = tmp_path / "no_lsd.toml"
    path.write_text(text[:start] + (text[end + 1:] if end >= 0 else ""))
    plain = cornering.Vehicle.load(str(path))
    assert not plain.has_key("limited_slip.preload")
    assert cornering.sweep(plain, speed=[20]).rows > 10
    with pytest.raises(cornering.VehicleError, match="limited_slip"):
        cornering.sweep(plain, speed=[20], differential="limited-slip")


def test_bad_tyre_file(tmp_path):
    tir = tmp_path / "bad.tir"
    tir.write_text("[MODEL]\nFITTYP = 61\n")
    with pytest.raises(cornering.VehicleError, match="bad.tir"):
        cornering.tyre(str(tir))


def test_no_steady_state_beyond_the_limit(car):
    with pytest.raises(cornering.NoSteadyState, match="beyond the limit") as caught:
        cornering.solve(car, speed=20, ay=[2, 12, 4])
    partial = caught.value.result
    assert list(partial["ay"]) == [2.0, 4.0]  # what solved, in request order
    assert list(partial.failures["ay"]) == [12.0]
    assert "8.99" in partial.failures["message"][0]  # the largest ay, as the library says


def test_no_nan_in_any_array(car):
    # eig_max_re, wn, zeta are NaN where undefined (a constant-steer curve's start, real pairs):
    # those fields are empty in the CSV and masked here, with 0 under the mask.
    r = cornering.sweep(car, steer_deg=[3], differential="open")
    m = cornering.map(car, steer_deg=[1, 5, 9], speed=[10, 30])
    for result in (r, m, r.curves):
        for name, values in result.items():
            data = np.ma.getdata(values)
            if data.dtype.kind == "f":
                assert not np.isnan(data).any(), name
    assert np.ma.getmaskarray(r["wn"]).any()  # some are missing, and masked
    assert isinstance(r["understeer_gradient"], np.ma.MaskedArray)
    assert np.ma.getmaskarray(r["understeer_gradient"])[r["point"] == "fold"].all()


def test_to_pandas():
    r = cornering.tyre(vehicle=cornering.Vehicle.builtin(), axle="front", alpha_deg=[1, 2])
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="needs pandas"):
            r.to_pandas()
    else:
        frame = r.to_pandas()
        assert list(frame.columns) == list(r) and len(frame) == 2


def without_table(car, tmp_path, table):
    """`car` from a copy of its vehicle file with the table `table` removed."""
    text = car.to_toml()
    start = text.index(f"[{table}]")
    end = text.find("\n[", start + 1)
    path = tmp_path / f"no_{table}.toml"
    path.write_text(text[:start] + (text[end + 1:] if end >= 0 else ""))
    return cornering.Vehicle.load(str(path))


def test_gg_needs_the_brakes(tmp_path):
    # data/vehicles/compact_rwd.toml without its [brakes]: the library refuses the envelope, saying why
    car = cornering.Vehicle.load(os.path.join(DATA, "vehicles", "compact_rwd.toml"))
    plain = without_table(car, tmp_path, "brakes")
    assert not plain.has_key("brakes.front_share")
    assert cornering.solve(plain, speed=20, ax=2, ay=[2]).rows == 1  # traction needs no brakes
    with pytest.raises(cornering.OptionsError,
                       match=r"the g-g envelope brakes: the vehicle needs \[brakes\] front_share"):
        cornering.gg(plain, speed=[20], directions=8)
    # braking in solve: a request without a steady state, with the library's message
    with pytest.raises(cornering.NoSteadyState, match=r"braking \(ax < 0\) needs the brake balance"):
        cornering.solve(plain, speed=20, ax=-2, ay=[2])
    # with the key set again, as --set brakes.front_share=0.65 sets it
    assert cornering.gg(plain.with_(**{"brakes.front_share": 0.65}), speed=20, directions=4).rows == 4


def test_no_nan_in_the_diagrams(car):
    y = cornering.ymd(car, speed=25, beta_deg="-8:8:9", steer_deg=[1, 9], differential="open")
    g = cornering.gg(car, speed=[20, 40], directions=6)
    for result in (y, y.metrics, g, g.metrics):
        for name, values in result.items():
            data = np.ma.getdata(values)
            if data.dtype.kind == "f":
                assert not np.isnan(data).any(), name
    # a node without a balance (past the fold of its line): its state masked
    assert (y["status"] != "solved").any() and isinstance(y["ay"], np.ma.MaskedArray)
    assert np.ma.getmaskarray(y["ay"])[y["status"] != "solved"].all()
    # optional numbers are masked arrays whatever the data
    assert isinstance(g["r"], np.ma.MaskedArray)
    assert isinstance(y.metrics["trim_ay_max"], np.ma.MaskedArray)
