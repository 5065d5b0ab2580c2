"""The key of a figure from its inputs, taken before it is drawn.

:func:`mdof.report.figures.figure` is given a name and a ``draw(lang)`` callable; the SVGs it
writes (each language, and the narrow arrangement of a figure wider than a phone) are a function
of what that callable runs and reads. :func:`inputs_key` digests those: the callable's code (its
bytecode, constants and names, nested code included; not its line numbers), the values it closes
over and its defaults, the globals its code names, recursively through every function it names
that is not a trusted module's, and around them the figure's name and stem, the context the
builder passes (the digest of the engine and the pinned requirements), the versions of Python and
of the trusted libraries, matplotlib's rcParams in force and the fonts it can choose from.
Captions are not in the SVGs and not in the key.

A value is keyed by pickling it (protocol 5; transforms by their canonical state,
:func:`mdof.draw.svg.canonical_transforms`). A function, wherever it sits in a value, is keyed
by its code and what it reads, never by its name, unless it belongs to a trusted module: ``mdof`` (its code is in the
engine digest), the pinned libraries in :data:`TRUSTED` and the standard library, named by
module and qualified name. A class is named the same way only if it is a trusted module's; a
class (or an instance of one) defined in a source, a module that is not trusted, a module that
reads the outside world (:data:`UNTRUSTED`), a code that names a way to read it (:data:`WORLD`),
or anything that does not pickle gives no key: the figure is drawn as before. A key is only as good as what it sees: a
draw that reads the mutable state of a trusted module that a source changed is not seen, which
is what the check mode (:data:`ENV_FIGURE_INPUTS` = ``check``) is for.

Pickles of the same values are the same bytes in another kernel (the kernels run with
``PYTHONHASHSEED=0``, so sets come out in one order; a model's caches keyed by ``id()`` are not
part of its state, :meth:`mdof.kinematics.Kinematics.__getstate__`): a key that came out
different would only cost a redraw.
"""
from __future__ import annotations

import builtins
import hashlib
import io
import pickle
import sys
import types
from typing import Any

#: The environment variable of the mode: unset (or ``on``) uses the key, ``off`` draws every
#: figure as before, ``check`` draws every figure it finds and fails the build if the drawn
#: files are not the stored ones.
ENV_FIGURE_INPUTS = "MDOF_FIGURE_INPUTS"

#: A file each figure call appends ``<stem> <name> hit|drawn|nokey|checked`` to (measuring a build).
ENV_FIGURE_INPUTS_LOG = "MDOF_FIGURE_INPUTS_LOG"

#: Version of the recipe of :func:`inputs_key`: raise it when what a key covers changes.
KEY_VERSION = 1

#: Top-level modules whose functions and classes are named, not keyed by their code: the
#: engine (in the builder's digest) and the libraries pinned in requirements.txt (their
#: versions are in the key too).
TRUSTED = ("mdof", "numpy", "scipy", "sympy", "matplotlib", "mpmath")

#: Modules of the standard library a draw must not name: they read the outside world (the
#: environment, the clock, chance), which no key sees.
UNTRUSTED = frozenset({"os", "sys", "random", "time", "datetime", "secrets", "uuid", "socket",
                       "subprocess", "io", "pathlib", "builtins", "importlib", "threading"})


class Unkeyable(Exception):
    """Something a figure's draw reads that no key can be taken of (the figure is drawn)."""


class _Ref:
    """Stands, in a key's pickle, for a function, class or module named rather than pickled."""

    def __init__(self, *what):
        self.what = what


def _top(module: str | None) -> str:
    return (module or "").partition(".")[0]


def _trusted_module(module: str | None) -> bool:
    top = _top(module)
    return top in TRUSTED or top in sys.stdlib_module_names and top not in UNTRUSTED


#: Names that read the outside world (a file, the environment, the clock, chance) through a
#: trusted module (``np.loadtxt``, ``os.environ``), or a scope by a name the code does not spell
#: (``globals()["x"]``, ``eval``): a function whose code names one is not keyed.
WORLD = frozenset({"random", "open", "loadtxt", "genfromtxt", "fromfile", "load", "imread", "read_text",
                   "read_bytes", "environ", "getenv", "now", "today", "urandom",
                   "globals", "locals", "vars", "eval", "exec", "__import__", "import_module"})


