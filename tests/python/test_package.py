"""The package as a user sees it: the stub names every public function, the docstrings say
units, a bundled vehicle by each name, the results' shape."""
import ast
import inspect
import os

import numpy as np

import cornering

STUB = os.path.join(os.path.dirname(cornering.__file__), "__init__.pyi")


def test_stub_parses_and_names_every_public_name():
    tree = ast.parse(open(STUB).read())
    stubbed = {node.name for node in tree.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    public = set(cornering.__all__)
    assert public <= set(dir(cornering))
    assert stubbed == public
    # the stub's keywords are the functions' keywords
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            args = [a.arg for a in node.args.args + node.args.kwonlyargs]
            assert args == list(inspect.signature(getattr(cornering, node.name)).parameters), node.name
    methods = {n.name for c in tree.body if isinstance(c, ast.ClassDef) and c.name == "Vehicle"
               for n in c.body if isinstance(n, ast.FunctionDef)}
    assert methods == {m for m in dir(cornering.Vehicle) if not m.startswith("_")}


def test_docstrings_state_units():
    for name in ("solve", "sweep", "metrics", "map", "simulate", "tyre", "ymd", "gg"):
        doc = getattr(cornering, name).__doc__
        assert "m/s" in doc or "[N]" in doc, name
        assert f"cornering {name}" in doc, name


def test_builtin_vehicles():
    names = cornering.Vehicle.builtin_names()
    assert "compact_rwd" in names and "sports_rwd_mf61" in names
    for n in names:
        assert cornering.Vehicle.builtin(n).name


def test_result_columns_and_types(car):
    r = cornering.sweep(car, speed=[20])
    assert r["curve"].dtype == np.int64
    assert r["stable"].dtype == bool
    assert r["point"].dtype.kind == "U" and r["vehicle"][0] == car.name
    assert r.units["delta_minus_l_rho"] == "rad" and r.units["understeer_gradient"] == "rad s^2/m"
    fold = r.where(r["point"] == "fold")
    assert fold.rows == 1 and 8 < fold["ay"][0] < 9.5
    assert "sweep" in repr(r)


def test_new_keywords_are_in_the_signatures():
    for name in ("solve", "sweep", "metrics", "map", "simulate", "ymd", "gg"):
        parameters = inspect.signature(getattr(cornering, name)).parameters
        assert parameters["pitch_transfer"].default == "paper", name
    for name in ("solve", "sweep", "metrics"):
        assert inspect.signature(getattr(cornering, name)).parameters["ax"].default is None, name
    assert inspect.signature(cornering.gg).parameters["directions"].default == 72
    assert inspect.signature(cornering.ymd).parameters["trim"].default is True


def test_diagram_results(car):
    y = cornering.ymd(car, speed=20, beta_deg=[-2, 0, 2], steer_deg="1:3:2")
    assert y["kind"].dtype.kind == "U" and set(y["kind"]) == {"node", "trim"}
    # i is empty for a trim point in the CSV: masked there (a float column, as the CSV's type says)
    assert y.types["i"] == "optional-number" and np.ma.getmaskarray(y["i"])[y["kind"] == "trim"].all()
    assert y.metrics.rows == 1 and y.metrics["solved"].dtype == np.int64 and "ymd" in repr(y.metrics)
    g = cornering.gg(car, speed=20, directions=4)
    assert list(g["theta"]) == [0.0, np.pi / 2, np.pi, 3 * np.pi / 2]
    assert g.metrics.rows == 1 and g.complete is True
