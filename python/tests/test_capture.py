"""Captures, trajectories and with_changes against the CLI to the bit; Ctrl-C and the GIL."""

import csv
import json
import os
import re
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import peristome

ROOT = Path(__file__).resolve().parents[2]


def read_capture(folder):
    summary = json.loads((folder / "capture.json").read_text())
    with open(folder / "capture.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return summary, rows


def assert_same_as_cli_files(capture, folder):
    summary, rows = read_capture(folder)
    assert capture.summary == summary
    assert list(capture.summary) == list(summary)
    assert len(capture) == len(rows) == summary["seeds"]
    for column in ("s", "theta", "time"):
        assert np.array_equal(getattr(capture, column), [float(r[column]) for r in rows]), column
    assert list(capture.outcome) == [r["outcome"] for r in rows]
    assert list(capture.reason) == [r["reason"] for r in rows]
    assert list(capture.index) == [int(r["index"]) for r in rows]
    assert list(capture.reflections) == [int(r["reflections"]) for r in rows]
    end = np.array([[float(r["s_end"]), float(r["theta_end"])] for r in rows])
    point = np.array([[float(r[k]) for k in ("x_end", "y_end", "z_end")] for r in rows])
    assert np.array_equal(capture.end, end)
    assert np.array_equal(capture.end_point, point)


@pytest.mark.parametrize("preset,delta", [("example", 0.1), ("ribbed", 0.1), ("torus", 0.2)])
def test_capture_equals_the_cli_files_to_the_bit(cli, tmp_path, preset, delta):
    cli.run("capture", preset, "--delta", delta, "--out", tmp_path, "--quiet")
    capture = peristome.load(preset).capture(delta=delta)
    assert_same_as_cli_files(capture, tmp_path)
    assert set(capture.outcome) <= {"in", "out", "retained", "failed"}
    counts = {o: int((capture.outcome == o).sum()) for o in ("in", "out", "retained", "failed")}
    assert counts["in"] == capture.summary["fell_in"]
    assert counts["out"] == capture.summary["fell_out"]
    assert capture.end.shape == (len(capture), 2)
    assert capture.end_point.shape == (len(capture), 3)


def test_capture_json_keys_are_those_of_capture_json(cli):
    theirs = cli.json("capture", "example", "--delta", "0.2", "--quiet")
    mine = peristome.load("example").capture(delta=0.2).summary
    assert mine == theirs
    for key in ("seeds", "fell_in", "fell_out", "retained", "failed", "percent_in", "model_hash"):
        assert key in mine


def test_capture_from_given_seeds_equals_the_cli_with_a_seeds_file(cli, tmp_path):
    surface = peristome.load("example")
    seeds = surface.seeds(0.1)[::7]
    seeds_file = tmp_path / "seeds.csv"
    seeds_file.write_text("s,theta\n" + "".join(f"{s!r},{t!r}\n" for s, t in seeds.tolist()))
    out = tmp_path / "out"
    cli.run("capture", "example", "--seeds", seeds_file, "--out", out, "--quiet")
    capture = surface.capture(seeds=seeds)
    summary, _ = read_capture(out)
    assert capture.summary["fell_in"] == summary["fell_in"]
    assert capture.summary["seeds"] == len(seeds)
    mine = dict(capture.summary)
    # seeds_hash is the hash of the seeds' text: the file's for the CLI, the package's own CSV
    # rendering of the array for Python; both are there, and everything else is equal.
    import re
    for hashed in (mine.pop("seeds_hash"), summary.pop("seeds_hash")):
        assert re.fullmatch("[0-9a-f]{16}", hashed), hashed
    assert mine == summary  # the seeds file's name is not in the summary
    # a list works as well as an array
    again = dict(peristome.load("example").capture(seeds=seeds.tolist()).summary)
    again.pop("seeds_hash")
    assert again == mine


def test_seeds_off_the_surface_raise():
    surface = peristome.load("example")
    with pytest.raises(peristome.Error, match=r"seeds:2: s = 9 is off the surface"):
        surface.capture(seeds=[[1.0, 0.0], [9.0, 0.0]])
    with pytest.raises(peristome.Error, match="(n, 2)"):
        surface.capture(seeds=[1.0, 2.0, 3.0])


def test_reference_valleys_without_ribs_raise():
    # As the command line refuses `--valleys reference` without [ribs]: nothing to seed in.
    surface = peristome.load("example")
    message = r'valleys="reference" chooses where a ribbed surface is seeded, but presets/example.toml has no \[ribs\]'
    with pytest.raises(peristome.Error, match=message):
        surface.capture(valleys="reference")
    with pytest.raises(peristome.Error, match=message):
        surface.seeds(valleys="reference")
    ribbed = peristome.load("ribbed")
    assert len(ribbed.seeds(delta=0.1, valleys="reference")) > 0


def test_trajectory_equals_trajectory_json_and_csv(cli, tmp_path):
    surface = peristome.load("example")
    mine = surface.trajectory(0.4, 1.0, dt=0.05)
    theirs = cli.json("trajectory", "--s", "0.4", "--theta", "1.0", "--dt", "0.05", "--out", tmp_path)
    for key, value in theirs.items():
        if key != "files":
            assert mine[key] == value, key
    table = np.genfromtxt(tmp_path / "trajectory.csv", delimiter=",", names=True)
    for column in ("t", "s", "theta", "sdot", "thetadot", "x", "y", "z", "energy"):
        assert np.array_equal(mine[column], table[column]), column
    assert mine["outcome"] == "in"
    # default dt is the CLI's 0.01
    assert len(surface.trajectory(0.4, 1.0)["t"]) == cli.json("trajectory", "--s", "0.4", "--theta", "1.0")["samples"]
    with pytest.raises(peristome.Error, match="--theta 5 is outside the surface"):
        surface.trajectory(0.4, 5.0)


def edited(text, section, key, value):
    """The config text with `key = value` in `[section]`, by hand."""
    start = text.index(f"[{section}]")
    pattern = re.compile(rf"^({key}\s*=\s*)(\[[^\]]*\]|[^\s#]+)", re.M)
    new, n = pattern.subn(lambda m: m.group(1) + value, text[start:], count=1)
    assert n == 1, (section, key)
    return text[:start] + new


def test_with_changes_equals_the_cli_on_an_edited_config(cli, tmp_path):
    base = peristome.load("example")
    changed = base.with_changes(flaring=1.5)
    assert changed.file == "presets/example.toml (changed)"
    hand = tmp_path / "hand.toml"
    hand.write_text(edited(base.config_text, "flaring", "scale", "1.5"))
    theirs = cli.json("capture", hand, "--delta", "0.1", "--quiet")
    mine = changed.capture(delta=0.1).summary
    for key in theirs:
        if key not in ("config", "config_hash"):
            assert mine[key] == theirs[key], key
    assert mine["fell_in"] != base.capture(delta=0.1).summary["fell_in"]
    report = cli.json("surface", hand)
    assert changed.measures() == report["measures"]
    # the changed text itself, run by the CLI, gives the same summary but the file's name
    own = tmp_path / "own.toml"
    own.write_text(changed.config_text)
    theirs = cli.json("capture", own, "--delta", "0.1", "--quiet")
    theirs.pop("config")
    mine.pop("config")
    assert mine == theirs


def test_with_changes_of_tilt_ribs_constants_and_parameters(cli, tmp_path):
    base = peristome.load("example")
    tilted = base.with_changes(tilt=0.8)
    assert tilted.measures()["tilt"] == 0.8
    ribbed = base.with_changes(ribs={"height": 0.01, "wavenumber": 20.0, "sharpness": 4})
    hand = tmp_path / "ribbed.toml"
    hand.write_text(base.config_text + "\n[ribs]\nheight = 0.01\nwavenumber = 20.0\nsharpness = 4\n")
    assert ribbed.measures() == cli.json("surface", hand)["measures"]
    assert ribbed.measures()["rib_height"] > 0
    r0 = [0.10, 0.12, 0.13, 0.14, 0.16]
    wider = base.with_changes(parameters={"r0": r0})
    hand = tmp_path / "r0.toml"
    hand.write_text(edited(base.config_text, "parameters", "r0", "[" + ", ".join(map(repr, r0)) + "]"))
    assert wider.measures() == cli.json("surface", hand)["measures"]
    torus = peristome.load("torus")
    name = peristome.models()[[m["name"] for m in peristome.models()].index("torus")]["constants"][0]
    assert torus.with_changes(constants={name: 0.5}).probe(1.0, 0.5) != torus.probe(1.0, 0.5)
    # errors come from the edited config, as a file's would
    with pytest.raises(peristome.Error, match=r"(?s)^presets/example.toml \(changed\): TOML parse error at line \d+.*unknown field `spin`"):
        base.with_changes(ribs={"height": 0.01, "wavenumber": 20.0, "sharpness": 4, "spin": 1})
    with pytest.raises(peristome.Error, match=r"^presets/example.toml \(changed\):\d+:\d+: parameters.r0: the tube radius"):
        base.with_changes(parameters={"r0": [-0.1, 0.11, 0.12, 0.14, 0.16]})
    with pytest.raises(peristome.Error):
        base.with_changes(parameters={"r0": [0.1, 0.2]})


def test_ctrl_c_interrupts_a_long_capture():
    surface = peristome.load("example")
    # Python's own handler, which raises KeyboardInterrupt: a process started in the background
    # by a non-interactive shell inherits SIGINT ignored, and Python then installs none.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    # About 1.1 million seeds: about 9 s in a release build on two cores, over 1 s on sixteen,
    # so the signal lands while they run (and stopped, the size costs nothing).
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            surface.capture(delta=0.0015)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    elapsed = time.monotonic() - start
    assert elapsed < 6.0, f"the capture stopped {elapsed:.1f} s after it started"
    # and the next capture runs as usual
    assert surface.capture(delta=0.2).summary["seeds"] > 0


def test_long_calls_release_the_gil():
    surface = peristome.load("example")
    stamps = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            stamps.append(time.monotonic())
            time.sleep(0.001)

    ticker = threading.Thread(target=tick)
    ticker.start()
    try:
        start = time.monotonic()
        # About 100,000 seeds: long enough to see the other thread run (delta 0.01 took 0.2 s
        # on two cores once the trajectories ran in lanes).
        surface.capture(delta=0.005)
        end = time.monotonic()
    finally:
        done.set()
        ticker.join()
    assert end - start > 0.2
    # The other thread ran during the capture: with the GIL held it could not have.
    during = [s for s in stamps if start + 0.05 < s < end - 0.05]
    assert len(during) > 10, (len(during), end - start)
