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
