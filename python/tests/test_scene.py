"""dhd.Scene from a file, a string and a dict: the command line's keys, defaults and errors."""

import numpy as np
import pytest

import dhd
from conftest import ROOT

PAIR = ROOT / "configs" / "brownian_pair.toml"

DOUBLET = {
    "fluid": {"viscosity": 1.0e-3, "density": 1000.0},
    "gravity": {"acceleration": [0.0, 0.0, -9.81]},
    "integrator": {"dt": 1.0e-4, "steps": 10},
    "particles": [
        {"position": [0.0, 0.0, 0.0], "radius": 1.0e-5, "density": 2500.0},
        {"position": np.array([3.0e-5, 0.0, 0.0]), "radius": np.float64(1.0e-5), "density": 2500},
    ],
}
DOUBLET_TOML = """
[fluid]
viscosity = 1.0e-3
density = 1000.0
[gravity]
acceleration = [0.0, 0.0, -9.81]
[integrator]
dt = 1.0e-4
steps = 10
[[particles]]
position = [0.0, 0.0, 0.0]
radius = 1.0e-5
density = 2500.0
[[particles]]
position = [3.0e-5, 0.0, 0.0]
radius = 1.0e-5
density = 2500
"""


def test_a_file_a_string_and_a_dict_give_one_scene():
    from_dict = dhd.Scene(DOUBLET)
    from_string = dhd.Scene.from_string(DOUBLET_TOML)
    assert from_dict.to_toml() == from_string.to_toml()
    assert len(from_dict) == 2 and from_dict.dt == 1e-4 and from_dict.steps == 10
    pair = dhd.Scene.from_toml(PAIR)
    assert "brownian_pair.toml" in repr(pair)
    # the resolved scene reads back to itself
    assert dhd.Scene.from_string(pair.to_toml()).to_toml() == pair.to_toml()


def test_overrides_as_on_the_command_line():
    s = dhd.Scene.from_toml(PAIR, sets=["integrator.steps=7", "integrator.seed=3"])
    assert s.steps == 7
    assert s.with_sets(["integrator.steps=9"]).steps == 9


@pytest.mark.parametrize(
    "change, message",
    [
        (("particles", 0, "radius", -1.0), "particles.0.radius = -1"),
        (("integrator", "dt", "fast"), "integrator.dt"),
        (("fluid", "viscosty", 1.0), "fluid.viscosty"),
    ],
)
def test_bad_input_raises_the_command_lines_error(cli, tmp_path, change, message):
    """The same one-line message as `dhd check` on the same scene written to a file (the file's name aside)."""
    *where, key, value = change
    scene = {k: (list(v) if isinstance(v, list) else dict(v)) for k, v in DOUBLET.items()}
    scene["particles"] = [dict(p, position=list(p["position"])) for p in DOUBLET["particles"]]
    target = scene
    for w in where:
        target = target[w]
    target[key] = value
    with pytest.raises(dhd.SceneError) as e:
        dhd.Scene(scene)
    text = str(e.value)
    assert text.startswith("<dict>: ") and message in text
    # the same change written into the file
    edit = {
        "radius": ("radius = 1.0e-5", f"radius = {value!r}"),
        "dt": ("dt = 1.0e-4", f'dt = "{value}"'),
        "viscosty": ("[fluid]\n", f"[fluid]\nviscosty = {value!r}\n"),
    }[key]
    path = tmp_path / "bad.toml"
    path.write_text(DOUBLET_TOML.replace(*edit, 1))
    code, out = cli("check", path)
    assert code != 0
    assert out.strip() == f"error: {path}: " + text[len("<dict>: ") :]
    with pytest.raises(dhd.SceneError) as f:
        dhd.Scene.from_toml(path)
    assert str(f.value) == out.strip()[len("error: ") :]


def test_values_without_a_toml_form_name_their_key():
    with pytest.raises(dhd.SceneError, match=r"<dict>: integrator.dt: a NoneType has no TOML form"):
        dhd.Scene({**DOUBLET, "integrator": {"dt": None}})


def test_a_missing_file():
    with pytest.raises(dhd.SceneError, match="cannot read the scene file"):
        dhd.Scene.from_toml("no/such/scene.toml")


def test_check_says_what_dhd_check_says(cli):
    code, out = cli("check", PAIR)
    assert code == 0
    assert dhd.Scene.from_toml(PAIR).check() == out.strip().splitlines()[:-1]


def test_a_scene_pickles_for_multiprocessing():
    import pickle

    scene = dhd.Scene.from_toml(PAIR, sets=["integrator.seed=5"])
    again = pickle.loads(pickle.dumps(scene))
    assert again.to_toml() == scene.to_toml() and repr(again) == repr(scene)
