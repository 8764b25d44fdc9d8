#!/usr/bin/env python3
"""Compares two output trees of tools/output-identity.sh after a change that
added columns (or JSON members): every file must be byte-identical once the
named columns are dropped from the second tree's CSV rows and JSON objects.

    tools/compare-outputs.py BEFORE AFTER --drop ax,Tb,kappa11,kappa12,Fx11,Fx12,regime

Prints each file that differs (and how), then a summary; exits 1 if any does.
"""
import argparse
import csv
import io
import json
import os
import sys


def drop_csv(text, drop):
    lines = text.split("\n")
    out, keep = [], None
    for line in lines:
        if line.startswith("#") or line == "":
            out.append(line)
            keep = None if line.startswith("#cornering-shard-end") else keep
            continue
        row = next(csv.reader([line]))
        if keep is None:  # a header
            keep = [i for i, name in enumerate(row) if name not in drop]
            if len(keep) == len(row):
                keep = list(range(len(row)))
        buf = io.StringIO()
        csv.writer(buf, lineterminator="").writerow([row[i] for i in keep if i < len(row)])
        out.append(buf.getvalue())
    return "\n".join(out)


def drop_json(value, drop):
    if isinstance(value, dict):
        return {k: drop_json(v, drop) for k, v in value.items() if k not in drop}
    if isinstance(value, list):
        return [drop_json(v, drop) for v in value]
    return value


def normalised(text, drop):
    stripped = text.strip()
    if stripped.startswith("{") or stripped.startswith("["):
        try:
            return json.dumps(drop_json(json.loads(text), drop), sort_keys=False)
        except ValueError:
            pass
    if "," in text.split("\n", 1)[0] or text.startswith("#cornering-shard"):
        return drop_csv(text, drop)
    return text


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("before")
    p.add_argument("after")
    p.add_argument("--drop", default="", help="comma-separated column names the change added")
    a = p.parse_args()
    drop = set(x for x in a.drop.split(",") if x)
    differ, same, total = [], 0, 0
    for root, _, files in os.walk(a.before):
        for f in sorted(files):
            old = os.path.join(root, f)
            new = os.path.join(a.after, os.path.relpath(old, a.before))
            total += 1
            if not os.path.exists(new):
                differ.append((new, "missing"))
                continue
            with open(old, encoding="utf-8", errors="surrogateescape") as fo, \
                 open(new, encoding="utf-8", errors="surrogateescape") as fn:
                to, tn = fo.read(), fn.read()
            if to == tn or to == normalised(tn, drop) or normalised(to, drop) == normalised(tn, drop):
                same += 1
            else:
                differ.append((new, "differs"))
    for path, why in differ:
        print(f"{why}: {path}")
    print(f"{total} outputs: {same} identical once {sorted(drop)} are dropped, {len(differ)} differ")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
