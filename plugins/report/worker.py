"""The report worker: ``python -m tampkit_plugins.report.worker [OUTPUT ...]``.

It imports the drawing modules of the named outputs (``pictures``,
``animation``) at once, while the run that started it plans, then draws each
:class:`~tampkit_plugins.report.job.DrawJob` pickled to its standard input
and answers each with one JSON line on its standard output: the list of the
job's failures (empty when every file was written). It ends when its
standard input closes.
"""

from __future__ import annotations

import importlib
import json
import pickle
import sys

from tampkit_plugins.report.job import DRAWING_MODULES, draw


def main(outputs: list[str]) -> None:
    """Import what ``outputs`` draw with, then serve jobs until standard input closes."""
    for output in outputs:
        for module in DRAWING_MODULES[output]:
            importlib.import_module(module)
    while True:
        try:
            job = pickle.load(sys.stdin.buffer)
        except EOFError:
            return
        print(json.dumps(draw(job)), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
