"""A calibration trial's lab tests one after the other and side by side on threads (the default of
smsdem.calibrate.lab_values and calibrate since each small specimen steps on a worker of its own):
BLACK on the paper's specimens, one packing (seed 0), four Brazilian disks, biaxial tests at 2 and
10 MPa, as `smsdem calibrate` measures a trial with a cohesion target. Packing included.

    python benchmarks/lab_threads.py [--out benchmarks/lab-threads.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
import warnings

import smsdem as sd
from smsdem.calibrate import lab_values
from smsdem.sweeps import InProcess

CASE = dict(seeds=(0,), confining=(2e6, 10e6))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    warnings.simplefilter("ignore")  # the software GPU adapter's notice
    rows = {}
    for name, executor in (("one after the other", InProcess()), ("threads (default)", None)):
        t0 = time.perf_counter()
        got = lab_values(sd.BLACK, executor=executor, **CASE)
        rows[name] = {"seconds": time.perf_counter() - t0, "values": got}
        print(f"{name}: {rows[name]['seconds']:.1f} s", flush=True)
    same = rows["one after the other"]["values"] == rows["threads (default)"]["values"]
    print(f"the same values both ways: {same}")
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"machine": f"{platform.node()}, {os.cpu_count()} cores", "command": "python benchmarks/lab_threads.py",
                       "same_values": same, "runs": rows}, f, indent=2)


if __name__ == "__main__":
    main()
