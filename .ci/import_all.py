"""Import every module of the installed optim and service packages.

Run by .ci/run with the clean wheel venv's python from a directory outside the
checkout, so the modules come from the installed wheel, not from the source
tree. Fails (exit 1) if a package resolves into the checkout, if a module
cannot be imported, or if there are suspiciously few modules.
"""

from __future__ import annotations

import importlib
import pkgutil
import sys
import traceback
from pathlib import Path

CHECKOUT = Path(sys.argv[1]).resolve() if len(sys.argv) > 1 else None


def main() -> int:
    names: list[str] = []
    failed: list[str] = []
    for top in ("optim", "service"):
        package = importlib.import_module(top)
        where = Path(package.__file__ or "").resolve()
        if CHECKOUT is not None and CHECKOUT in where.parents:
            print(f"{top} was imported from the checkout ({where}), not the wheel")
            return 1
        names.append(top)
        for info in pkgutil.walk_packages(package.__path__, top + "."):
            if info.name.rsplit(".", 1)[-1] != "__main__":  # running it is the CLI
                names.append(info.name)
    for name in names:
        try:
            importlib.import_module(name)
        except Exception:
            failed.append(name)
            traceback.print_exc()
    if failed:
        print(f"{len(failed)} of {len(names)} modules failed to import: {', '.join(failed)}")
        return 1
    if len(names) < 40:
        print(f"only {len(names)} modules found in the installed wheel")
        return 1
    # package data: the spec's recorded response examples ship with the wheel
    from service.api import examples

    if not examples.load():
        print(f"the wheel has no recorded response examples ({examples.FILE})")
        return 1
    # the offline API docs' Swagger UI and Redoc files come with the installed dependency
    from service.api.routes import docs

    absent = [name for name in docs.ASSETS if not (docs.ASSETS_DIR / name).is_file()]
    if absent:
        print(f"the installed docs assets lack {', '.join(absent)} (in {docs.ASSETS_DIR})")
        return 1
    print(f"imported all {len(names)} modules of optim and service from the installed wheel")
    return 0


if __name__ == "__main__":
    sys.exit(main())
