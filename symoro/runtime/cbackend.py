"""The compiled batch backend: a model's C plus a loop over N states, loaded with ctypes.

:meth:`Model.compile(backend="c") <symoro.core.model.Model.compile>` returns a
:class:`CBatchModel`, called like the NumPy :class:`~symoro.runtime.compiled.CompiledModel`:
``f(**inputs) -> {output name: value}``, scalars and arrays broadcasting alike (an output has
the broadcast shape of the inputs it depends on; a float when they are all scalars).

The C source is the one :meth:`~symoro.core.model.Model.to_c` prints, followed by
``NAME_batch(n, in, step, out)``, which runs it on ``n`` states: input ``i`` of state ``k``
is ``in[i][k * step[i]]`` (``step`` 0 for a scalar: parameters are neither copied ``n``
times nor read again for each state) and output ``j`` goes to ``out[j * n + k]``.  It is
built with the system C compiler (``$CC``, else ``cc`` or ``gcc`` on the ``PATH``) with
``-std=c99 -O2 -D_GNU_SOURCE`` (so glibc's ``sincos`` is declared) — never ``-ffast-math``,
so the numbers are those of the printed C — into a shared library kept in the user's cache
directory (``$XDG_CACHE_HOME/symoro``, else ``~/.cache/symoro``).

Cache: the library's file name is the SHA-256 of its complete source, whose first line names
the compiler, its version and the flags; next to it ``<key>.sha256`` holds the digest of the
library file itself, written after the library is complete.  Before loading, the library is
read and hashed: a missing, truncated, corrupted or replaced library is built again, never
loaded, and the bytes that were hashed are the ones loaded (from a private copy, removed once
mapped).  Files are written under temporary names and moved into place, so two processes
building the same model never see half a file.  Nothing is ever evicted from the cache.

Examples
--------
>>> import symoro as sm
>>> fgm = sm.fast_dgm(sm.robots.load("planar2r"))
>>> f = fgm.compile(backend="c")                    # doctest: +SKIP
>>> out = f(L1=1.0, th1=0.0, th2=[0.0, 0.5])        # doctest: +SKIP
>>> out["T0_2_11"], out["T0_2_14"]                  # doctest: +SKIP
(array([1.        , 0.87758256]), 1.0)

(``T0_2_14 = L1*C1`` does not depend on ``th2``: a float, as from the NumPy backend.)  The
examples are not run as doctests: they would need a C compiler and write to the cache.
"""

from __future__ import annotations

import ctypes
import functools
import hashlib
import os
import shlex
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np
import sympy

from symoro.codegen import c
from symoro.runtime.values import MissingValueError

if TYPE_CHECKING:
    from symoro.core.model import Model

__all__ = ["CBatchModel", "compile_c", "CompilerNotFoundError", "CompilerError",
           "find_compiler", "cache_directory", "FLAGS"]

#: Compiler flags of the batch library (``-lm`` is added last, when linking).
FLAGS = ("-std=c99", "-O2", "-D_GNU_SOURCE", "-fPIC", "-shared")
_COMPILERS = ("cc", "gcc")
_LONG = np.dtype(ctypes.c_long)  # the C type of step[]: 32 bits on Windows, 64 elsewhere
# states per block of the batch loop, and the most doubles its output buffer holds (32 KiB)
_BLOCK, _BLOCK_VALUES = 32, 4096


class CompilerNotFoundError(RuntimeError):
    """No C compiler: ``$CC`` names a missing program, or neither ``cc`` nor ``gcc`` exists."""


class CompilerError(RuntimeError):
    """The C compiler ran and failed (its messages are in the text)."""


def find_compiler() -> tuple[str, ...]:
    """The compiler command: ``$CC`` (split like a shell word list) or ``cc``/``gcc``.

    Raises :class:`CompilerNotFoundError` when the program is not found.
    """
    given = os.environ.get("CC", "").strip()
    if given:
        words = shlex.split(given)
        program = shutil.which(words[0])
        if program is None:
            raise CompilerNotFoundError(
                f"$CC is {given!r}, but {words[0]!r} is not a program on this machine: set $CC "
                "to a C compiler or use Model.compile(backend='numpy')")
        return (program, *words[1:])
    for name in _COMPILERS:
        program = shutil.which(name)
        if program is not None:
            return (program,)
    raise CompilerNotFoundError(
        "no C compiler found (neither cc nor gcc on the PATH, $CC not set): install one, set "
        "$CC, or use Model.compile(backend='numpy')")


