"""One router per resource; each route is a thin call into :mod:`service.operations`.

The app (:func:`service.app.create_app`) includes them, in the order the spec lists
them.
"""
