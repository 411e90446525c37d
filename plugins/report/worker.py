"""The report worker: ``python -m tampkit_plugins.report.worker``.

It imports matplotlib at once, while the run that started it plans, then
draws each :class:`~tampkit_plugins.report.job.PicturesJob` pickled to its
standard input and answers each with one JSON line on its standard output:
the list of the job's failures (empty when every picture was written). It
ends when its standard input closes.
"""

from __future__ import annotations

import json
import os
import pickle
import sys

from tampkit_plugins.report.job import PicturesJob, failure
from tampkit_plugins.report.pictures import draw_plan


def draw_pictures(job: PicturesJob) -> list[str]:
    """Write ``job``'s pictures; a line saying why if that failed."""
    try:
        draw_plan(job.scene, job.plan, job.directory, job.heatmaps, job.robot)
    except Exception as error:  # whatever goes wrong drawing, the run's result stands
        return [failure("pictures", error)]
    return []


def main() -> None:
    """Serve jobs until standard input closes. The answers go to the standard
    output as it was at start; what anything else prints there goes to standard error."""
    answers = os.fdopen(os.dup(sys.stdout.fileno()), "w")
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())
    while True:
        try:
            job = pickle.load(sys.stdin.buffer)
        except EOFError:
            return
        answers.write(json.dumps(draw_pictures(job)) + "\n")
        answers.flush()


if __name__ == "__main__":
    main()
