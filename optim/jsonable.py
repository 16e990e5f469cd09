"""Plain JSON values from results holding numpy numbers and arrays.

Used by [`optim.solvers.dispatch.result_dict()`][optim.solvers.dispatch.result_dict], the CLI's
``--json`` files
and the service's robust and Pareto responses.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["jsonable"]


def jsonable(v: Any) -> Any:
    """Numbers and containers as plain JSON values (NaN/inf -> None).

    Dict keys become strings, tuples and arrays lists, numpy scalars Python
    numbers; anything else is returned as it is.

    >>> jsonable({"x": np.array([1.5, np.nan]), 2: (np.int64(3), float("inf"))})
    {'x': [1.5, None], '2': [3, None]}
    """
    if isinstance(v, dict):
        return {str(k): jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [jsonable(x) for x in v]
    if isinstance(v, (np.floating, float)):
        return float(v) if np.isfinite(v) else None
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.ndarray):
        return jsonable(v.tolist())
    return v
