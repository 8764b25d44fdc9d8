"""What the Python tests share: the CLI to compare with, and its CSV read to the last bit.

ctest sets CORNERING_CLI (the cornering executable), CORNERING_DATA_DIR (the bundled data) and
PYTHONPATH (the build tree's package); tests/python/CMakeLists.txt runs pytest with the
interpreter the module is built for.
"""
import csv
import io
import math
import os
import subprocess

import numpy as np
import pytest

import cornering

CLI = os.environ.get("CORNERING_CLI")
DATA = os.environ.get("CORNERING_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "data"))


def run_cli(*args, expect=(0,)):
    """The CLI's standard output for `args` (a list, never a shell line), checking its exit code."""
    if not CLI:
        pytest.skip("CORNERING_CLI is not set (ctest sets it)")
    done = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=600)
    assert done.returncode in expect, f"cornering {' '.join(args)}: exit {done.returncode}: {done.stderr}"
    return done.stdout


def read_csv(text):
    """The CSV as (header, rows of fields)."""
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], rows[1:]


def numbers(values):
    """A list of numbers as a CLI list option takes them: each in its shortest exact form."""
    return ",".join(repr(float(v)) for v in values)


def assert_same_as_csv(result, text):
    """Every column of `result` is the CSV's column of that name, in the same order, value by value
    and bit for bit (the CLI writes the shortest text that reads back to the same double, so
    float() of a field is the double the library computed)."""
    header, rows = read_csv(text)
    assert list(result) == header
    assert result.rows == len(rows), f"{result.rows} rows, the CLI {len(rows)}"
    for k, name in enumerate(header):
        fields = [row[k] for row in rows]
        values = result[name]
        kind = result.types[name]
        mask = np.ma.getmaskarray(values) if isinstance(values, np.ma.MaskedArray) else np.zeros(len(fields), bool)
        data = np.ma.getdata(values)
        if data.dtype.kind == "f":
            assert not np.isnan(data).any(), f"{name}: a NaN in an array"
        assert [f == "" for f in fields] == list(mask) or kind == "text", f"{name}: the empty fields differ"
        for i, field in enumerate(fields):
            if kind == "text":
                assert data[i] == field, f"{name}[{i}]: {data[i]!r} != {field!r}"
            elif field == "":
                assert mask[i]
            elif kind == "flag":
                assert bool(data[i]) == (field == "1"), f"{name}[{i}]"
            elif kind == "integer":
                assert int(data[i]) == int(field), f"{name}[{i}]"
            else:
                x = float(field)
                assert data[i] == x or (math.isnan(x) and math.isnan(data[i])), \
                    f"{name}[{i}]: {data[i]!r} != {field} (the CLI's)"


@pytest.fixture(scope="session")
def car():
    return cornering.Vehicle.builtin("compact_rwd")


@pytest.fixture(scope="session")
def sports():
    return cornering.Vehicle.builtin("sports_rwd_mf61")


@pytest.fixture(scope="session")
def sports_file():
    return os.path.join(DATA, "vehicles", "sports_rwd_mf61.toml")
