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
    for name in ("solve", "sweep", "metrics", "map", "simulate", "tyre"):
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