#: The fields of a model that only the pages show (its title and description, in every
#: language): no code outside ``mdof.report`` and ``mdof.cli`` reads them (a test reads the
#: engine's bytecode for it), so a figure's key leaves them out and an edit of a title draws none.
PAGE_WORDS = ("title", "description")


def _model_without_page_words(model):
    import copyreg

    state = model.__getstate__()
    return copyreg.__newobj__, (type(model),), {k: v for k, v in state.items() if k not in PAGE_WORDS}


def _named(obj) -> bool:
    """Whether ``obj`` is what its module's attribute of its qualified name holds (a function
    defined inside another, or a lambda, is not: it must be keyed by its code)."""
    module = sys.modules.get(getattr(obj, "__module__", None) or "")
    target: Any = module
    for part in (getattr(obj, "__qualname__", "") or "<>").split("."):
        target = getattr(target, part, None)
        if target is None:
            return False
    return target is obj


class _Keyer(pickle.Pickler):
    """A pickler of a figure's inputs: functions by their code and what they read, named
    modules, classes and functions only when trusted (:func:`_trusted_module`)."""

    def __init__(self, buffer):
        super().__init__(buffer, protocol=5)
        # No memo: a value shared by two places is written in each, so the bytes are those of the
        # values, not of which objects happen to be one (sympy's cache shares some in one run and
        # not in another). A cycle fails ("fast mode"), and gives no key.
        self.fast = True
        import copyreg

        from mdof.draw.svg import canonical_transforms
        from mdof.model import Model

        self.dispatch_table = {**copyreg.dispatch_table, **canonical_transforms(), Model: _model_without_page_words}
        self._functions: dict[int, int] = {}  # id -> its place among the functions being keyed

    def reducer_override(self, obj):
        if isinstance(obj, types.ModuleType):
            if not _trusted_module(obj.__name__):
                raise Unkeyable(f"module {obj.__name__}")
            return _Ref, ("module", obj.__name__, _version(obj.__name__))
        if isinstance(obj, types.FunctionType):
            if _trusted_module(obj.__module__) and _named(obj):
                return _Ref, ("function", obj.__module__, obj.__qualname__)
            return self._function(obj)
        if isinstance(obj, types.CodeType):
            return _Ref, ("code", *_code(obj))
        if isinstance(obj, type):
            if (obj.__module__ == "builtins" or _trusted_module(obj.__module__)) and _named(obj):
                return NotImplemented  # by reference, as pickle does
            if type(obj) in self.dispatch_table and _trusted_module(type(obj).__module__):
                return NotImplemented  # a class made at run time, by its trusted maker's reducer (sympy's Function("F"))
            raise Unkeyable(f"class {obj.__qualname__} of {obj.__module__}")
        if isinstance(obj, (types.BuiltinFunctionType, types.WrapperDescriptorType, types.MethodDescriptorType)):
            owner = getattr(obj, "__self__", None)
            if owner is None or isinstance(owner, types.ModuleType):
                module = getattr(obj, "__module__", None) or getattr(owner, "__name__", None)
                if getattr(builtins, obj.__name__, None) is obj and obj.__name__ not in WORLD | {"input"}:
                    return NotImplemented
                if module != "builtins" and _trusted_module(module):
                    return NotImplemented
                raise Unkeyable(f"built-in {obj!r}")
            return _Ref, ("bound", owner, obj.__name__)  # a method of a value: the value is keyed
        if isinstance(obj, types.MethodType):
            return _Ref, ("method", obj.__self__, obj.__func__)
        if isinstance(obj, (types.GeneratorType, types.FrameType, types.CoroutineType)):
            raise Unkeyable(type(obj).__name__)
        return NotImplemented

    def _function(self, f: types.FunctionType):
        if id(f) in self._functions:  # a function that names itself (recursion): its place
            return _Ref, ("again", self._functions[id(f)])
        self._functions[id(f)] = len(self._functions)
        names = _names(f.__code__)
        if names & WORLD:
            raise Unkeyable(f"{f.__qualname__} names {', '.join(sorted(names & WORLD))}")
        # The key leaves a model's page words out (PAGE_WORDS): a draw whose own code reads
        # them, by attribute or by a string (getattr(m, "title")), must not be keyed without them.
        spelled = names | {c for c in _strings(f.__code__)}
        if spelled & set(PAGE_WORDS):
            raise Unkeyable(f"{f.__qualname__} reads {', '.join(sorted(spelled & set(PAGE_WORDS)))}")
        scope = f.__globals__
        missing = object()
        read = {}
        for name in sorted(names):
            value = scope.get(name, missing)
            if value is missing:
                value = getattr(builtins, name, missing)
                if value is missing:
                    continue  # an attribute's name, or a name not defined (the draw fails)
                read[name] = _Ref("builtin", name) if value is getattr(builtins, name) else value
            else:
                read[name] = value
        cells = tuple(c.cell_contents if _filled(c) else _Ref("empty") for c in f.__closure__ or ())
        return _Ref, ("fn", f.__qualname__, f.__code__, f.__defaults__, f.__kwdefaults__, cells, read)


