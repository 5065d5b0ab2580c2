"""mdof: equations of motion of planar lumped systems, derived twice and proven to agree.

The engine has one module per concept:

* the description — :mod:`mdof.model` (the data: :class:`Model`, bodies, points),
  :mod:`mdof.kinematics` (positions, time derivatives, the state of rest), :mod:`mdof.reader`
  (YAML or a mapping → :class:`Model`), :mod:`mdof.expression` (the whitelist expression reader),
  :mod:`mdof.errors`;
* what acts on the bodies — :mod:`mdof.joints` (one module per joint kind, found by its name),
  :mod:`mdof.elements` (springs, dampers), :mod:`mdof.loads` (forces, moments),
  :mod:`mdof.forces` (the :class:`~mdof.forces.Force` record of a free-body diagram);
* the routes — :mod:`mdof.routes` (their base and the ``EquationsOfMotion`` protocol),
  :mod:`mdof.fbd` (free-body diagrams, Newton–Euler), :mod:`mdof.lagrange` (Lagrange's
  equations);
* the checks — :mod:`mdof.compare` (their agreement), :mod:`mdof.printed` (printed versus
  derived), :mod:`mdof.numeric` (random points), :mod:`mdof.zero` (exact zero tests);
* the analysis — :mod:`mdof.linear` (linearisation, frequencies and modes, closed-form
  responses), :mod:`mdof.simulate` (time integration), :mod:`mdof.influence` (stiffness and
  flexibility influence coefficients); :mod:`mdof.cli` the command line.

:func:`derive` runs them all on one model. The names above and the submodules are imported
when first used (``import mdof`` alone imports none of SymPy, SciPy or matplotlib).

Example (paths from the project root)::

    >>> import mdof
    >>> d = mdof.derive("derivations/systems/sistema_1.yaml")
    >>> d.agreement.holds, d.nonlinear
    (True, False)
    >>> d.linear.M
    Matrix([
    [m, 0, 0],
    [0, m, 0],
    [0, 0, m]])
"""
from __future__ import annotations

import importlib
import importlib.util
import sys
import types
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .compare import Agreement
    from .fbd import FreeBodyMethod
    from .lagrange import LagrangeMethod
    from .linear import LinearSystem
    from .model import Model

__all__ = ["Derivation", "derive", "Model", "ModelError", "load_model", "model_from_dict",
           "FreeBodyMethod", "LagrangeMethod", "Agreement", "MethodsDisagree", "agree", "compare",
           "LinearSystem", "linearize"]

#: Where each name of :data:`__all__` that this module does not define lives. They are imported
#: on first use (PEP 562), as are the submodules (``mdof.linear``, ``mdof.draw`` …): ``import
#: mdof`` costs no SymPy, SciPy or matplotlib, so that a tool that only needs part of the package
#: (the report's builder finding that nothing changed, ``mdof.i18n``) does not wait a second for
#: them. ``from mdof import derive`` and ``mdof.linear.linearize`` work as before.
_LAZY = {
    "Model": "model", "ModelError": "model", "load_model": "model", "model_from_dict": "model",
    "FreeBodyMethod": "fbd", "LagrangeMethod": "lagrange",
    "Agreement": "compare", "MethodsDisagree": "compare", "agree": "compare", "compare": "compare",
    "LinearSystem": "linear", "linearize": "linear",
}


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    elif not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        value = importlib.import_module(f".{name}", __name__)  # a submodule, as if imported
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # once: the next lookup is an ordinary one
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


#: Names that are both a submodule and a name the package exports from it (``mdof.compare``, the
#: function, from ``mdof/compare.py``).
_SHADOWED = frozenset(name for name, module in _LAZY.items() if name == module)


class _Package(types.ModuleType):
    """The package ``mdof`` itself. Importing a submodule binds it as an attribute of its
    package, so once anything had imported ``mdof.compare`` (the module), ``from mdof import
    compare`` gave the module instead of the function, depending on which test ran first. The
    exported name keeps the function, as when it was imported eagerly; the module stays in
    ``sys.modules['mdof.compare']`` for ``from mdof.compare import …``."""

    def __setattr__(self, name, value):
        if name in _SHADOWED and isinstance(value, types.ModuleType):
            value = getattr(value, name)
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


@dataclass
class Derivation:
    """Everything the engine derives for one model."""
    model: Model
    fbd: FreeBodyMethod
    lagrange: LagrangeMethod
    agreement: Agreement
    linear: LinearSystem          # from the Lagrange route (symmetric M, C, K)
    linear_fbd: LinearSystem      # from the free-body route

    @property
    def nonlinear(self) -> bool:
        import sympy as sp

        lin = self.linear
        M, f = self.lagrange.mass_matrix, self.lagrange.forcing
        q, qd = self.model.q, self.model.qd
        linear_f = lin.F + (-(lin.K * sp.Matrix(q)) - lin.C * sp.Matrix(qd))
        return M != lin.M or any(sp.expand(f[i] - linear_f[i]) != 0 for i in range(len(q)))


def derive(source: str | Path | Model, exact: bool = True) -> Derivation:
    """Load (if needed), derive by both routes, compare and linearise.

    Raises :class:`ModelError` on bad input; the agreement is returned, not raised
    (``derivation.agreement.holds``).
    """
    from .linear import check_symmetric

    # The routes and the check through the package's names (mdof.FreeBodyMethod …), as when they
    # were imported eagerly: a test or a user that replaces one of them replaces it here too.
    package = sys.modules[__name__]
    Model = package.Model
    model = source if isinstance(source, Model) else package.load_model(source)
    fbd, lag = package.FreeBodyMethod(model), package.LagrangeMethod(model)
    lin = package.linearize(model, lag)
    check_symmetric(model, lin)
    agreement = package.compare(fbd, lag, exact=exact)
    return Derivation(model, fbd, lag, agreement, lin, package.linearize(model, fbd))
