"""Jobs: long operations persisted in a store, run by an executor, cancellable.

The package face re-exports nothing (import from the modules):

* :mod:`~service.jobs.store`: :class:`~service.jobs.store.JobRecord` (a stored
  job, every column), :class:`~service.jobs.store.JobHeader` (a listing's
  columns), the store interface :class:`~service.jobs.store.JobStore` with the
  SQL both stores share, the statuses (``FINAL``);
* :mod:`~service.jobs.sqlite_store` (one server, a WAL file) and
  :mod:`~service.jobs.pg_store` (replicas sharing PostgreSQL; ``open_store``
  picks one from ``SEATOPT_JOB_DB``);
* :mod:`~service.jobs.executor`: the :class:`~service.jobs.executor.Executor`
  and :class:`~service.jobs.executor.Handle` protocols and their
  :class:`~service.jobs.executor.Message`; implemented by
  :mod:`~service.jobs.local_executor` (worker processes) and
  :mod:`~service.jobs.dask_executor` (tasks on a Dask cluster, its workers
  readied by :mod:`~service.jobs.dask_preload`);
* :mod:`~service.jobs.manager`: :class:`~service.jobs.manager.JobManager`, the
  dispatcher between the two, which hands a job's ``plan`` to the executor.

Nothing here imports FastAPI.
"""