def _filled(cell) -> bool:
    try:
        cell.cell_contents
    except ValueError:
        return False
    return True


def _names(code: types.CodeType) -> set[str]:
    """The global (and attribute) names a code and the code nested in it use."""
    names = set(code.co_names)
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            names |= _names(const)
    return names


def _strings(code: types.CodeType) -> set[str]:
    """The string constants of a code and of the code nested in it."""
    out = {c for c in code.co_consts if isinstance(c, str)}
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            out |= _strings(const)
    return out


def _code(code: types.CodeType) -> tuple:
    """What a code object runs: its bytecode and what it names, not where it sits in its file
    (a line added above a figure keeps its key)."""
    consts = tuple(_Ref("code", *_code(c)) if isinstance(c, types.CodeType)
                   else _Ref("frozenset", *sorted(map(repr, c))) if isinstance(c, frozenset) else c
                   for c in code.co_consts)
    return (code.co_name, code.co_argcount, code.co_posonlyargcount, code.co_kwonlyargcount, code.co_flags,
            code.co_code, consts, code.co_names, code.co_varnames, code.co_freevars, code.co_cellvars,
            getattr(code, "co_exceptiontable", b""))


def _version(module: str) -> str:
    top = sys.modules.get(_top(module))
    return str(getattr(top, "__version__", ""))


def inputs_key(draw, name: str, stem: str, context: str = "") -> str | None:
    """The key of a figure's files from what ``draw`` runs and reads (module docstring), or
    ``None`` when something it reads cannot be keyed.

    >>> import numpy as np
    >>> def call(k):
    ...     y = np.array([0.0, k])
    ...     return lambda lang: y
    >>> inputs_key(call(1.0), "f", "s") == inputs_key(call(1.0), "f", "s")
    True
    >>> inputs_key(call(1.0), "f", "s") == inputs_key(call(2.0), "f", "s")
    False
    >>> import random
    >>> inputs_key(lambda lang: random, "f", "s") is None
    True
    """
    import matplotlib

    from mdof.draw.svg import _fonts

    buffer = io.BytesIO()
    try:
        _Keyer(buffer).dump(draw)
    except Exception:  # noqa: BLE001 - Unkeyable, or anything unpicklable: no key, the figure is drawn
        return None
    versions = " ".join(f"{top}={_version(top)}" for top in TRUSTED if top in sys.modules)
    digest = hashlib.sha256(f"mdof-figure-inputs {KEY_VERSION}\n{sys.version}\n{versions}\n{stem}\n{name}\n"
                            f"{context}\n{_fonts()}\n".encode())
    digest.update(repr(sorted(matplotlib.rcParams.items())).encode())
    digest.update(buffer.getvalue())
    return digest.hexdigest()[:32]
