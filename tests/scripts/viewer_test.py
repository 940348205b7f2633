#!/usr/bin/env python3
"""The replay viewer (`formica view`, docs/traces.md) in a real browser: headless Chromium
(Debian's chromium and chromium-driver) driven by Selenium (python3-selenium). The page loads a
grid trace and an iAnt trace with no console error; after scrubbing to a time, the robots drawn
are where the trace puts them (read back from the page, and seen in a screenshot at their
projected pixels); tags vanish as the trace says they were collected; a robot's panel shows its
mode. And `formica view` refuses bad traces with exit code 2, writing nothing.

Usage: viewer_test.py FORMICA_BINARY"""
import csv
import gzip
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.normpath(os.path.join(HERE, "..", ".."))
FORMICA = None

CHROME_ARGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
               "--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--window-size=1300,1000",
               "--force-device-scale-factor=1"]


def run(*args):
    return subprocess.run([FORMICA, *args], capture_output=True, text=True)


def robots_at(folder, sample):
    """The rows of robots.csv.gz at sample index `sample`, one per robot."""
    with gzip.open(os.path.join(folder, "robots.csv.gz"), "rt") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(folder, "trace.json")) as f:
        meta = json.load(f)
    n = meta["world"]["robots"]
    return rows[sample * n:(sample + 1) * n], meta


def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    o = Options()
    for a in CHROME_ARGS:
        o.add_argument(a)
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def open_page(driver, html):
    import time
    driver.get("file://" + html)
    t0 = time.time()
    while not driver.execute_script("return !!(window.formicaViewer && window.formicaViewer.ready)"):
        if time.time() - t0 > 60:
            raise AssertionError("the page did not get ready in 60 s: " + repr(driver.get_log("browser")))
        time.sleep(0.05)


class Viewer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="formica-viewer-")
        cls.traces = {}
        worlds = {
            "grid": ["--world", SRC + "/worlds/paper-grid.yaml", "--set", "errors.positional_sigma_cells=2"],
            "iant": ["--world", SRC + "/worlds/iant.yaml", "--set", "evaluation.duration_s=150"],
        }
        for name, args in worlds.items():
            out = os.path.join(cls.tmp, name)
            r = run("evaluate", *args, "--params", SRC + "/worlds/params/paper-evolved.yaml", "--replicates", "1",
                    "--seed", "3", "--trace", out)
            assert r.returncode == 0, r.stderr
            folder = os.path.join(out, "replicate-0")
            html = os.path.join(cls.tmp, name + ".html")
            r = run("view", folder, "--out", html)
            assert r.returncode == 0, r.stderr
            cls.traces[name] = (folder, html)
        cls.driver = browser()

    @classmethod
    def tearDownClass(cls):
        cls.driver.quit()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def check_world(self, name):
        from PIL import Image
        folder, html = self.traces[name]
        d = self.driver
        open_page(d, html)
        severe = [e for e in d.get_log("browser") if e["level"] == "SEVERE"]
        self.assertEqual(severe, [], "console errors")
        v = d.execute_script("return {n: formicaViewer.robots, s: formicaViewer.samples, dt: formicaViewer.samplePeriod,"
                             " duration: formicaViewer.duration, tags: formicaViewer.tags}")
        with open(os.path.join(folder, "tags.csv")) as f:
            tags = list(csv.DictReader(f))
        self.assertEqual(v["tags"], len(tags))
        canvas = d.find_element("id", "view")
        for fraction in (0.0, 0.37, 0.81, 1.0):
            t = fraction * v["duration"]
            k = d.execute_script("return formicaViewer.seek(arguments[0])", t)
            self.assertEqual(k, round(t / v["dt"]))
            rows, meta = robots_at(folder, k)
            drawn = d.execute_script("return formicaViewer.drawn()")
            self.assertEqual(len(drawn), v["n"])
            # Drawn where the trace puts them (float32 of 4-decimal metres: within 1e-5 m).
            for i, (row, p) in enumerate(zip(rows, drawn)):
                self.assertEqual(int(row["robot"]), i)
                for key in ("x", "y", "yaw", "x_est", "y_est", "yaw_est"):
                    self.assertAlmostEqual(p[key], float(row[key]), delta=1e-5, msg=f"{name} t={t} robot {i} {key}")
                self.assertEqual(p["carrying"], row["carrying"] == "1")
            # Tags drawn: those not collected by then.
            now = k * v["dt"]
            left = sum(1 for g in tags if g["collected_s"] == "" or float(g["collected_s"]) > now + 1e-9)
            self.assertEqual(d.execute_script("return formicaViewer.tagsShown()"), left)
            # The screenshot: not blank, and each robot that stands clear of the others is
            # drawn in its colour at its projected position.
            img = Image.open(io.BytesIO(canvas.screenshot_as_png)).convert("RGB")
            self.assertGreater(len(set(img.getdata())), 8, "a blank screenshot")
            px = [d.execute_script("return formicaViewer.project(arguments[0], arguments[1])", p["x"], p["y"]) for p in drawn]
            clear = 0
            for i, p in enumerate(px):
                others = [q for j, q in enumerate(px) if j != i]
                if any(((q["x"] - p["x"]) ** 2 + (q["y"] - p["y"]) ** 2) ** 0.5 < 30 for q in others):
                    continue  # another robot's disc may cover it
                clear += 1
                want = d.execute_script("return formicaViewer.colour(arguments[0])", i)
                got = img.getpixel((int(p["x"]), int(p["y"])))
                self.assertTrue(all(abs(a - b) <= 24 for a, b in zip(got, want)),
                                f"{name} t={t}: robot {i} at pixel {p} is {got}, its colour {want}")
            if fraction > 0:
                self.assertGreater(clear, 0)
            else:
                # Everyone starts at the nest: the pixel there is one of the robots'.
                colours = [d.execute_script("return formicaViewer.colour(arguments[0])", i) for i in range(v["n"])]
                got = img.getpixel((int(px[0]["x"]), int(px[0]["y"])))
                self.assertTrue(any(all(abs(a - b) <= 24 for a, b in zip(got, c)) for c in colours), got)
        # A robot's panel: its mode and whether it carries, as the trace says.
        d.execute_script("formicaViewer.seek(arguments[0]); formicaViewer.select(1)", 0.5 * v["duration"])
        k = round(0.5 * v["duration"] / v["dt"])
        rows, _ = robots_at(folder, k)
        panel = d.execute_script("return formicaViewer.panel()")
        self.assertIn("robot     1", panel)
        self.assertIn("mode      " + rows[1]["mode"], panel)

    def test_a_grid_trace_plays_where_the_trace_says(self):
        self.check_world("grid")

    def test_an_iant_trace_plays_where_the_trace_says(self):
        self.check_world("iant")

    def test_playing_moves_the_clock(self):
        import time
        _, html = self.traces["grid"]
        open_page(self.driver, html)
        self.driver.execute_script("formicaViewer.play()")
        time.sleep(0.5)
        self.driver.execute_script("formicaViewer.pause()")
        self.assertGreater(self.driver.execute_script("return formicaViewer.time()"), 0)