@functools.lru_cache(maxsize=8)
def _version(compiler: tuple[str, ...]) -> str:
    # part of the cache key: a library built by another compiler version is another entry
    try:
        done = subprocess.run([*compiler, "--version"], capture_output=True, text=True,
                              timeout=30)
    except OSError as error:
        raise CompilerNotFoundError(f"cannot run the C compiler {compiler[0]}: {error}") from None
    lines = done.stdout.strip().splitlines()
    return lines[0] if lines else "unknown version"


def cache_directory() -> Path:
    """``$XDG_CACHE_HOME/symoro`` (an absolute ``$XDG_CACHE_HOME`` only), else ``~/.cache``."""
    base = os.environ.get("XDG_CACHE_HOME", "")
    root = Path(base) if base and os.path.isabs(base) else Path.home() / ".cache"
    return root / "symoro"


def _depends(model: "Model") -> list[frozenset[int]]:
    """For each output, the indices in ``model.inputs`` of the inputs it depends on."""
    index = {s: k for k, s in enumerate(model.inputs)}
    needs: dict[sympy.Symbol, frozenset[int]] = {}
    for symbol, rhs in model.equations:
        found: set[int] = set()
        for s in rhs.free_symbols:
            found |= needs[s] if s in needs else {index[s]} if s in index else set()
        needs[symbol] = frozenset(found)
    return [needs.get(s, frozenset({index[s]} if s in index else ())) for s in model.outputs]


def _batch_loop(function: str, n_in: int, n_out: int) -> str:
    # the inputs of step 0 (parameters) are read once; per state only the others are.  The
    # outputs of a block of states are kept in y, then written output by output: a model
    # with many outputs (the 155 of an observation matrix) would otherwise write each state
    # to as many places n doubles apart, and spend most of its time on those scattered writes
    size_in, size_out = max(n_in, 1), max(n_out, 1)
    block = min(_BLOCK, max(1, _BLOCK_VALUES // size_out))
    return f"""
/* n states: input i of state k is in[i][k * step[i]], output j goes to out[j * n + k]. */
void {function}_batch(long n, const double *const *restrict in, const long *restrict step,
                  double *restrict out)
{{
   double x[{size_in}] = {{0.0}}, y[{block}][{size_out}];
   long vary[{size_in}], m = 0;
   for (long i = 0; i < {n_in}; ++i) {{
      x[i] = in[i][0];
      if (step[i] != 0)
         vary[m++] = i;
   }}
   for (long k0 = 0; k0 < n; k0 += {block}) {{
      long b = n - k0 < {block} ? n - k0 : {block};
      for (long k = 0; k < b; ++k) {{
         for (long t = 0; t < m; ++t)
            x[vary[t]] = in[vary[t]][(k0 + k) * step[vary[t]]];
         {function}(x, y[k]);
      }}
      for (long j = 0; j < {n_out}; ++j)
         for (long k = 0; k < b; ++k)
            out[j * n + k0 + k] = y[k][j];
   }}
}}
"""


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _write(path: Path, data: bytes) -> None:
    """``data`` into ``path`` through a temporary file of the same folder, then a rename."""
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=path.suffix)
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _verified(library: Path, record: Path) -> bytes | None:
    """The bytes of ``library`` if they hash to the digest written in ``record``, else None."""
    try:
        expected = record.read_text(encoding="ascii").strip()
        data = library.read_bytes()
    except (OSError, UnicodeDecodeError):
        return None
    return data if _digest(data) == expected else None


def _load(data: bytes, folder: Path) -> ctypes.CDLL:
    """The verified bytes loaded from a private copy, removed once mapped.

    Loading the cache file itself would let a later in-place write change code that runs,
    and the dynamic loader would hand back an earlier mapping of the same path instead of a
    rebuilt library: the copy is exactly what was hashed, and new for every load.
    """
    handle, private = tempfile.mkstemp(dir=folder, prefix=".tmp-load-", suffix=".so")
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
        return ctypes.CDLL(private)
    finally:
        try:
            os.unlink(private)
        except OSError:  # Windows keeps a loaded library's file: it stays a temporary file
            pass


def _build(source: str, compiler: Sequence[str], library: Path, record: Path) -> None:
    folder = library.parent
    c_file = folder / f"{library.stem}.c"
    _write(c_file, source.encode())  # kept next to the library, for readers
    handle, temporary = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=".so")
    os.close(handle)
    try:
        try:
            done = subprocess.run([*compiler, *FLAGS, str(c_file), "-o", temporary, "-lm"],
                                  capture_output=True, text=True)
        except OSError as error:  # e.g. an unpickled copy, on a machine without that compiler
            raise CompilerNotFoundError(f"cannot run the C compiler {compiler[0]}: "
                                        f"{error}") from None
        if done.returncode != 0:
            raise CompilerError(f"{compiler[0]} failed on {c_file} (exit {done.returncode}):\n"
                                f"{done.stderr.strip()}")
        data = Path(temporary).read_bytes()
        os.replace(temporary, library)
    finally:
        Path(temporary).unlink(missing_ok=True)
    _write(record, (_digest(data) + "\n").encode("ascii"))  # last: the entry is complete


