"""Bad input is a Python exception with the command's message, never a crash."""
import math
import re

import numpy as np
import pytest

import sphkit
from conftest import BROKEN, ROOT, SCENES, run_cli


def expected_texts():
    out = {}
    for line in (BROKEN / "expected.txt").read_text().splitlines():
        if line and not line.startswith("#"):
            name, text = line.split("\t", 1)
            out.setdefault(name, []).append(text)
    return out


@pytest.mark.parametrize("name", sorted(p.name for p in BROKEN.glob("*.json")))
def test_broken_scenes_give_the_commands_messages(name, tmp_path):
    with pytest.raises(sphkit.SceneError) as info:
        sphkit.load(BROKEN / name)
    e = info.value
    message = str(e)
    for text in expected_texts()[name]:
        assert text in message, f"{name}: {text!r} not in {message!r}"
    # the same message as `sphkit run` prints ("sphkit: " + message), every problem on its line
    p = run_cli("run", BROKEN / name, "--out", tmp_path / "never", check=False)
    assert p.returncode == 2
    # the memory available is read at each call and moves between the two (24.7 against 24.8 GB
    # while other tests ran): compared as a number, not as text
    memory = re.compile(r"only ([0-9.e+]+) GB of memory")
    ours, stderr = message, p.stderr
    if memory.search(message) and memory.search(stderr):
        a, b = float(memory.search(message).group(1)), float(memory.search(stderr).group(1))
        assert abs(a - b) <= 0.05 * a + 0.2, f"{name}: {a} GB against {b} GB"
        ours, stderr = memory.sub("only X GB of memory", ours), memory.sub("only X GB of memory", stderr)
    assert "sphkit: " + ours in stderr, f"{name}:\n{p.stderr}\nvs\n{message}"
    assert e.problems == [line[2:] for line in message.splitlines()[1:]]
    for problem, path in zip(e.problems, e.paths):
        assert (path is None) == (not problem.startswith("/")) and (path is None or problem.startswith(path + ": "))
    assert not (tmp_path / "never").exists()


def test_overrides_with_a_wrong_path_or_type_are_scene_errors():
    scene = SCENES / "dam_break_2d.json"
    cases = [
        ({"wcsph.stifness": 2e5}, "/wcsph/stifness: unknown key"),
        ({"wcsph.stiffness": "stiff"}, '/wcsph/stiffness: must be a number, got string "stiff"'),
        ({"wcsph.stiffness": -1}, "/wcsph/stiffness: must be >= 0 (0: automatic), got -1"),
        ({"fluids.3.spacing": 0.01}, "/fluids/3 is not an index of the array (size 1)"),
        ({"particle_spacing.x": 1}, "/particle_spacing is number"),
        ({"gravity": [0, -9.81, 0]}, "/gravity: must be an array of 2 numbers"),
        ({"wcsph.equation_of_state": "ideal"}, '/wcsph/equation_of_state: must be one of "linear", "tait", got "ideal"'),
        ({"time.end": math.nan}, "/time/end: must be a finite number, got nan"),
        ({"fluids.0.max": np.array([0.5, np.inf])}, "/fluids/0/max/1: must be a finite number, got inf"),
        (["fluids.0.spacing"], "must be key.path=value"),
    ]
    for overrides, text in cases:
        with pytest.raises(sphkit.SceneError) as info:
            sphkit.load(scene, overrides)
        assert any(text in p for p in info.value.problems), f"{overrides}: {info.value.problems}"
    # the CLI says the same for the same --set
    p = run_cli("run", scene, "--set", "wcsph.stifness=2e5", check=False)
    with pytest.raises(sphkit.SceneError) as info:
        sphkit.load(scene, {"wcsph.stifness": 2e5})
    assert p.returncode == 2 and "sphkit: " + str(info.value) in p.stderr
    # values that are not JSON, and overrides that are not a dict or a list of strings
    for bad in ({"wcsph.alpha": object()}, {3: 1.0}, "wcsph.alpha=1", [("wcsph.alpha", 1)]):
        with pytest.raises(TypeError):
            sphkit.load(scene, bad)
    # a dict scene is checked the same way
    with pytest.raises(sphkit.SceneError, match="/particle_spacing: must be > 0, got 0"):
        sphkit.load({"dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]}, "particle_spacing": 0,
                     "fluids": [{"min": [0, 0], "max": [0.5, 0.5]}]})
    # JSON has no NaN: a dict's non-finite numbers are named by their paths (json.dumps wrote
    # NaN, which the reader refused as "not valid JSON" without saying where)
    with pytest.raises(sphkit.SceneError) as info:
        sphkit.load({"dimension": 2, "domain": {"min": [0, 0], "max": [1, np.float32("inf")]},
                     "particle_spacing": math.nan, "fluids": [{"min": [0, 0], "max": [0.5, 0.5]}]})
    assert info.value.problems == ["/domain/max/1: must be a finite number, got inf",
                                   "/particle_spacing: must be a finite number, got nan"]
    assert str(info.value).startswith("scene (dict): invalid scene (2 problems):\n  /domain/max/1: ")
    with pytest.raises(sphkit.SceneError, match="no such scene file"):
        sphkit.load(ROOT / "no_such_scene.json")
    with pytest.raises(sphkit.SceneError, match="is a folder"):
        sphkit.load(ROOT)
    with pytest.raises(TypeError):
        sphkit.load(42)
    # SceneError is a ValueError, and survives pickling with its problems
    import pickle
    e = pickle.loads(pickle.dumps(info.value))
    assert isinstance(e, ValueError) and e.problems == info.value.problems


