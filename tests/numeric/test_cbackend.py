"""Model.compile(backend="c"): the C batch library agrees with NumPy and evaluate; its cache."""

import hashlib
import importlib.util
import pickle
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import sympy

import symoro as sm
from symoro.dynamics.closed_loop import closed_loop_idm
from symoro.runtime import MissingValueError, cbackend
from symoro.runtime.cbackend import CBatchModel, CompilerError, CompilerNotFoundError

pytestmark = pytest.mark.skipif(shutil.which("cc") is None and shutil.which("gcc") is None,
                                reason="no C compiler")
TOL = 1e-12
STATES = 1000


@pytest.fixture(scope="module", autouse=True)
def cache(tmp_path_factory):
    """A cache directory of this module's own: the user's cache is never touched."""
    folder = tmp_path_factory.mktemp("xdg-cache")
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("XDG_CACHE_HOME", str(folder))
        yield folder / "symoro"


def _models():
    rx90, stanford, sr400 = (sm.robots.load(n) for n in ("rx90", "stanford", "sr400"))
    return {
        "rx90 transform": lambda: sm.transform(rx90, 0, 6),
        "rx90 fast dgm": lambda: sm.fast_dgm(rx90),
        "rx90 jacobian": lambda: sm.jacobian(rx90, 6, 0, 6),
        "rx90 idm": lambda: sm.idm(rx90),
        "rx90 ddm": lambda: sm.ddm(rx90),
        "rx90 inertia matrix": lambda: sm.inertia_matrix(rx90),
        "stanford fast dgm": lambda: sm.fast_dgm(stanford),
        "stanford jacobian": lambda: sm.jacobian(stanford),
        "stanford idm": lambda: sm.idm(stanford),
        "sr400 closed-loop idm": lambda: closed_loop_idm(sr400),
    }


MODELS = _models()


@pytest.fixture(scope="module", params=list(MODELS))
def model(request):
    return MODELS[request.param]()


def _close(got, expected, what):
    np.testing.assert_allclose(np.asarray(got, dtype=float), np.asarray(expected, dtype=float),
                               rtol=TOL, atol=TOL, err_msg=what)


def test_c_batch_numpy_and_evaluate_agree(model):
    rng = np.random.default_rng(sum(map(ord, model.name)))
    c_function, numpy_function = model.compile(backend="c"), model.compile()
    for _ in range(3):  # one state at a time: floats, like evaluate
        values = {s.name: float(rng.uniform(-1.5, 1.5)) for s in model.inputs}
        expected = model.evaluate(values)
        got = c_function(**values)
        assert set(got) == set(expected) and all(isinstance(v, float) for v in got.values())
        for name in expected:
            _close(got[name], expected[name], f"{model.name} {name}")
    # 1000 states: every other input an array, the others scalars (parameters)
    values = {s.name: (rng.uniform(-1.5, 1.5, STATES) if k % 2 else float(rng.uniform(-1, 1)))
              for k, s in enumerate(model.inputs)}
    got, expected = c_function(**values), numpy_function(**values)
    for name in model.outputs:
        assert np.shape(got[name.name]) == np.shape(expected[name.name]), name
        _close(got[name.name], expected[name.name], f"{model.name} {name}")
    # one state of the batch against evaluate
    k = 123
    one = model.evaluate({n: (v[k] if np.ndim(v) else v) for n, v in values.items()})
    for name, value in one.items():
        _close(np.asarray(got[name])[k] if np.ndim(got[name]) else got[name], value, name)


