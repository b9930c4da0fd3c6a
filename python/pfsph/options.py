"""Command-line options that feed library parameters: the library's signatures hold the defaults.

An option that feeds a library parameter (``feeds="module:callable:parameter"``, the module under
``pfsph``) is declared with ``default=None`` and passed on only when given (:func:`given`), so that the
library's own default applies otherwise (PySPH's pattern); the help of ``pfsph`` shows that default,
read with :func:`inspect.signature` (:func:`library_default`).  The scene builders' options
(:mod:`pfsph.scene.options`) and the ``pfsph`` command (:mod:`pfsph.cli`) are declared with these.
"""

import importlib
import inspect


def library_default(feeds):
    """Default of the library parameter ``feeds``, ``"module:callable:parameter"`` (module under pfsph).

    Returns :data:`inspect.Parameter.empty` for a parameter without a default.
    """
    module, func, name = feeds.split(":")
    target = getattr(importlib.import_module(f".{module}", "pfsph"), func)
    parameters = inspect.signature(target).parameters
    if name not in parameters:
        raise TypeError(f"pfsph.{module}.{func} has no parameter {name!r} (an option of the pfsph command feeds it)")
    return parameters[name].default


def option(p, *flags, feeds, help, fill=False, **kwargs):
    """Add an option that feeds the library parameter ``feeds`` (``"module:callable:parameter"``).

    The option is declared with ``default=None``: a command passes it on only when given (:func:`given`),
    and the library's own default applies otherwise.  ``fill=True``: :func:`fill_library_defaults` puts the library's
    default in its place, for commands that pass every option on.
    """
    action = p.add_argument(*flags, default=None, help=help, **kwargs)
    action.feeds = feeds
    if fill:
        p.set_defaults(_fill=(p.get_default("_fill") or ()) + ((action.dest, feeds),))
    return action


def fill_library_defaults(args):
    """Put the library's default in place of every ``fill=True`` option the user left out."""
    for dest, feeds in getattr(args, "_fill", ()):
        if getattr(args, dest) is None:
            setattr(args, dest, library_default(feeds))


def given(args, *names, **renamed):
    """Keyword arguments of a library call from the options the user gave: ``name`` or ``parameter="dest"``."""
    pairs = {**{n: n for n in names}, **renamed}
    return {param: getattr(args, dest) for param, dest in pairs.items() if getattr(args, dest, None) is not None}
