"""Services that an upper layer provides to a lower one: the one way down the layers.

The layers of symoro import downwards only (CONTRIBUTING.md, checked by import-linter).  A
:class:`~symoro.core.model.Model` still has ``to_c()``, ``compile()`` and ``_repr_html_()``,
although the printers and the runtime sit above the core: the upper layer *provides* each
service here when it is imported (``import symoro`` imports them all), and the lower one looks
it up when it is called.  A service is provided once, by one function; providing another
under the same name is an error, so two layers can never silently replace each other's.

>>> from symoro import services
>>> services.lookup("print.c").__module__
'symoro.codegen.c'
>>> services.lookup("no such service")
Traceback (most recent call last):
...
symoro.services.ServiceError: no layer provides 'no such service': import symoro first
"""

from __future__ import annotations

from typing import Any, Callable, TypeVar

__all__ = ["ServiceError", "provide", "lookup", "provided"]

F = TypeVar("F", bound=Callable[..., Any])

_SERVICES: dict[str, Callable[..., Any]] = {}


class ServiceError(LookupError):
    """A service looked up that no imported layer provides, or provided twice.

    Examples
    --------
    >>> try:
    ...     lookup("no such service")
    ... except ServiceError as error:
    ...     print(error)
    no layer provides 'no such service': import symoro first
    """


def provide(name: str) -> Callable[[F], F]:
    """Decorator: the function provides the service ``name`` (once, for the process).

    Examples
    --------
    >>> @provide("example.double")
    ... def double(x):
    ...     return 2 * x
    >>> lookup("example.double")(21)
    42
    """

    def register(function: F) -> F:
        known = _SERVICES.get(name)
        if known is not None and known is not function:
            raise ServiceError(f"service {name!r} is already provided by "
                               f"{known.__module__}.{known.__qualname__}")
        _SERVICES[name] = function
        return function

    return register


def lookup(name: str) -> Callable[..., Any]:
    """The function that provides ``name``; :class:`ServiceError` if no layer does.

    Examples
    --------
    >>> import symoro
    >>> lookup("print.latex").__module__
    'symoro.codegen.latex'
    """
    try:
        return _SERVICES[name]
    except KeyError:
        raise ServiceError(f"no layer provides {name!r}: import symoro first") from None


def provided() -> tuple[str, ...]:
    """The names of the services provided so far, sorted.

    Examples
    --------
    >>> import symoro
    >>> "compile.numpy" in provided()
    True
    """
    return tuple(sorted(_SERVICES))
