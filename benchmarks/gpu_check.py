"""The one check for an accelerator lent for a few minutes (issue: the GPU path): install the abi3
wheel built here, run the GPU parity and physics tests with SMSDEM_REQUIRE_GPU=1, and time the fluid
pass CPU vs GPU at 24,300, 250,000 and 1,000,000 particles (benchmarks/gpu.py); everything lands
in one JSON file. It builds nothing.

Here, once (the device has no Rust and no Vulkan loader, and reaches nothing):

    maturin build --release -o .whl            # the abi3 wheel; .whl/ and .gl/ are in .gitignore
    (see the device README for fetching the loader's .deb files into .gl/)

There, one command (carry .whl and .gl):

    for f in .gl/*.deb; do dpkg -x $f /; done; ldconfig;
    export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json;
    PYTHONUNBUFFERED=1 python3 benchmarks/gpu_check.py --wheel .whl/smsdem-*.whl --out $OUT/gpu_check.json

    python benchmarks/gpu_check.py --wheel WHEEL [--out gpu_check.json] [--threads 2 16]
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PARITY_TESTS = ["tests/test_gpu.py", "tests/test_fluid.py"]


def run(cmd, env, timeout):
    begun = time.perf_counter()
    p = subprocess.run(cmd, env=env, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
    return {"command": " ".join(cmd), "returncode": p.returncode, "seconds": time.perf_counter() - begun,
            "output_tail": (p.stdout + p.stderr)[-4000:]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wheel", required=True, help="the abi3 wheel built here (a glob is expanded)")
    ap.add_argument("--out", default="gpu_check.json")
    ap.add_argument("--threads", type=int, nargs="+", default=[2, os.cpu_count() or 2])
    args = ap.parse_args()
    wheel = sorted(glob.glob(args.wheel))[-1]
    site = tempfile.mkdtemp(prefix="smsdem-site-")
    env = {**os.environ, "PYTHONPATH": site, "SMSDEM_REQUIRE_GPU": "1"}
    report = {"wheel": os.path.basename(wheel), "steps": {}}
    report["steps"]["install"] = run([sys.executable, "-m", "pip", "install", "-q", "--no-index", "--no-deps",
                                      "--target", site, wheel], env, 300)
    report["steps"]["adapter"] = run([sys.executable, "-c", "import smsdem; print(smsdem.backend.adapter())"], env, 60)
    report["steps"]["parity_tests"] = run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *PARITY_TESTS],
                                          env, 300)
    timings = os.path.join(site, "gpu.json")
    report["steps"]["timings"] = run([sys.executable, os.path.join(HERE, "gpu.py"), "--threads", *map(str, args.threads),
                                      "--out", timings], env, 420)
    if os.path.exists(timings):
        with open(timings) as f:
            report["timings"] = json.load(f)
    with open(args.out, "w") as f:
        json.dump(report, f, indent=2)
    for name, step in report["steps"].items():
        print(f"{name}: rc {step['returncode']} in {step['seconds']:.0f} s")
        print(step["output_tail"][-1500:])
    return max(s["returncode"] for s in report["steps"].values())


if __name__ == "__main__":
    sys.exit(main())
