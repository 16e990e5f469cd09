"""The operations of the API: each converts its request schema, makes its ``optim``
call(s) and converts the result back.

The synchronous routes and the job workers run the same functions, so a job's
result is the body the synchronous operation would have returned. One module
per resource (``model``, ``doe``, ``optimise``, ``comfort``, ``study``,
``robust``, ``sweep``, ``figures``); ``common`` holds what they share; the
kinds of job are registered in :mod:`service.operations.registry`, whose
``run`` the workers call. Like every package face of seatopt this one imports
nothing, so importing one operation does not load the others.
"""
