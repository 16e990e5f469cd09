"""One router per resource; each route is a thin call into :mod:`service.operations`."""

from service.api.routes import comfort, doe, figures, jobs, meta, model, optimise, robust

__all__ = ["ROUTERS"]

ROUTERS = [
    meta.router,
    model.router,
    doe.router,
    optimise.router,
    comfort.router,
    robust.router,
    jobs.router,
    figures.router,
]
