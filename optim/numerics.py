"""Elementary functions for formulas written once for numpy and CasADi.

Component and constraint formulas take a ``xp`` namespace so the same code
evaluates numbers ([`NUMPY`][optim.numerics.NUMPY], the default) or builds CasADi
expressions ([`casadi_namespace`][optim.solvers.multistart.casadi_namespace]; CasADi is
imported only in [`optim.solvers.multistart`][optim.solvers.multistart]).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

__all__ = ["NUMPY"]

#: numpy elementary functions.
NUMPY = SimpleNamespace(
    sin=np.sin, cos=np.cos, tan=np.tan, acos=np.arccos, asin=np.arcsin, sqrt=np.sqrt, cbrt=np.cbrt
)