def _library(source: str, compiler: Sequence[str]) -> tuple[Path, ctypes.CDLL]:
    """The library of ``source`` (from the cache, else built into it), verified and loaded."""
    folder = cache_directory()
    folder.mkdir(parents=True, exist_ok=True)
    key = _digest(source.encode())
    library, record = folder / f"{key}.so", folder / f"{key}.sha256"
    data = _verified(library, record)
    if data is None:
        _build(source, compiler, library, record)
        data = _verified(library, record)
        if data is None:  # another process replaced it meanwhile
            raise CompilerError(f"{library}: the library does not match its digest after "
                                "building it")
    return library, _load(data, folder)


class CBatchModel:
    """``f(**inputs) -> {output name: value}``: a model's C run over many states at once.

    Attributes
    ----------
    source : str
        The complete C source of the library (model, batch loop, compiler line).
    library : pathlib.Path
        The shared library in the cache, checked against its digest before it was loaded.
    inputs, outputs : tuple of str
        The names of the model's inputs (natural order) and outputs.
    arguments : dict
        Input name -> the key :meth:`call` takes it by: the name itself (the C function reads
        its inputs by position), so the mapping of
        :class:`~symoro.runtime.compiled.CompiledModel` works unchanged.
    """

    _dll: ctypes.CDLL | None
    _function: Any  # the ctypes function NAME_batch, None until loaded

    def __init__(self, model: "Model", compiler: Sequence[str] | None = None) -> None:
        compiler = tuple(compiler or find_compiler())
        self.__name__ = c.function_name(model)
        self.model_name = model.name
        self.inputs = tuple(s.name for s in model.inputs)
        self._computed = tuple(s.name for s in model.outputs)
        self.constants = {name: float(value) for name, value in model.constants}
        self.outputs = (*self._computed, *self.constants)
        self.arguments = {name: name for name in self.inputs}
        self._depends = _depends(model)
        self._offsets = _offsets(len(self.inputs))
        command = " ".join(shlex.quote(w) for w in (*compiler, *FLAGS, "-lm"))
        self.source = (f"/* symoro batch library, built with: {command}\n"
                       f" * ({_version(compiler).replace('*/', '* /')}) */\n"
                       f"{model.to_c()}"
                       f"{_batch_loop(self.__name__, len(self.inputs), len(self._computed))}")
        self._compiler = compiler
        self._open()

    def _open(self) -> None:
        # the handle is kept: the function below is only valid while the library is loaded
        self.library, self._dll = _library(self.source, self._compiler)
        self._function = getattr(self._dll, f"{self.__name__}_batch")
        self._function.restype = None
        self._function.argtypes = [ctypes.c_long, ctypes.c_void_p, ctypes.c_void_p,
                                   ctypes.c_void_p]

    def check(self, values: Mapping[str, Any]) -> None:
        """Raise :class:`~symoro.runtime.values.MissingValueError` naming absent inputs."""
        missing = [name for name in self.inputs if name not in values]
        if missing:  # the message of CompiledModel.check
            raise MissingValueError(f"{self.model_name}: missing input value(s): "
                                    f"{', '.join(missing)}")

    def __call__(self, **values: Any) -> dict[str, Any]:
        self.check(values)
        return self.call(values)

    def call(self, arguments: Mapping[str, Any]) -> dict[str, Any]:
        """The batch function on values by argument name (:attr:`arguments`), unchecked."""
        count = len(self.inputs)
        # scalars go into one buffer; pointers[i] is the address of input i's first value
        scalars = np.zeros(max(count, 1))
        pointers = scalars.ctypes.data + self._offsets
        steps = np.zeros(max(count, 1), dtype=_LONG)
        arrays: dict[int, np.ndarray] = {}
        for i, name in enumerate(self.inputs):
            value = np.asarray(arguments[name], dtype=float)
            if value.ndim:
                arrays[i] = value
            else:
                scalars[i] = value
        shape = np.broadcast_shapes(*(a.shape for a in arrays.values()))
        n = int(np.prod(shape))
        kept = []  # the contiguous copies must live until the call returns
        for i, value in arrays.items():
            if n:  # no copy when the input already has the full shape, contiguous
                column = np.ascontiguousarray(np.broadcast_to(value, shape)).reshape(-1)
                kept.append(column)
                pointers[i], steps[i] = column.ctypes.data, 1
            # with no state at all, one run (zeros) still gives the outputs of scalars alone
        runs = max(n, 1)
        out = np.empty((len(self._computed), runs))
        if self._function is None:  # an unpickled copy: loaded on its first call
            self._open()
        assert self._function is not None
        self._function(runs, pointers.ctypes.data, steps.ctypes.data, out.ctypes.data)
        if not arrays:
            return {**dict(zip(self._computed, out[:, 0].tolist(), strict=True)),
                    **self.constants}
        varying = frozenset(arrays)
        rows = out[:, :n].reshape((len(self._computed), *shape))
        # the broadcast shape of each set of inputs, computed once per call (many outputs
        # share their set: with every input of the full shape, all share it)
        shapes: dict[frozenset[int], tuple[int, ...]] = {varying: shape}
        result: dict[str, Any] = {}
        for j, name in enumerate(self._computed):
            used = self._depends[j] & varying
            if not used:
                result[name] = float(out[j, 0])
                continue
            own = shapes.get(used)
            if own is None:
                own = shapes[used] = np.broadcast_shapes(*(arrays[i].shape for i in used))
            result[name] = _restricted(rows[j], own)
        result.update(self.constants)
        return result

    def __reduce__(self) -> tuple[Any, ...]:
        # a loaded library does not pickle: the copy is loaded (or built) again from the
        # source, through the same verified cache, when it is first called
        return (_from_source, (self.source, self.__name__, self.model_name, self.inputs,
                               self._computed, self._depends, self._compiler, self.constants))

    def __repr__(self) -> str:
        return (f"<CBatchModel {self.__name__}({', '.join(self.inputs)}) -> "
                f"{len(self.outputs)} outputs, {self.library.name}>")


