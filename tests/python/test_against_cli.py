"""Every function against the CLI's CSV on the bundled cars, to the last bit: the same library
computes both, so any difference is a difference of what was asked (a default, a unit, a key)."""
import numpy as np
import pytest

import cornering
from conftest import DATA, assert_same_as_csv, numbers, run_cli


def test_solve_open_differential(car):
    r = cornering.solve(car, speed=20, ay=[2, 4, 6], differential="open")
    assert r.rows == 3 and r.units["delta"] == "rad" and r.units["ay"] == "m/s^2"
    assert_same_as_csv(r, run_cli("solve", "--speed", "20", "--ay", "2,4,6", "--differential", "open"))


def test_solve_constant_steer_in_degrees(car):
    r = cornering.solve(car, steer_deg=3, ay=[1, 3.5])
    assert_same_as_csv(r, run_cli("solve", "--steer-deg", "3", "--ay", "1,3.5"))


def test_solve_study_with_jobs(car):
    vary = "rear_axle.roll_stiffness=20000:40000:3"
    r = cornering.solve(car, radius=40, ay=[3, 5], vary=[vary], jobs=2)
    assert list(r)[-1] == "rear_axle.roll_stiffness" and r.rows == 6
    assert_same_as_csv(r, run_cli("solve", "--radius", "40", "--ay", "3,5", "--vary", vary, "--jobs", "2"))


@pytest.mark.parametrize("differential", ["locked", "open"])
def test_sweep_bundled_car(car, differential):
    r = cornering.sweep(car, speed=[10, 20, 30], differential=differential)
    assert_same_as_csv(r, run_cli("sweep", "--speed", "10,20,30", "--differential", differential))
    # the curves table: one row per curve, as sweep --format json's curve objects
    assert list(r.curves["curve"]) == [0, 1, 2]
    assert set(np.unique(r["curve"])) == {0, 1, 2}
    assert (r["point"] == "fold").sum() >= 3
    assert r.curves["complete"].all()


def test_sweep_property_file_tyres_constant_radius(sports, sports_file):
    r = cornering.sweep(sports, radius=[40, -60])
    assert_same_as_csv(r, run_cli("sweep", "--vehicle", sports_file, "--radius", "40,-60"))


def test_sweep_steer_degrees_linear_tyres_ay_max(car):
    r = cornering.sweep(car, steer_deg=[2, 4.5], tyre="linear", ay_max=6, no_mz2_load_coupling=True)
    assert_same_as_csv(r, run_cli("sweep", "--steer-deg", "2,4.5", "--tyre", "linear", "--ay-max", "6",
                                  "--no-mz2-load-coupling"))


def test_sweep_study_matches_the_cli_with_any_jobs(car):
    vary = "rear_axle.roll_stiffness=20000:40000:4"
    r = cornering.sweep(car, speed=[15, 25], vary=vary, jobs=2)
    assert_same_as_csv(r, run_cli("sweep", "--speed", "15,25", "--vary", vary, "--jobs", "1"))
    assert r.curves.rows == 8
    assert list(r.curves["rear_axle.roll_stiffness"]) == [20000.0] * 2 + [80000 / 3] * 2 + \
        [100000 / 3] * 2 + [40000.0] * 2


def test_sweep_limited_slip_and_vehicle_with(car):
    stiff = car.with_(**{"rear_axle.roll_stiffness": 30000, "body.mass": 1250.5})
    r = cornering.sweep(stiff, speed=[20], differential="limited-slip", kinematics="exact", stability="spin-held")
    assert_same_as_csv(r, run_cli("sweep", "--speed", "20", "--differential", "limited-slip", "--kinematics",
                                  "exact", "--stability", "spin-held", "--set", "rear_axle.roll_stiffness=30000",
                                  "--set", "body.mass=1250.5"))


def test_metrics_with_at_ay(car):
    r = cornering.metrics(car, speed=[10, 20, 30], at_ay=[4, 2.5])
    assert "delta_at_4" in r and "delta_at_2.5" in r
    assert_same_as_csv(r, run_cli("metrics", "--speed", "10,20,30", "--at-ay", "4,2.5"))


def test_metrics_study(sports, sports_file):
    vary = "body.front_weight_fraction=0.45:0.55:3"
    r = cornering.metrics(sports, radius=[50], vary=vary, differential="open", jobs=2)
    assert_same_as_csv(r, run_cli("metrics", "--vehicle", sports_file, "--radius", "50", "--vary", vary,
                                  "--differential", "open"))