def test_divergence_error_names_stage_field_particle_time_and_step(tmp_path):
    # a fixed step 50 x too large (as the command's own test)
    over = {"time.fixed_dt": 0.01}
    sim = sphkit.load(SCENES / "hydrostatic_2d.json", over)
    with pytest.raises(sphkit.DivergenceError) as info:
        sim.run(sim.end_time, every=0.01)
    e = info.value
    assert isinstance(e, RuntimeError) and e.stage and e.time >= 0 and e.step >= 0
    assert (e.field == "") == (e.particle is None) == (e.particle_id is None)
    p = run_cli("run", SCENES / "hydrostatic_2d.json", "--set", "time.fixed_dt=0.01", "--fps", 100, "--format", "none",
                "--quiet", check=False)
    assert p.returncode == 3
    assert f"step {e.step}: {e}" in p.stderr, p.stderr

    # a position made NaN from numpy is found, with the particle's index and id
    sim = sphkit.load(SCENES / "dam_break_2d.json")
    k = 100
    pid = int(sim.particles.id[k])
    sim.particles.position[k, 0] = np.nan
    with pytest.raises(sphkit.DivergenceError) as info:
        sim.step(5)
    e = info.value
    assert e.particle_id == pid and e.field and e.stage and e.step == 0 and e.time == 0
    assert f"(id {pid})" in str(e)


def test_checkpoint_errors(tmp_path):
    scene = SCENES / "dam_break_2d.json"
    garbage = tmp_path / "garbage.sphc"
    garbage.write_bytes(b"not a checkpoint at all")
    with pytest.raises(sphkit.CheckpointError, match="not a sphkit checkpoint"):
        sphkit.load(scene, resume=garbage)
    sim = sphkit.load(scene)
    sim.step()
    ckpt = sim.save_checkpoint(tmp_path / "a" / "one.sphc")
    with pytest.raises(sphkit.CheckpointError, match="different scene"):
        sphkit.load(scene, {"wcsph.alpha": 0.3}, resume=ckpt)
    with pytest.raises(sphkit.CheckpointError, match="2D, the scene 3D"):
        sphkit.load(SCENES / "hydrostatic_3d.json", resume=ckpt)
    data = bytearray(ckpt.read_bytes())
    data[len(data) // 2] ^= 0xFF
    (tmp_path / "flipped.sphc").write_bytes(bytes(data))
    with pytest.raises(sphkit.CheckpointError, match="checksum"):
        sphkit.load(scene, resume=tmp_path / "flipped.sphc")


def test_bad_arguments_are_exceptions_not_crashes(tmp_path):
    sim = sphkit.load(SCENES / "dam_break_2d.json")
    n = len(sim.particles)
    for bad, text in [(np.zeros((2, 3)), r"\(n, 2\) array"), ([[np.inf, 0.1]], "non-finite position"),
                      ([[0.1, 0.1], [0.1, 9.0]], "particle 1 at .* is outside the domain")]:
        with pytest.raises(ValueError, match=text):
            sim.add_particles(bad)
    with pytest.raises(ValueError, match="velocity must have the shape"):
        sim.add_particles([[0.1, 0.1]], [[0.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="non-finite velocity"):
        sim.add_particles([[0.1, 0.1]], [[0.0, np.nan]])
    # complex input was taken with its imaginary part dropped (numpy's ComplexWarning only); text
    # was numpy's own "could not convert string to float"
    with pytest.raises(ValueError, match="position must be real numbers, got complex"):
        sim.add_particles([[0.1 + 1j, 0.1]])
    with pytest.raises(ValueError, match="velocity must be real numbers, got complex"):
        sim.add_particles([[0.1, 0.1]], np.array([[0.0, 1j]]))
    with pytest.raises(ValueError, match="position must be real numbers"):
        sim.add_particles([["a", "b"]])
    with pytest.raises(ValueError, match="integers"):
        sim.remove_particles([1.5])
    with pytest.raises(ValueError, match=">= 0"):
        sim.remove_particles([-1])
    for bad in (-1, 1.5, True, 2**70):  # 2**70 was nanobind's "incompatible function arguments" TypeError
        with pytest.raises(ValueError, match=r"step\(n\): n must be an integer in \[0, 2\*\*63 - 1\]"):
            sim.step(bad)
    for kwargs in ({"until": -1.0}, {"until": math.inf}, {"until": 0.1, "every": 0.0}):
        with pytest.raises(ValueError):
            sim.run(**kwargs)
    # more frames than `sphkit run` allows (1e6): every=1e-20 hung, 1e-300 became fps = 1e300
    t, fps = sim.time, sim.fps
    for every in (1e-20, 1e-300, 0.05 / 1_000_001):
        with pytest.raises(ValueError, match="more than 1000000"):
            sim.run(0.05, every=every)
    with pytest.raises(ValueError, match="more than 1000000"):
        sim.fps = 1e9
    assert (sim.time, sim.fps) == (t, fps), "a refused schedule changes nothing"
    with pytest.raises(TypeError):
        sim.run(0.1, callback=3)
    with pytest.raises(ValueError, match="unknown frame format"):
        sim.write_frame(tmp_path / "frame.obj")
    with pytest.raises(ValueError, match="unknown frame format"):
        sim.write_frame(tmp_path / "frame.csv", format="obj")
    (tmp_path / "afile").write_text("x")
    with pytest.raises(OSError):
        sim.write_frame(tmp_path / "afile" / "frame.csv")
    with pytest.raises(TypeError, match="cannot be pickled"):
        import pickle
        pickle.dumps(sim)
    sim.step()
    with pytest.raises(ValueError, match="before the current time"):
        sim.run(sim.time / 2)
    assert len(sim.particles) == n
