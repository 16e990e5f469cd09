import time

import pytest
from fastapi.testclient import TestClient

from optim import TAGUCHI_RUN1, get_preset


@pytest.fixture(scope="session")
def calibrated():
    return get_preset("study-calibrated")


@pytest.fixture(scope="session")
def literature():
    return get_preset("literature")


@pytest.fixture(scope="session")
def run1_params(calibrated):
    return TAGUCHI_RUN1.parameters(calibrated)


# -- the shared job-manager set-up -------------------------------------------------------


def finished(job: dict) -> bool:
    """A job's JSON shows it finished (any final status)."""
    return job["status"] not in ("queued", "running")


class JobClient(TestClient):
    """A test client of an app with a job manager, with job helpers."""

    def submit(self, kind: str, request: dict) -> dict:
        """POST a job; its JSON (asserting the 202 and its Location)."""
        r = self.post("/v1/jobs", json={"kind": kind, "request": request})
        assert r.status_code == 202, r.text
        assert r.headers["location"] == f"/v1/jobs/{r.json()['id']}"
        return r.json()

    def wait(self, job_id: str, until=finished, polls: int = 3000) -> dict:
        """Poll a job (every 0.1 s, a generous deadline) until ``until(job)``."""
        for _ in range(polls):
            j = self.get(f"/v1/jobs/{job_id}").json()
            if until(j):
                return j
            time.sleep(0.1)
        raise AssertionError(f"job never reached the state: {j}")


@pytest.fixture(scope="session")
def job_app():
    """The job-manager set-up the job tests share: ``job_app(db, **settings)`` is a
    :class:`JobClient` (start it with ``with``: the lifespan opens the store and
    starts the dispatcher, leaving stops it) of an app whose jobs are in ``db`` (an
    SQLite path or a PostgreSQL URL), with one worker unless ``workers=`` says
    otherwise and any other :class:`~service.config.Settings` field."""
    from service.app import create_app
    from service.config import Settings

    def make(db, **settings) -> JobClient:
        settings.setdefault("workers", 1)
        return JobClient(create_app(Settings(job_db=str(db), **settings)))

    return make