def test_broadcasting_shapes_follow_the_numpy_backend():
    model = sm.fast_dgm(sm.robots.load("rx90"))
    rng = np.random.default_rng(3)
    values = {s.name: 0.4 for s in model.inputs}
    values["th1"] = rng.uniform(-1, 1, (10, 1))
    values["th6"] = rng.uniform(-1, 1, (1, 100))
    values["th2"] = rng.uniform(-1, 1, 100)
    got, expected = model.compile(backend="c")(**values), model.compile()(**values)
    shapes = {name: np.shape(v) for name, v in got.items()}
    assert shapes == {name: np.shape(v) for name, v in expected.items()}
    assert shapes["T0_6_34"] == (100,) and shapes["T0_6_11"] == (10, 100)  # z: no th1, th6
    for name in got:
        _close(got[name], expected[name], name)
    assert got["T0_6_11"].shape == (10, 100) and len(set(shapes.values())) > 1


def test_constant_outputs_and_models_without_inputs():
    x, k, y = sympy.symbols("x K Y", real=True)
    model = sm.Model("mixed", "constant and varying", ((k, sympy.Integer(3)), (y, 2 * x)),
                     (k, y), sympy.ImmutableMatrix([[k, y]]))
    f = model.compile(backend="c")
    out = f(x=np.arange(4.0))
    assert out["K"] == 3.0 and isinstance(out["K"], float)
    assert out["Y"].tolist() == [0.0, 2.0, 4.0, 6.0]
    assert f(x=np.empty(0))["Y"].shape == (0,)
    p = sympy.Symbol("P", real=True)
    constant = sm.Model("none", "no input", ((p, sympy.pi / 4),), (p,),
                        sympy.ImmutableMatrix([[p]]))
    assert constant.inputs == () and constant.compile(backend="c")() == {"P": np.pi / 4}


def test_compiled_once_per_backend_and_kept_on_the_model():
    model = sm.fast_dgm(sm.robots.load("planar2r"))
    c_function = model.compile(backend="c")
    assert isinstance(c_function, CBatchModel) and model.compile("c") is c_function
    assert model.compile() is not c_function and model.compile("numpy") is model.compile()
    with pytest.raises(ValueError, match="unknown backend 'fortran'"):
        model.compile(backend="fortran")
    with pytest.raises(MissingValueError, match="fgm: missing input value.*: th2"):
        c_function(L1=1.0, L2=1.0, th1=0.0)


def test_a_c_compiled_model_pickles(monkeypatch):
    model = sm.fast_dgm(sm.robots.load("planar2r"))
    values = {s.name: 0.25 for s in model.inputs}
    expected = model.compile("c")(**values)
    again = pickle.loads(pickle.dumps(model))
    assert again == model and again.compile("c")(**values) == expected
    function = pickle.loads(pickle.dumps(model.compile("c")))
    assert function(**values) == expected and function.library == model.compile("c").library
    monkeypatch.setenv("CC", "/no/such/compiler")  # unpickling builds nothing: it loads later
    lazy = pickle.loads(pickle.dumps(model.compile("c")))
    assert lazy._function is None and lazy(**values) == expected  # from the cache


def _entry(folder, function):
    library = folder / function.library.name
    return library, library.with_suffix(".sha256")


def _spy_builds(monkeypatch):
    builds = []
    run = subprocess.run

    def spy(command, *args, **kwargs):
        if "-shared" in command:
            builds.append(command)
        return run(command, *args, **kwargs)

    monkeypatch.setattr(cbackend.subprocess, "run", spy)
    return builds


def _spy_loads(monkeypatch):
    """Digests of the files ctypes is asked to load, taken at that moment."""
    loaded = []
    cdll = cbackend.ctypes.CDLL

    def spy(path, *args, **kwargs):
        with open(path, "rb") as stream:
            loaded.append(hashlib.sha256(stream.read()).hexdigest())
        return cdll(path, *args, **kwargs)

    monkeypatch.setattr(cbackend.ctypes, "CDLL", spy)
    return loaded