def _offsets(count: int) -> np.ndarray:
    """Byte offsets of the values of a float64 buffer (the addresses of scalar inputs)."""
    return np.arange(max(count, 1), dtype=np.uintp) * np.uintp(8)


def _restricted(values: np.ndarray, shape: tuple[int, ...]) -> Any:
    """``values`` (the full broadcast shape) over the smaller broadcast ``shape`` only."""
    if values.shape == shape:
        return values
    lead = values.ndim - len(shape)
    index = (0,) * lead + tuple(slice(0, 1) if size == 1 else slice(None) for size in shape)
    return values[index]


def _from_source(source: str, name: str, model_name: str, inputs: tuple[str, ...],
                 outputs: tuple[str, ...], depends: list[frozenset[int]],
                 compiler: tuple[str, ...], constants: dict[str, float] | None = None
                 ) -> CBatchModel:
    self = CBatchModel.__new__(CBatchModel)
    self.source, self.__name__, self.model_name = source, name, model_name
    self.inputs, self._computed, self._depends = inputs, outputs, depends
    self.constants = dict(constants or {})
    self.outputs = (*outputs, *self.constants)
    self.arguments = {name: name for name in inputs}
    self._offsets = _offsets(len(inputs))
    self._compiler = compiler
    # loaded (or built) on the first call, not here: unpickling needs no compiler
    self.library = cache_directory() / f"{_digest(source.encode())}.so"
    self._dll = self._function = None
    return self


def compile_c(model: "Model") -> CBatchModel:
    """Build (or load from the cache) the C batch function of ``model``.

    Prefer :meth:`Model.compile(backend="c") <symoro.core.model.Model.compile>`, which keeps
    the result on the model.  Raises :class:`CompilerNotFoundError` without a C compiler and
    :class:`CompilerError` when compiling fails.
    """
    return CBatchModel(model)