class BadTraces(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="formica-viewer-bad-")
        out = os.path.join(self.tmp, "t")
        r = run("evaluate", "--world", SRC + "/worlds/paper-grid.yaml", "--params",
                SRC + "/worlds/params/paper-evolved.yaml", "--replicates", "1", "--trace", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.good = os.path.join(out, "replicate-0")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def refused(self, folder, message, out=None):
        out = out or os.path.join(self.tmp, "page.html")
        r = run("view", folder, "--out", out)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn(message, r.stderr)
        self.assertFalse(os.path.exists(out))

    def copy(self):
        bad = os.path.join(self.tmp, "bad")
        shutil.copytree(self.good, bad)
        return bad

    def test_a_missing_folder(self):
        self.refused(os.path.join(self.tmp, "nowhere"), "no such folder")

    def test_a_folder_without_its_header(self):
        bad = self.copy()
        os.remove(os.path.join(bad, "trace.json"))
        self.refused(bad, "no trace.json")

    def test_a_truncated_table(self):
        bad = self.copy()
        p = os.path.join(bad, "robots.csv.gz")
        with open(p, "rb") as f:
            data = f.read()
        with open(p, "wb") as f:
            f.write(data[:len(data) // 2])
        self.refused(bad, "robots.csv.gz")

    def test_a_table_with_rows_missing(self):
        bad = self.copy()
        p = os.path.join(bad, "robots.csv.gz")
        with gzip.open(p, "rt") as f:
            lines = f.read().splitlines(True)
        with gzip.open(p, "wt") as f:
            f.writelines(lines[:-7])
        self.refused(bad, "rows where trace.json says")

    def test_a_foreign_header(self):
        bad = self.copy()
        with open(os.path.join(bad, "trace.json"), "w") as f:
            json.dump({"format": "something-else"}, f)
        self.refused(bad, "not a formica trace")

    def test_an_unwritable_out(self):
        self.refused(self.good, "page.html", out=os.path.join(self.tmp, "no-such-folder", "page.html"))


if __name__ == "__main__":
    FORMICA = sys.argv.pop(1)
    unittest.main()