def test_map_steer_speed(car):
    steer = np.linspace(0.5, 6, 5)
    speed = [10, 20, 30]
    r = cornering.map(car, steer_deg=steer, speed=speed)
    assert r.plane == "steer-speed"
    assert {"node", "fold", "stability"} <= set(r["kind"])
    assert_same_as_csv(r, run_cli("map", "--steer-deg", numbers(steer), "--speed", numbers(speed)))
    # a node without a steady state: its state's columns are masked, never NaN
    unsolved = r["status"] != "solved"
    assert unsolved.any() and np.ma.getmaskarray(r["delta"])[unsolved].all()


def test_map_under_braking(car):
    steer = [0.5, 2, 4]
    speed = [12, 24]
    r = cornering.map(car, steer_deg=steer, speed=speed, ax=-2)
    assert set(r["ax"][r["kind"] == "node"]) == {-2.0}
    assert "stability" not in set(r["kind"])  # quasi-steady states: no stability curve
    assert_same_as_csv(r, run_cli("map", "--steer-deg", numbers(steer), "--speed", numbers(speed), "--ax", "-2"))


def test_map_handling_surface_no_curves(car):
    ay = [1, 3, 5, 7, 9.5]
    speed = [15, 25]
    r = cornering.map(car, ay=ay, speed=speed, no_curves=True, differential="open", jobs=2)
    assert set(r["kind"]) == {"node"}
    assert_same_as_csv(r, run_cli("map", "--ay", numbers(ay), "--speed", numbers(speed), "--no-curves",
                                  "--differential", "open", "--jobs", "2"))


def test_simulate_ramp(car):
    r = cornering.simulate(car, radius=35, ramp_ay=1.0, max_time=6)
    assert r.rows > 100 and r.stop and r.units["t"] == "s"
    assert_same_as_csv(r, run_cli("simulate", "--radius", "35", "--ramp-ay", "1", "--max-time", "6"))


def test_simulate_step_steer(car):
    r = cornering.simulate(car, speed=20, step_steer_deg=1.5, max_time=3)
    assert r.response["measured"] and r.response["response_time"] > 0
    assert_same_as_csv(r, run_cli("simulate", "--speed", "20", "--step-steer-deg", "1.5", "--max-time", "3"))


def test_tyre_property_file():
    tir = f"{DATA}/tyres/pacejka_book_mf61.tir"
    alpha = [-4, 0, 2.5, 8]
    r = cornering.tyre(tir, fz=[2000, 4000], alpha_deg=alpha, kappa=[0, 0.05])
    assert r.rows == 16 and r.units["Fy"] == "N"
    assert_same_as_csv(r, run_cli("tyre", "--tir", tir, "--fz", "2000,4000", "--alpha-deg", numbers(alpha),
                                  "--kappa", "0,0.05"))


def test_tyre_of_a_vehicle_axle(car):
    r = cornering.tyre(vehicle=car, axle="rear", alpha_deg=[1, 2, 3])
    assert_same_as_csv(r, run_cli("tyre", "--axle", "rear", "--alpha-deg", "1,2,3"))


# ---- the later commands: ymd, gg; ax= and pitch_transfer= ----------------------------------


def test_ymd_grid_strings_and_metrics(car, tmp_path):
    metrics = tmp_path / "ymd_metrics.csv"
    r = cornering.ymd(car, speed=20, beta_deg="-6:6:7", steer_deg=[0.5, 2, 4, 6])
    assert r.units["Cn"] == "-" and r.units["N"] == "N m" and r.units["beta"] == "rad"
    assert_same_as_csv(r, run_cli("ymd", "--speed", "20", "--beta-deg", "-6:6:7", "--steer-deg", "0.5,2,4,6",
                                  "--metrics", str(metrics), "--quiet"))
    assert_same_as_csv(r.metrics, metrics.read_text())
    # per constant-steer line its nodes, then its trim points (the CLI's order)
    lines = [(int(j), str(k)) for j, k in zip(r["j"], r["kind"])]
    for j in range(4):
        kinds = [k for jj, k in lines if jj == j]
        assert kinds[:7] == ["node"] * 7 and set(kinds[7:]) <= {"trim"}
    assert (r["kind"] == "trim").sum() >= 3
    assert r.metrics.rows == 1 and r.metrics["solved"][0] + r.metrics["empty"][0] == 28


