"""Names kept for one release after a rename or a removal: the one way they warn.

A deprecated function still works and gives what the new name gives, with a
:class:`DeprecationWarning` that names the replacement (:func:`deprecated`); a deprecated module
attribute is served by the module's ``__getattr__`` (:func:`module_getattr`), so that it stays
out of ``__all__``, the API reference and ``dir()``.  Each one has a line under "Deprecated"
in CHANGELOG.md.

>>> import warnings
>>> def new(x):
...     return 2 * x
>>> old = deprecated(new, "old", "new(x)")
>>> with warnings.catch_warnings(record=True) as caught:
...     warnings.simplefilter("always")
...     old(3), str(caught[0].message)
(6, 'old is deprecated: use new(x); it goes in the next release')
"""

from __future__ import annotations

import functools
import warnings
from types import ModuleType
from typing import Any, Callable, Iterable, Mapping, TypeVar

__all__ = ["deprecated", "warn", "changing", "module_getattr", "moved", "keyword_only"]

F = TypeVar("F", bound=Callable[..., Any])


def warn(old: str, new: str, *, stacklevel: int = 3) -> None:
    """Warn that ``old`` is deprecated in favour of ``new``.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     warn("old_name", "new_name")
    >>> str(caught[0].message)
    'old_name is deprecated: use new_name; it goes in the next release'
    """
    warnings.warn(f"{old} is deprecated: use {new}; it goes in the next release",
                  DeprecationWarning, stacklevel=stacklevel)


def changing(what: str, now: str, then: str, keep: str, *, stacklevel: int = 3) -> None:
    """Announce a change of behaviour in the next release (a :class:`FutureWarning`, shown
    by default: the code keeps running but will give another result).

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     changing("f(x)", "rounds down", "will round up", "pass mode=")
    >>> caught[0].category.__name__, str(caught[0].message)
    ('FutureWarning', 'f(x) rounds down; in the next release it will round up: pass mode=')
    """
    warnings.warn(f"{what} {now}; in the next release it {then}: {keep}", FutureWarning,
                  stacklevel=stacklevel)


def deprecated(function: F, old: str, new: str) -> F:
    """``function`` under its old name ``old``: it warns, then calls ``function``.

    Examples
    --------
    >>> import warnings
    >>> old = deprecated(abs, "symoro.old_abs", "abs")
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     old(-2), caught[0].category.__name__
    (2, 'DeprecationWarning')
    """

    @functools.wraps(function)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        warn(old, new)
        return function(*args, **kwargs)

    wrapper.__name__ = wrapper.__qualname__ = old.rpartition(".")[2]
    wrapper.__doc__ = f"Deprecated: use {new}."
    return wrapper  # type: ignore[return-value]


def module_getattr(module: str, moved: Mapping[str, tuple[Callable[[], Any], str | None]],
                   ) -> Callable[[str], Any]:
    """A module ``__getattr__`` serving the deprecated names of ``moved``.

    ``moved[name] = (get, new)``: ``get()`` gives the object (imported when asked for), ``new``
    says what to use instead; None for a function of :func:`deprecated`, which warns when it
    is called (once, not also when it is looked up).

    Examples
    --------
    >>> import warnings
    >>> getter = module_getattr("mymodule", {"OLD": (lambda: 42, "mymodule.NEW")})
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     getter("OLD"), str(caught[0].message)
    (42, 'mymodule.OLD is deprecated: use mymodule.NEW; it goes in the next release')
    """

    def __getattr__(name: str) -> Any:
        if name in moved:
            get, new = moved[name]
            if new is not None:
                warn(f"{module}.{name}", new)
            return get()
        raise AttributeError(f"module {module!r} has no attribute {name!r}")

    __getattr__.deprecated = tuple(moved)  # type: ignore[attr-defined]  # for the tests
    return __getattr__


def moved(module: str, names: Mapping[ModuleType, Iterable[str]]) -> Callable[[str], Any]:
    """The ``__getattr__`` of a module whose names moved: ``names[new_module]`` lists those
    now in ``new_module``; each warns, naming its new place, when it is looked up.

    Examples
    --------
    >>> import math, warnings
    >>> getter = moved("mymodule", {math: ["pi"]})
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     round(getter("pi"), 2), str(caught[0].message)
    (3.14, 'mymodule.pi is deprecated: use math.pi; it goes in the next release')
    """
    return module_getattr(module, {
        name: (functools.partial(getattr, new, name), f"{new.__name__}.{name}")
        for new, listed in names.items() for name in listed})


def keyword_only(*names: str) -> Callable[[F], F]:
    """Accept, with a warning, ``names`` passed by position after the first argument.

    For a function whose options became keyword-only (``dim(robot, False)`` is now
    ``dim(robot, base=False)``): the decorated function declares them after ``*``.

    Examples
    --------
    >>> @keyword_only("base")
    ... def model(robot, *, base=True):
    ...     return robot, base
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     model("rx90", False), len(caught)
    (('rx90', False), 1)
    >>> model("rx90", base=False)
    ('rx90', False)
    """

    def decorate(function: F) -> F:
        @functools.wraps(function)
        def wrapper(first: Any, *args: Any, **kwargs: Any) -> Any:
            if args:
                if len(args) > len(names):
                    raise TypeError(f"{function.__name__}() takes at most {len(names) + 1} "
                                    f"positional arguments ({len(args) + 1} given)")
                given = names[:len(args)]
                clash = set(given) & set(kwargs)
                if clash:
                    raise TypeError(f"{function.__name__}() got multiple values for "
                                    f"{sorted(clash)[0]!r}")
                warn(f"{function.__name__}(robot, {', '.join(map(repr, args))}) by position",
                     f"{function.__name__}(robot, "
                     + ", ".join(f"{k}={v!r}" for k, v in zip(given, args, strict=True)) + ")")
                kwargs.update(zip(given, args, strict=True))
            return function(first, **kwargs)

        return wrapper  # type: ignore[return-value]

    return decorate
