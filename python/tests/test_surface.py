"""Loading configs, the surface's measures, probes, seeds, meshes and stability maps, compared
with the CLI's JSON to the bit."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

import peristome

EXAMPLE_TEXT = (Path(__file__).resolve().parents[2] / "presets" / "example.toml").read_text()


def test_load_a_preset_by_name_and_by_path():
    by_name = peristome.load("flared")
    assert by_name.file == "presets/flared.toml"
    assert by_name.name == "flared"
    assert by_name.model == "peristome"
    default = peristome.load()
    assert default.file == "presets/example.toml"
    assert "example" in peristome.presets() and "torus" in peristome.presets()


def test_loads_names_the_text_and_hashes_it_as_the_cli_does(cli):
    surface = peristome.loads(EXAMPLE_TEXT, file="mine.toml")
    assert surface.file == "mine.toml"
    assert surface.config_text == EXAMPLE_TEXT
    report = cli.json("surface", "example", "--grid", "2", "2")
    assert surface.config_hash == report["config_hash"]
    assert surface.model_hash == report["model_hash"]


def test_models_are_those_of_the_cli(cli):
    models = peristome.models()
    assert models == cli.json("models")
    names = [m["name"] for m in models]
    assert "peristome" in names and "torus" in names
    torus = peristome.load("torus")
    assert torus.model in names


def test_measures_and_area_equal_surface_json(cli):
    for preset in ("example", "flared", "ribbed"):
        surface = peristome.load(preset)
        report = cli.json("surface", preset)
        measures = surface.measures()
        assert list(measures) == list(report["measures"])
        assert measures == report["measures"]
        for key in (
            "min_width",
            "max_width",
            "relative_width",
            "flaring",
            "rib_prominence",
            "tilt",
        ):
            assert key in measures
        assert surface.area() == report["area"]


def test_probe_equals_probe_json_to_the_bit(cli):
    surface = peristome.load("example")
    for s, theta, sdot, thetadot in [(1.2, 0.5, 0.0, 0.0), (0.3, -1.0, 0.25, -1.5), (3.0, 2.3, 1.0, 2.0)]:
        mine = surface.probe(s, theta, sdot, thetadot)
        theirs = cli.json(
            "probe", "example", "--s", repr(s), "--theta", repr(theta),
            "--sdot", repr(sdot), "--thetadot", repr(thetadot),
        )
        assert list(mine) == list(theirs)
        assert mine == theirs
        for key in ("g11", "g12", "g22", "sdd", "thetadd", "energy"):
            assert isinstance(mine[key], float)
    # defaults: at rest
    assert surface.probe(1.2, 0.5) == surface.probe(1.2, 0.5, sdot=0.0, thetadot=0.0)


def test_probe_off_the_surface_raises_the_cli_message(cli):
    surface = peristome.load("example")
    done = cli.run("probe", "example", "--s", "9", "--theta", "0", check=False)
    assert done.returncode == 2
    with pytest.raises(peristome.Error) as caught:
        surface.probe(9.0, 0.0)
    assert done.stderr.strip() == f"error: {caught.value}"


def test_seeds_are_the_captures_seeds():
    surface = peristome.load("example")
    seeds = surface.seeds(0.1)
    assert seeds.ndim == 2 and seeds.shape[1] == 2 and seeds.dtype == np.float64
    capture = surface.capture(delta=0.1)
    assert seeds.shape[0] == capture.summary["seeds"]
    assert np.array_equal(seeds[:, 0], capture.s)
    assert np.array_equal(seeds[:, 1], capture.theta)
    # a finer spacing gives more seeds, about (0.1 / 0.05)^2 times as many
    ratio = surface.seeds(0.05).shape[0] / seeds.shape[0]
    assert 3.0 < ratio < 5.0


def test_stability_equals_stability_json(cli, tmp_path):
    surface = peristome.load("steep")
    mine = surface.stability(0.3, grid=(31, 11))
    theirs = cli.json("stability", "steep", "--mu", "0.3", "--grid", "31", "11", "--out", tmp_path)
    for key, value in theirs.items():
        if key != "files":
            assert mine[key] == value, key
    table = np.genfromtxt(tmp_path / "stability.csv", delimiter=",", names=True)
    for column in ("s", "theta", "x", "y", "z", "friction_ratio"):
        assert np.array_equal(mine[column], table[column]), column
    assert np.array_equal(mine["stable"], table["stable"] == 1)
    assert mine["grid_stable"] == int(mine["stable"].sum())


def test_mesh_has_both_halves_and_the_ply_fields(cli, tmp_path):
    surface = peristome.load("example")
    vertices, faces, fields = surface.mesh(grid=(7, 5))
    # Both ends of the example's rim lie on x = 0: those 2 x 5 vertices are welded.
    assert vertices.shape == (2 * 7 * 5 - 2 * 5, 3)
    assert faces.shape == (4 * 6 * 4, 3)
    assert faces.min() == 0 and faces.max() == len(vertices) - 1
    half = 7 * 5
    inner = slice(5, half - 5)
    assert np.array_equal(vertices[half:, 0], -vertices[:half][inner, 0])
    assert np.array_equal(vertices[half:, 1:], vertices[:half][inner, 1:])
    normals = np.stack([fields["nx"], fields["ny"], fields["nz"]], axis=1)
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)
    report = cli.json("surface", "example", "--grid", "7", "5", "--out", tmp_path)
    assert report["vertices"] == len(vertices) and report["triangles"] == len(faces)
    ply = (tmp_path / "surface.ply").read_text().splitlines()
    start = ply.index("end_header") + 1
    first = [float(x) for x in ply[start].split()]
    assert first[:3] == list(vertices[0])
    assert first[3:6] == list(normals[0])
    assert first[6] == fields["friction_ratio"][0] and first[7] == fields["stable"][0]


def test_prey_equals_prey_json(cli):
    mine = peristome.prey(0.6, 0.5, 0.2)
    theirs = cli.json("prey", "--alpha", "0.6", "--rho", "0.5", "--mu", "0.2")
    theirs.pop("files")
    assert mine == theirs
    default = peristome.prey()
    assert default["alpha"] == math.pi / 4 and default["rho"] == default["rho_star"]
    with pytest.raises(peristome.Error, match="friction coefficient"):
        peristome.prey(mu=-1.0)


@pytest.mark.parametrize(
    "old,new,where",
    [
        # a value out of range: the validation's file:line:column
        ("r0     = [0.10,", "r0     = [-0.10,", r":17:10: parameters\.r0: the tube radius must stay positive"),
        # an unknown key: toml's line and column
        ("tilt = 0.5", "tilt = 0.5\nspin = 1", r": TOML parse error at line 13, column 1"),
    ],
)
def test_a_bad_config_raises_the_cli_message_with_file_line_column(cli, tmp_path, old, new, where):
    bad = tmp_path / "bad.toml"
    assert old in EXAMPLE_TEXT
    bad.write_text(EXAMPLE_TEXT.replace(old, new))
    done = cli.run("surface", bad, check=False)
    assert done.returncode == 2
    with pytest.raises(peristome.Error) as caught:
        peristome.load(str(bad))
    message = str(caught.value)
    assert isinstance(caught.value, ValueError)
    assert done.stderr.strip() == f"error: {message}"
    assert re.match(re.escape(str(bad)) + where, message), message


def test_an_unknown_preset_or_file_raises():
    with pytest.raises(peristome.Error, match="cannot read the model config"):
        peristome.load("no-such-preset")
    with pytest.raises(peristome.Error, match="TOML|expected"):
        peristome.loads("name = 1")


def test_area_estimate_is_the_area_and_error_of_surface_json(cli):
    surface = peristome.load("flared")
    report = cli.json("surface", "flared", "--grid", "5", "3")
    estimate = surface.area_estimate()
    assert estimate == {"area": report["area"], "area_error": report["area_error"]}
    assert estimate["area"] == surface.area()
    assert 0.0 <= estimate["area_error"] < 1e-6 * estimate["area"]
