"""Whole ``tampkit`` processes timed, as a user starts them, beside an older checkout.

Times ``tampkit +robot=kuka +scene=tray_a scene.cups=1`` (issue 8's figure, to set
beside PDDLStream's 1.0 to 1.4 s) with the default outputs and with pictures and
animation off, each with a cold robot-model cache (a fresh ``TAMPKIT_CACHE_DIR``)
and a warm one. With ``--base DIR`` (a checkout of older code, e.g. made with
``git worktree add /tmp/base COMMIT``) it runs that code the same way, in the
same venv, alternating with the runs of this checkout (or ``--code DIR``) so
both see the same machine load. Each checkout is put on ``PYTHONPATH`` through
a directory of links named as the installed packages are (``tampkit``,
``tampkit_conf``, ...), and the imports are checked to resolve there. Per
variant it prints the medians of the wall time, the CPU time (user + system of
the process and of the processes it waited for, such as the planner's worker)
and the run's own ``times.total``. The last line is JSON. On a busy machine the
CPU time is the steadier figure.

    python benchmarks/bench_startup.py [--repeats 5] [--code .] [--base /tmp/base] [--robot kuka]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

CONSOLE_SCRIPT = "import tampkit.cli as cli; getattr(cli, 'console_main', cli.main)()"
"""What the ``tampkit`` script runs (older checkouts have only ``main``)."""

PACKAGES = {"tampkit": "tampkit", "tampkit_conf": "conf", "tampkit_robots": "robots", "tampkit_plugins": "plugins"}
"""Each importable package and the checkout directory it is installed from (see pyproject.toml)."""

PICTURES_OFF = ("output.pictures=false", "output.animation=false")


@dataclass(frozen=True)
class Variant:
    """One way of starting tampkit: which code, which outputs, which cache."""

    code: str
    outputs: str
    cache: str

    @property
    def label(self) -> str:
        """The variant as a row label."""
        return f"{self.code:5} {self.outputs:12} {self.cache:4}"


@dataclass
class Timings:
    """The measurements of every process of one variant."""

    wall: list[float]
    cpu: list[float]
    run: list[float]


def package_links(checkout: Path, directory: Path) -> Path:
    """A directory of links that makes ``checkout`` importable as the installed packages,
    checked by importing them from a fresh interpreter."""
    directory.mkdir(parents=True)
    for package, source in PACKAGES.items():
        (directory / package).symlink_to(checkout.resolve() / source, target_is_directory=True)
    probe = "import importlib, sys; print(*(importlib.import_module(p).__path__[0] for p in sys.argv[1:]))"
    found = subprocess.run(
        [sys.executable, "-c", probe, *PACKAGES],
        cwd=directory,
        env={**os.environ, "PYTHONPATH": str(directory)},
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    wrong = [path for path in found if not Path(path).resolve().is_relative_to(checkout.resolve())]
    if wrong:
        sys.exit(f"bench_startup: the packages resolve to {wrong}, not to {checkout}")
    return directory


def run_once(
    python_path: Path, cache: Path, robot: str, outputs: tuple[str, ...], workdir: Path
) -> tuple[float, float, float]:
    """Wall seconds, CPU seconds and the run's ``times.total`` of one whole process."""
    command = [sys.executable, "-c", CONSOLE_SCRIPT, f"+robot={robot}", "+scene=tray_a"]
    command += ["scene.cups=1", *outputs, f"hydra.run.dir={workdir}"]
    env = {**os.environ, "PYTHONPATH": str(python_path), "TAMPKIT_CACHE_DIR": str(cache)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    finished = subprocess.run(command, cwd=workdir.parent, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if finished.returncode != 0:
        sys.exit(f"bench_startup: {' '.join(command)} failed:\n{finished.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    total = json.loads((workdir / "result.json").read_text())["times"]["total"]
    return wall, cpu, float(total)


def main() -> None:
    """Time whole processes of each variant, alternating, and print their medians, the last line as JSON."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="processes per variant")
    parser.add_argument(
        "--code", type=Path, default=Path(__file__).resolve().parent.parent, help="the checkout to time"
    )
    parser.add_argument("--base", type=Path, help="a checkout of the code to compare with")
    parser.add_argument("--robot", default="kuka")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as scratch:
        root = Path(scratch)
        paths = {"this": package_links(args.code, root / "links-this")}
        if args.base is not None:
            paths["base"] = package_links(args.base, root / "links-base")
        warm = root / "warm-cache"
        run_once(paths["this"], warm, args.robot, PICTURES_OFF, root / "prime")
        variants = [
            Variant(code, outputs, cache)
            for code in paths
            for outputs in ("defaults", "pictures-off")
            for cache in (("cold", "warm") if code == "this" else ("-",))
        ]
        timings = {variant: Timings([], [], []) for variant in variants}
        for repeat in range(args.repeats):
            for number, variant in enumerate(variants):
                cache = warm if variant.cache == "warm" else root / f"cold-{repeat}-{number}"
                outputs = PICTURES_OFF if variant.outputs == "pictures-off" else ()
                workdir = root / f"run-{repeat}-{number}"
                wall, cpu, total = run_once(paths[variant.code], cache, args.robot, outputs, workdir)
                timings[variant].wall.append(wall)
                timings[variant].cpu.append(cpu)
                timings[variant].run.append(total)
            print(f"round {repeat + 1}/{args.repeats} done", file=sys.stderr, flush=True)

    print(f"whole tampkit process, +robot={args.robot} +scene=tray_a scene.cups=1, medians of {args.repeats}")
    print(f"{'code  outputs      cache':26} {'wall s':>7} {'cpu s':>7} {'run s':>7}")
    rows = []
    for variant, measured in timings.items():
        wall, cpu, run = (statistics.median(values) for values in (measured.wall, measured.cpu, measured.run))
        print(f"{variant.label:26} {wall:7.2f} {cpu:7.2f} {run:7.2f}")
        rows.append({**vars(variant), "wall_s": round(wall, 3), "cpu_s": round(cpu, 3), "run_s": round(run, 3)})
    print(json.dumps({"robot": args.robot, "repeats": args.repeats, "variants": rows}))


if __name__ == "__main__":
    main()
