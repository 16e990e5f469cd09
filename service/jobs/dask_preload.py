"""The worker side of the Dask executor: a plugin that readies every worker.

:class:`Preload` runs once on each worker of the cluster, and on each worker that
joins later: it imports the operations and the modules the job kinds import
lazily, and loads the compiled kernels (from numba's cache, or compiling them).
A job's task then starts computing at once, as in a local worker forked from the
preloaded forkserver, instead of spending its first second or two importing,
before its first check of the cancel (measured: 1.6 s from a cold worker to
the robust comparison's first check). Imported only with ``dask[distributed]``.
"""

from __future__ import annotations

import asyncio

from distributed import WorkerPlugin

__all__ = ["Preload"]


def _preload() -> None:
    import optim.physics.compiled
    import optim.reports.study
    import optim.robust.comparison
    import optim.robust.pareto
    import optim.robust.sweep  # noqa: F401
    from service import problems  # noqa: F401
    from service.operations import registry  # noqa: F401

    optim.physics.compiled.warm()


class Preload(WorkerPlugin):
    """Import seatopt's operations and load the compiled kernels on a worker."""

    name = "seatopt-preload"

    async def setup(self, worker) -> None:
        # off the worker's event loop, which keeps answering the scheduler meanwhile
        await asyncio.get_running_loop().run_in_executor(None, _preload)