def test_cache_hit_then_corrupted_and_stale_entries_are_rebuilt(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    folder = tmp_path / "symoro"
    builds, loaded = _spy_builds(monkeypatch), _spy_loads(monkeypatch)
    robot = sm.robots.load("planar2r")
    values = {"L1": 1.0, "L2": 0.5, "th1": np.array([0.1, 0.2]), "th2": 0.3}
    first = sm.fast_dgm(robot).compile("c")
    expected = first(**values)
    library, record = _entry(folder, first)
    assert len(builds) == 1 and library.exists() and library.with_suffix(".c").exists()
    key = hashlib.sha256(first.source.encode()).hexdigest()
    assert library.name == f"{key}.so" and first.source.startswith("/* symoro batch library")
    good = hashlib.sha256(library.read_bytes()).hexdigest()
    assert record.read_text().strip() == good and loaded == [good]

    hit = sm.fast_dgm(robot).compile("c")  # a new model, the same source: from the cache
    assert len(builds) == 1 and hit.library == library and loaded == [good, good]

    data = bytearray(library.read_bytes())
    data[len(data) // 2] ^= 0xFF  # one flipped byte
    library.write_bytes(bytes(data))
    bad = {hashlib.sha256(bytes(data)).hexdigest()}
    rebuilt = sm.fast_dgm(robot).compile("c")
    assert len(builds) == 2 and loaded[-1] == record.read_text().strip()
    assert hashlib.sha256(library.read_bytes()).hexdigest() == loaded[-1]
    for name, value in rebuilt(**values).items():
        np.testing.assert_array_equal(value, expected[name])

    library.write_bytes(b"")  # truncated
    bad.add(hashlib.sha256(b"").hexdigest())
    sm.fast_dgm(robot).compile("c")
    record.write_text("0" * 64 + "\n")  # a digest that is not the file's: stale
    sm.fast_dgm(robot).compile("c")
    record.unlink()  # an entry whose build did not finish
    sm.fast_dgm(robot).compile("c")
    assert len(builds) == 5 and len(loaded) == 6 and not bad & set(loaded)  # never loaded
    assert not [p for p in folder.iterdir() if p.name.startswith(".tmp-")]


def test_the_compiler_command_is_part_of_the_key(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    model = sm.fast_dgm(sm.robots.load("planar2r"))
    compiler = shutil.which("cc") or shutil.which("gcc")
    monkeypatch.setenv("CC", f"{compiler} -g0")
    other = sm.fast_dgm(sm.robots.load("planar2r")).compile("c")
    monkeypatch.delenv("CC")
    assert other.library != model.compile("c").library and "-g0" in other.source


def test_no_compiler_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    model = sm.fast_dgm(sm.robots.load("planar2r"))
    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    with pytest.raises(CompilerNotFoundError, match="no-such-cc.*not a program"):
        model.compile(backend="c")
    assert "_compiled_c" not in model.__dict__ and not (tmp_path / "symoro").exists()
    monkeypatch.delenv("CC")
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(CompilerNotFoundError, match="neither cc nor gcc"):
        model.compile(backend="c")
    assert isinstance(model.compile()(L1=1.0, L2=1.0, th1=0.0, th2=0.0), dict)  # NumPy works


def test_a_failing_compiler_is_a_clear_error(tmp_path, monkeypatch):
    false = shutil.which("false")
    if false is None:
        pytest.skip("no false program")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("CC", false)
    with pytest.raises(CompilerError, match="false failed on .*\\.c \\(exit 1\\)"):
        sm.fast_dgm(sm.robots.load("planar2r")).compile(backend="c")
    assert not list((tmp_path / "symoro").glob("*.so"))


def test_the_backends_benchmark_runs_quick(capsys):
    """One table, both models, the same numbers from both backends (no time is checked)."""
    bench = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_backends.py"
    spec = importlib.util.spec_from_file_location("bench_backends", bench)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    rows = module.main(["--quick"])
    out = capsys.readouterr().out
    assert "NumPy" in out and "C batch" in out and out.count("RX-90") == 2
    assert [r["model"] for r in rows] == ["RX-90 IDM", "RX-90 fast DGM"]
    assert all(r["difference"] <= 1e-9 and r["mul"] > 0 for r in rows)
