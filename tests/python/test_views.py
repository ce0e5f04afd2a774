"""sim.particles: numpy views of the simulation's own memory that never dangle."""
import gc

import numpy as np
import pytest

import sphkit
from conftest import SANITIZED, SCENES, state_by_id


def address(a):
    return a.__array_interface__["data"][0]


@pytest.fixture(scope="module", params=["dam_break_2d.json", "dam_break_3d.json"])
def scene(request):
    return SCENES / request.param


def test_every_array_is_a_view_of_the_simulations_memory(scene):
    sim = sphkit.load(scene)
    sim.step()
    n, d = len(sim.particles), sim.dimension
    names = sim.particles.fields()
    assert names[:7] == ["position", "velocity", "acceleration", "density", "pressure", "mass", "id"]
    info = sim.particles.info()
    for name in names:
        a = sim.particles[name]
        assert isinstance(a, sphkit.ParticleArray) and isinstance(a, np.ndarray) and a.name == name
        assert address(a) == sim._core.address(name), name  # no copy
        assert a.shape == ((n, d) if info[name]["components"] == d > 1 else (n,)), name
        assert a.dtype == (np.uint64 if name == "id" else sphkit.REAL), name
        assert a.flags.c_contiguous
        assert a.flags.writeable == (name in ("position", "velocity")) == info[name]["writable"], name
        assert getattr(sim.particles, name).shape == a.shape
    # each access is a fresh view of the same memory
    assert sim.particles.position is not sim.particles.position
    assert np.shares_memory(sim.particles.position, sim.particles.position)
    # the arrays a solver registers are there too (WCSPH: at least its scratch arrays)
    assert len(names) > 7
    with pytest.raises(AttributeError, match="no particle array"):
        sim.particles.vorticity
    with pytest.raises(ValueError, match="read-only"):
        sim.particles.density[0] = 1.0


def test_a_view_keeps_its_simulation_alive():
    v = sphkit.load(SCENES / "dam_break_2d.json").particles.position  # the simulation itself is dropped
    gc.collect()
    expected = np.array([0.05715, 0.1143], dtype=np.float64) / 2  # the column's centre (40 x 80 lattice)
    assert not v.stale and np.allclose(v.mean(axis=0), expected, rtol=1e-5)


def test_a_velocity_changed_in_numpy_changes_the_next_step():
    # without particle shifting, whose flow-wide velocity scale (the default) would let the one
    # changed velocity shift every particle a little: then only that particle moves differently
    plain = {"wcsph.shifting": "none"}
    a = sphkit.load(SCENES / "dam_break_2d.json", plain)
    b = sphkit.load(SCENES / "dam_break_2d.json", plain)
    # a particle in the middle of the column
    x = b.particles.position
    k = int(np.argmin(np.linalg.norm(x - np.array([0.0286, 0.057], dtype=sphkit.REAL), axis=1)))
    pid = int(b.particles.id[k])
    delta = 0.01  # m/s along x
    v = b.particles.velocity
    v[k, 0] += delta
    assert b.particles.velocity[k, 0] == pytest.approx(delta)
    a.step()
    dt = b.step()["dt"]
    sa, sb = state_by_id(a), state_by_id(b)
    moved = sb["position"][:, 0].astype(np.float64) - sa["position"][:, 0]
    # symplectic Euler: x' = x + (v + a dt) dt, so that particle moved delta dt further
    assert moved[pid] == pytest.approx(delta * dt, rel=0.05)
    others = np.delete(np.abs(moved), pid)
    assert others.max() < 0.1 * delta * dt
    # and a position written in numpy is where the next step starts from
    p = b.particles.position
    i = int(np.argmax(p[:, 1]))
    p[i] = [0.2, 0.2]  # lift a particle of the surface into the air
    tid = int(b.particles.id[i])
    b.step()
    j = int(np.flatnonzero(b.particles.id == tid)[0])
    assert np.abs(b.particles.position[j] - np.array([0.2, 0.2])).max() < 1e-3


