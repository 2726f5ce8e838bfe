#!/usr/bin/env python3
"""A load-case list on dask.distributed: every case of a scenario's [sweep] run on a worker
with the Python package, the peaks gathered into one envelope table.

    python3 examples/dask/run_cases.py scenarios/section_gust_length_sweep.toml \
        --workers 2 --out logs/dask_envelope
    python3 examples/dask/run_cases.py SCENARIO --scheduler tcp://HOST:8786 --out DIR

The cases are the scenario's [sweep] values (parameter, values), or the Cartesian product of
its [sweep.grid] in the order written (the last parameter fastest), each made by
`doublet.load(SCENARIO).with_values({parameter: value, ..})` on the worker that runs it (a
`doublet.Case` stays on its worker: only the file name and the values travel).
Without --scheduler a LocalCluster of --workers processes runs them here; with it the same
script runs on a real cluster (every worker needs the package and the scenario file at the
same path, e.g. a shared filesystem).

Writes DIR/envelope.csv in the format of `doublet run`'s sweep_summary.csv (index, case,
the parameter values, the peak |value| of every output, and the outputs each row is the critical
case of), so the two are equal byte for byte: the cases are the same validated scenarios run
by the same library. Needs numpy, dask[distributed] and the package (pip install ./python).
"""

import argparse
import itertools
import os
import sys
from pathlib import Path

import numpy as np

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    import tomli as tomllib

# The output whose largest peak names the overall critical case (src/output/sweep.rs).
CRITICAL_OUTPUTS = ["root_bending_moment", "lift"]


def rust_display(x):
    """A float as Rust's `{}` prints it (shortest round trip, no exponent): 9.0 -> 9."""
    return np.format_float_positional(x, unique=True, trim="-")


def rust_scientific(x):
    """A float as Rust's `{:e}` prints it: 257.48 -> 2.5748e2, 0.0 -> 0e0."""
    mantissa, exponent = np.format_float_scientific(x, unique=True, trim="-").split("e")
    return f"{mantissa}e{int(exponent)}"


def case_name(parameter, value):
    """The case folder name of `doublet run` (src/input/sweep.rs, case_name)."""
    name = f"{parameter}={rust_display(value)}"
    return "".join(c if c.isascii() and (c.isalnum() or c in ".-_=") else "_" for c in name)


def run_case(scenario, values):
    """One case on a worker, `values` {parameter: value}: (output names in model order, peak
    |value| of each)."""
    import doublet

    result = doublet.load(scenario).with_values(values).run()
    names = list(result["outputs"])
    return names, [float(np.max(np.abs(result["outputs"][n]), initial=0.0)) for n in names]


def envelope_csv(parameters, cases, results):
    """sweep_summary.csv's content from the cases' peaks (src/output/sweep.rs, summary_csv);
    `cases`: one tuple of values per case, in `parameters` order."""
    outputs = []
    for names, _ in results:
        outputs += [n for n in names if n not in outputs]
    peaks = [dict(zip(names, p)) for names, p in results]

    def critical(output):
        best = None
        for i, row in enumerate(peaks):
            if output in row and (best is None or row[output] > peaks[best][output]):
                best = i
        return best

    overall = next((o for o in CRITICAL_OUTPUTS if o in outputs), outputs[0] if outputs else None)
    critical_of = {o: critical(o) for o in outputs}
    lines = [",".join(["index", "case", *parameters, *outputs, "critical_for"])]
    for i, (values, row) in enumerate(zip(cases, peaks)):
        name = "__".join(case_name(p, v) for p, v in zip(parameters, values))
        cells = [str(i), name, *(rust_display(v) for v in values)]
        cells += [rust_scientific(row[o]) if o in row else "" for o in outputs]
        tags = (["overall"] if overall is not None and critical_of[overall] == i else [])
        tags += [o for o in outputs if critical_of[o] == i]
        cells.append(";".join(tags))
        lines.append(",".join(cells))
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenario", help="a scenario file with a [sweep] table")
    ap.add_argument("--out", required=True, help="output folder (created)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster processes (default 2)")
    ap.add_argument("--scheduler", help="address of a running dask scheduler (else a LocalCluster)")
    args = ap.parse_args()
    scenario = os.path.abspath(args.scenario)
    with open(scenario, "rb") as f:
        sweep = tomllib.load(f).get("sweep")
    if not sweep:
        sys.exit(f"run_cases: {scenario} has no [sweep] table (parameter, values, or grid)")
    if "grid" in sweep:
        parameters = list(sweep["grid"])
        axes = [[float(v) for v in sweep["grid"][p]] for p in parameters]
    else:
        parameters, axes = [sweep["parameter"]], [[float(v) for v in sweep["values"]]]
    cases = list(itertools.product(*axes))

    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        client = Client(args.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        futures = client.map(run_case, [scenario] * len(cases),
                             [dict(zip(parameters, c)) for c in cases], pure=False)
        results = client.gather(futures)
        workers = {w for f in futures for w in client.who_has(f).get(f.key, ())}
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    table = envelope_csv(parameters, cases, results)
    tmp = out / "envelope.csv.tmp"
    tmp.write_text(table)
    tmp.replace(out / "envelope.csv")
    print(f"run_cases: {len(cases)} cases of {','.join(parameters)} on {len(workers)} worker(s); "
          f"wrote {out / 'envelope.csv'}")


if __name__ == "__main__":
    main()