def test_ymd_without_trim_open_differential_jobs(car, tmp_path):
    metrics = tmp_path / "ymd_metrics.csv"
    beta = np.linspace(-8, 8, 9)
    r = cornering.ymd(car, speed=25, beta_deg=beta, steer_deg="1:9:5", trim=False, differential="open", jobs=2)
    assert set(r["kind"]) == {"node"}
    assert_same_as_csv(r, run_cli("ymd", "--speed", "25", "--beta-deg", numbers(beta), "--steer-deg", "1:9:5",
                                  "--no-trim", "--differential", "open", "--jobs", "1", "--metrics", str(metrics),
                                  "--quiet"))
    assert_same_as_csv(r.metrics, metrics.read_text())
    # nodes beyond the fold of their line: the state masked, the status and message said
    empty = r["status"] != "solved"
    assert empty.any() and np.ma.getmaskarray(r["ay"])[empty].all() and all(r["message"][empty])


def test_ymd_property_file_tyres(sports, sports_file):
    r = cornering.ymd(sports, speed=30, beta_deg=[-3, -1.5, 0, 1.5], steer_deg="-2:2:3")
    assert_same_as_csv(r, run_cli("ymd", "--vehicle", sports_file, "--speed", "30", "--beta-deg", "-3,-1.5,0,1.5",
                                  "--steer-deg", "-2:2:3", "--quiet"))


def test_gg_speeds_and_metrics(car, tmp_path):
    metrics = tmp_path / "gg_metrics.csv"
    r = cornering.gg(car, speed=[15, 30], directions=12)
    assert r.units["theta"] == "rad" and r.units["r"] == "m/s^2" and r.complete
    assert_same_as_csv(r, run_cli("gg", "--speed", "15,30", "--directions", "12", "--metrics", str(metrics),
                                  "--quiet"))
    assert_same_as_csv(r.metrics, metrics.read_text())
    assert r.rows == 24 and list(r.metrics["speed"]) == [15.0, 30.0]
    assert set(r["end"]) <= {"fold", "physical-limit"}
    # braking at theta = pi: the brake regime, the brake torque; stable is not judged (ax != 0)
    braking = r.where(np.isclose(r["theta"], np.pi))
    assert list(braking["regime"]) == ["brake"] * 2 and (braking["Tb"] > 0).all()
    assert np.ma.getmaskarray(r["stable"])[r["ax"] != 0].all()


def test_gg_speed_grid_string_full_pitch_limited_slip(car, tmp_path):
    metrics = tmp_path / "gg_metrics.csv"
    r = cornering.gg(car, speed="10:30:3", directions=8, pitch_transfer="full", differential="limited-slip")
    assert list(r.metrics["speed"]) == [10.0, 20.0, 30.0]
    assert_same_as_csv(r, run_cli("gg", "--speed", "10:30:3", "--directions", "8", "--pitch-transfer", "full",
                                  "--differential", "limited-slip", "--metrics", str(metrics), "--quiet"))
    assert_same_as_csv(r.metrics, metrics.read_text())


@pytest.mark.parametrize("ax", [2.0, -3.5])
def test_solve_with_ax(car, ax):
    r = cornering.solve(car, speed=20, ax=ax, ay=[2, 4])
    assert_same_as_csv(r, run_cli("solve", "--speed", "20", "--ax", repr(ax), "--ay", "2,4"))
    assert list(r["ax"]) == [ax, ax]
    assert list(r["regime"]) == ["drive" if ax > 0 else "brake"] * 2
    # stability is not judged where ax != 0: empty in the CSV, masked here, never NaN or True
    stable = r["stable"]
    assert isinstance(stable, np.ma.MaskedArray) and np.ma.getmaskarray(stable).all()
    assert stable.dtype == bool and not np.ma.getdata(stable).any()


def test_solve_ax_zero_is_the_steady_model(car):
    r = cornering.solve(car, speed=20, ax=0, ay=[3])
    assert_same_as_csv(r, run_cli("solve", "--speed", "20", "--ax", "0", "--ay", "3"))
    assert r["stable"].dtype == bool and not isinstance(r["stable"], np.ma.MaskedArray)


def test_sweep_with_ax_and_full_pitch(car):
    r = cornering.sweep(car, speed=[15, 25], ax=1.5, pitch_transfer="full")
    assert_same_as_csv(r, run_cli("sweep", "--speed", "15,25", "--ax", "1.5", "--pitch-transfer", "full"))
    assert r.curves.rows == 2 and (r["ax"] == 1.5).all()


def test_sweep_full_pitch_without_ax(car):
    r = cornering.sweep(car, radius=[40], pitch_transfer="full", differential="open")
    assert_same_as_csv(r, run_cli("sweep", "--radius", "40", "--pitch-transfer", "full", "--differential", "open"))


def test_metrics_with_braking_ax(car):
    r = cornering.metrics(car, speed=[20, 30], ax=-2, at_ay=[4])
    assert_same_as_csv(r, run_cli("metrics", "--speed", "20,30", "--ax", "-2", "--at-ay", "4"))