def test_stale_views_raise_and_fresh_views_work():
    sim = sphkit.load(SCENES / "dam_break_2d.json")
    n = len(sim.particles)
    x = sim.particles.position
    col = x[:, 1]  # a view of a view
    before = x.copy()
    plain = np.asarray(x)  # escapes the check: must stay valid memory
    copy = x[[0, 1, 2]]  # fancy indexing copies: independent of the simulation
    assert not x.stale and col.name == "position" and copy.__class__ is np.ndarray

    lo, hi = sim.domain
    ids = sim.add_particles((lo + hi) / 2, [0.0, -0.5])
    assert ids.dtype == np.uint64 and ids.tolist() == [n]
    assert x.stale and col.stale
    uses = [lambda a: a[0], lambda a: a.sum(), lambda a: a + 1, lambda a: np.mean(a), lambda a: repr(a),
            lambda a: a.copy(), lambda a: a.tolist(), lambda a: a.__setitem__(0, 1.0), lambda a: np.sort(a),
            lambda a: list(iter(a)), lambda a: a.astype(float)]
    for use in uses:
        for a in (x, col):
            with pytest.raises(sphkit.StaleViewError, match="read sim.particles.position again"):
                use(a)
    with pytest.raises(sphkit.StaleViewError):
        x += 1
    assert np.array_equal(plain, before)  # the old memory is alive and unchanged
    assert copy.sum() == before[:3].sum()  # copies are never stale

    fresh = sim.particles.position
    assert fresh.shape == (n + 1, 2) and not fresh.stale
    assert fresh[n].tolist() == pytest.approx(((lo + hi) / 2).tolist())
    assert np.array_equal(fresh[:n], before)

    # a step reorders the particles: views of before it are stale too
    v = sim.particles.velocity
    sim.step()
    with pytest.raises(sphkit.StaleViewError, match="velocity"):
        v.max()
    # removing
    d = sim.particles.density
    assert sim.remove_particles(ids) == 1
    with pytest.raises(sphkit.StaleViewError):
        d[0]
    assert len(sim.particles) == n and n not in sim.particles.id.tolist()
    # what does not touch the arrays leaves views valid
    p = sim.particles.pressure
    sim.params["wcsph.alpha"] = 0.05
    sim.summary()
    assert not p.stale and p.shape == (n,)


def test_refused_edits_leave_views_valid():
    sim = sphkit.load(SCENES / "dam_break_2d.json")
    x = sim.particles.position
    n = len(sim.particles)
    for bad in ([[1.0, 2.0, 3.0]], [[np.nan, 0.1]], [[0.1, 5.0]]):
        with pytest.raises(ValueError):
            sim.add_particles(bad)
    with pytest.raises(ValueError, match="no particle with id 123456"):
        sim.remove_particles([0, 123456])
    assert len(sim.particles) == n and not x.stale


def test_repeated_add_remove_never_reads_freed_memory():
    """Views held across many additions and removals (and steps that emit and drain particles)
    keep valid memory; the sanitizer build runs this under AddressSanitizer."""
    rng = np.random.default_rng(7)
    sim = sphkit.load(SCENES / "dam_break_2d.json")
    lo, hi = sim.domain
    expected = set(sim.particles.id.tolist())
    held = []
    rounds = 60 if SANITIZED else 200
    for i in range(rounds):
        pos = sim.particles.position
        held.append((pos, np.asarray(pos), pos.copy(), sim.particles.id))  # checked and unchecked views
        if i % 3 != 2:
            k = int(rng.integers(1, 40))
            new = sim.add_particles(lo + (hi - lo) * rng.uniform(0.6, 0.95, size=(k, 2)))
            expected |= set(new.tolist())
        else:
            ids = sim.particles.id
            gone = rng.choice(ids, size=int(rng.integers(1, 60)), replace=False)
            assert sim.remove_particles(gone) == len(gone)
            expected -= set(gone.tolist())
        if i % 20 == 0:
            sim.step()
        for view, plain, snap, _ in held[-8:]:
            assert view.stale
            assert np.array_equal(plain, snap)  # still the memory it was, with its values
        if len(held) > 12:
            held.pop(0)
            gc.collect()
    assert set(sim.particles.id.tolist()) == expected and len(sim.particles) == len(expected)

    # a scene with an emitter and a drain: steps add and remove particles themselves
    f = sphkit.load(SCENES / "fountain_3d.json")
    f.run(0.01)
    kept = []
    for _ in range(10 if SANITIZED else 40):
        v = f.particles.velocity
        kept.append((np.asarray(v), v.copy()))
        f.step(3)
        for plain, snap in kept[-5:]:
            assert np.array_equal(plain, snap)
    assert f.summary()["particles_emitted"] > 0
