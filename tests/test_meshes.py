"""Missing meshes are found before any work: ``inspect`` warns, ``run --html`` refuses before simulating and names
the scenario key; a scenario's relative ``package_dirs`` are folders next to it."""

from __future__ import annotations

from pathlib import Path

import pytest

from pinsmc.cli import main
from pinsmc.model import load_robot

ROBOTS = Path(__file__).resolve().parents[1] / "robots"
MESH = "package://armpkg/meshes/forearm.stl"
STL = ("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0.1 0\nendloop\nendfacet\n"
       "endsolid t\n")
SCENARIO = """[robot]
source = "arm.urdf"
{package_dirs}
[reference]
type = "sinusoid"
amplitude = [0.3, 0.3]
offset = [1.2, -0.5]
[[controllers]]
type = "computed_torque"
kp = 100.0
kd = 20.0
[simulation]
duration = 0.2
dt = 1e-3
"""


@pytest.fixture
def arm(tmp_path):
    """A copy of the two-link arm whose forearm is drawn by a mesh of package 'armpkg' (not next to it)."""
    text = (ROBOTS / "two_link.urdf").read_text()
    old = '<geometry><cylinder radius="0.02" length="0.8"/></geometry>'
    assert old in text
    (tmp_path / "arm.urdf").write_text(text.replace(old, f'<geometry><mesh filename="{MESH}"/></geometry>'))
    return tmp_path / "arm.urdf"


def package(folder: Path) -> Path:
    """``folder/armpkg/meshes/forearm.stl``, a one-triangle mesh; returns ``folder``."""
    (folder / "armpkg" / "meshes").mkdir(parents=True)
    (folder / "armpkg" / "meshes" / "forearm.stl").write_text(STL)
    return folder


def test_inspect_warns_about_a_mesh_it_cannot_find(arm, tmp_path, capsys):
    assert main(["inspect", str(arm)]) == 0
    out = capsys.readouterr().out
    assert f"warning: 1 visual mesh file(s) cannot be found, so a 3-D playback cannot be drawn: link 'link2': " \
           f"'{MESH}', searched in ['{tmp_path}']; add the folder that holds 'armpkg/' to the package dirs" in out
    assert "no warnings" not in out
    assert main(["inspect", str(arm), "--package-dir", str(package(tmp_path / "pk"))]) == 0
    assert "mesh" not in capsys.readouterr().out


def test_run_html_refuses_missing_meshes_before_simulating(arm, tmp_path, monkeypatch, capsys):
    (tmp_path / "arm.toml").write_text(SCENARIO.format(package_dirs=""))

    def no_simulation(*args, **kwargs):
        raise AssertionError("simulated before the meshes were checked")

    monkeypatch.setattr("pinsmc.scenarios.scenario.simulate", no_simulation)
    assert main(["run", str(tmp_path / "arm.toml"), "--out", str(tmp_path / "out"), "--html"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"pinsmc run: error: {tmp_path / 'arm.toml'}, line 2: key 'robot.package_dirs': 1 visual "
                          "mesh file(s) of robot 'two_link' cannot be found, and the 3-D playback draws them: link "
                          f"'link2': '{MESH}'")
    assert err.count("\n") == 1 and "load_robot" not in err and "package_dirs=[" not in err
    assert not (tmp_path / "out").exists()


def test_relative_package_dirs_are_folders_next_to_the_scenario(arm, tmp_path, monkeypatch, capsys):
    package(tmp_path / "pk")
    (tmp_path / "arm.toml").write_text(SCENARIO.format(package_dirs='package_dirs = ["pk"]'))
    monkeypatch.chdir(ROBOTS)  # anywhere but the scenario's folder
    assert main(["-q", "run", str(tmp_path / "arm.toml"), "--out", str(tmp_path / "out"), "--html",
                 "--no-figures"]) == 0
    assert (tmp_path / "out" / "arm" / "computed_torque" / "playback.html").is_file()
    from pinsmc.model.meshes import missing_meshes

    assert missing_meshes(load_robot(arm, package_dirs=[tmp_path / "pk"])) == []


def test_mesh_names_resolve_as_pinocchio_resolves_them(tmp_path, monkeypatch):
    from pinsmc.model.meshes import resolve_mesh, search_folders

    folder = package(tmp_path / "a")
    mesh = folder / "armpkg" / "meshes" / "forearm.stl"
    assert resolve_mesh(MESH, [tmp_path / "elsewhere", folder]) == mesh
    assert resolve_mesh("model://armpkg/meshes/forearm.stl", [folder]) == mesh
    assert resolve_mesh("armpkg/meshes/forearm.stl", [folder]) == mesh  # relative: in the same folders
    assert resolve_mesh(f"file://{mesh}", []) == mesh and resolve_mesh(str(mesh), []) == mesh
    assert resolve_mesh(MESH, [tmp_path]) is None and resolve_mesh("http://x/forearm.stl", [folder]) is None
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(folder))
    assert resolve_mesh(MESH, search_folders([])) == mesh
