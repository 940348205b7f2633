#!/usr/bin/env python3
"""How long the replay viewer takes to load a trace in headless Chromium (issue 36's
benchmark: a one-hour iAnt trace in <= 3 s). Makes the trace and the page unless given,
then loads the page REPEATS times in one browser and prints each load (from navigation to
the viewer's ready flag) and the median.

  /usr/bin/python3 bench/viewer_load.py [FORMICA_BINARY] [--trace FOLDER] [--repeats N]
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.normpath(os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(SRC, "tests", "scripts"))
import viewer_test  # noqa: E402  (its browser set-up)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("formica", nargs="?", default=os.path.join(SRC, "build", "bin", "formica"))
    ap.add_argument("--trace", help="a trace folder (default: one hour of worlds/iant.yaml, example.yaml, seed 1)")
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="formica-viewer-bench-")
    folder = a.trace
    if folder is None:
        t0 = time.time()
        subprocess.run([a.formica, "evaluate", "--world", SRC + "/worlds/iant.yaml", "--params",
                        SRC + "/worlds/params/example.yaml", "--replicates", "1", "--threads", "1", "--trace",
                        os.path.join(tmp, "trace")], check=True, capture_output=True)
        folder = os.path.join(tmp, "trace", "replicate-0")
        print(f"trace: one hour of worlds/iant.yaml (example.yaml, seed 1) in {time.time() - t0:.1f} s wall")
    html = os.path.join(tmp, "view.html")
    t0 = time.time()
    subprocess.run([a.formica, "view", folder, "--out", html], check=True, capture_output=True)
    print(f"formica view: {time.time() - t0:.2f} s wall; page {os.path.getsize(html) / 1e6:.1f} MB")
    d = viewer_test.browser()
    loads = []
    try:
        for _ in range(a.repeats):
            d.get("about:blank")
            t0 = time.time()
            viewer_test.open_page(d, html)
            loads.append(time.time() - t0)
    finally:
        d.quit()
    print("loads (s): " + ", ".join(f"{x:.2f}" for x in loads))
    print(f"median load: {statistics.median(loads):.2f} s")


if __name__ == "__main__":
    main()
