"""The sweep's tables: Table 3 sets each of our runs beside the paper's run with the
same outcome; jobs differing only in a setting the sweep varies stay apart; a run
that failed has no speed-up; the sweep's last line names the tables written.

Sweeps are built as Hydra leaves them: one directory per job with ``.hydra/``
(``overrides.yaml`` and ``config.yaml``) and the job's ``result.json``."""

import csv
import json
from pathlib import Path

from omegaconf import OmegaConf

from tampkit.sweep import SweepSummary, paper_time, summarise

STANDARD = ["output.pictures=false", "output.animation=false"]


def make_job(
    sweep: Path,
    number: int,
    overrides: list[str],
    *,
    scene: str = "tray_d",
    cups: int = 4,
    solved: bool = True,
    limits: tuple[int, int] = (3, 4),
    seed: int = 0,
) -> None:
    """Write job ``number`` of ``sweep``: its Hydra files (backtracking ``limits``,
    geometric and symbolic) and a result on ``scene`` with ``cups`` cups, solved
    with every cup on the tray or failed in geometry after 0.6 s."""
    job = sweep / str(number)
    (job / ".hydra").mkdir(parents=True)
    OmegaConf.save(OmegaConf.create(overrides), job / ".hydra" / "overrides.yaml")
    config = {"seed": seed, "backtrack": {"geometric": limits[0], "symbolic": limits[1]}, "budget": {"seconds": 600}}
    OmegaConf.save(OmegaConf.create(config), job / ".hydra" / "config.yaml")
    names = [f"cup{i + 1}" for i in range(cups)]
    states = [[f"(above {name} tray)" for name in names]]
    times = {"symbolic": 0.05, "geometry": 0.4, "motion": 0.05 * solved, "simulation": 0.2 * solved}
    result = {
        "status": "solved" if solved else "no_plan",
        "scene": scene,
        "robot": "kuka",
        "seed": seed,
        "objects": {"table": "table", "tray": "tray", **dict.fromkeys(names, "cup")},
        "plan": {"actions": ["(pick cup1)"] * 2 * cups, "states": states},
        "backtracks": {"geometric": 0, "symbolic": 0},
        "times": {**times, "total": 0.6 + 0.25 * solved},
        "failures": [] if solved else [{"stage": "geometry", "reason": "no_geometry"}],
    }
    (job / "result.json").write_text(json.dumps(result))


def read(sweep: Path, table: str) -> list[dict[str, str]]:
    with (sweep / f"{table}.csv").open() as stream:
        return list(csv.DictReader(stream))


def backtracking_sweep(sweep: Path) -> None:
    """Tray D with four cups over geometric limits 0 and 3 and symbolic limits 0 and 1."""
    for number, (geometric, symbolic) in enumerate([(0, 0), (0, 1), (3, 0), (3, 1)]):
        limits = [f"backtrack.geometric={geometric}", f"backtrack.symbolic={symbolic}"]
        overrides = ["+robot=kuka", "+scene=tray_d", "scene.cups=4", *limits, *STANDARD]
        make_job(sweep, number, overrides, solved=symbolic > 0, limits=(geometric, symbolic))


def test_tray_f_runs_are_compared_with_the_papers_run_of_the_same_outcome():
    assert paper_time(("F", 4), "nested") == 270.08
    assert paper_time(("F", 4), "individual") == 110.85
    assert paper_time(("F", 4), "failed") == 528.60
    assert paper_time(("D", 4), "nested") == 246.26
    # an outcome the paper never had on that tray: its fastest run
    assert paper_time(("D", 4), "individual") == 246.26
    assert paper_time(("A", 1), "nested") == 6.01
    assert paper_time(("G", 1), "individual") is None


def test_jobs_differing_only_in_their_backtracking_limits_are_told_apart(tmp_path):
    backtracking_sweep(tmp_path)
    summarise(tmp_path)
    for table in ("summary", "table3", "table4"):
        rows = read(tmp_path, table)
        limits = [(row["geometric_limit"], row["symbolic_limit"]) for row in rows]
        assert limits == [("0", "0"), ("0", "1"), ("3", "0"), ("3", "1")], table
    header = (tmp_path / "table3.md").read_text().splitlines()[0]
    assert "| seed | geometric_limit | symbolic_limit | geometric_backtracks |" in header


def test_a_standard_sweep_has_no_setting_columns_but_one_set_or_varied(tmp_path):
    standard, limit_set, varied = tmp_path / "standard", tmp_path / "limit_set", tmp_path / "varied"
    for number, (scene, cups) in enumerate([("tray_a", 1), ("tray_a", 2), ("tray_b", 1)]):
        overrides = ["+robot=kuka", f"+scene={scene}", f"scene.cups={cups}"]
        make_job(standard, number, [*overrides, *STANDARD, "budget.seconds=60"], scene=scene, cups=cups)
        make_job(limit_set, number, [*overrides, "backtrack.geometric=3"], scene=scene, cups=cups)
        make_job(varied, number, [*overrides, f"++optimiser.params.restarts={number % 2}"], scene=scene, cups=cups)
    for sweep in (standard, limit_set, varied):
        summarise(sweep)
    assert list(read(standard, "table3")[0])[:5] == ["robot", "tray", "cups", "seed", "geometric_backtracks"]
    assert "budget.seconds" not in read(standard, "summary")[0]
    # a limit that the sweep sets is shown even though every job has the same
    assert [row["geometric_limit"] for row in read(limit_set, "table4")] == ["3", "3", "3"]
    assert "symbolic_limit" not in read(limit_set, "table4")[0]
    # any other setting is shown where it differs between jobs
    assert [row["optimiser.params.restarts"] for row in read(varied, "table3")] == ["0", "1", "0"]


def test_seeds_and_cups_are_in_numeric_order(tmp_path):
    jobs = [(10, 1), (2, 1), (1, 10), (1, 2)]
    for number, (seed, cups) in enumerate(jobs):
        overrides = ["+robot=kuka", "+scene=tray_a", f"scene.cups={cups}", f"seed={seed}"]
        make_job(tmp_path, number, overrides, scene="tray_a", cups=cups, seed=seed)
    summarise(tmp_path)
    assert [(r["cups"], r["seed"]) for r in read(tmp_path, "table3")] == [
        ("1", "2"),
        ("1", "10"),
        ("2", "1"),
        ("10", "1"),
    ]


def test_a_run_that_found_no_plan_has_no_speedup(tmp_path):
    backtracking_sweep(tmp_path)
    summarise(tmp_path)
    table3 = read(tmp_path, "table3")
    assert [row["outcome"] for row in table3] == ["failed", "individual", "failed", "individual"]
    assert [row["speedup"] for row in table3] == ["", "289.7", "", "289.7"]
    assert [row["planning_speedup"] for row in table3] == ["", "378.9", "", "378.9"]
    assert [row["outcome"] for row in read(tmp_path, "table4")] == [row["outcome"] for row in table3]


def test_a_job_refused_as_bad_input_shows_the_cups_it_asked_for(tmp_path):
    make_job(tmp_path, 0, ["+robot=kuka", "+scene=tray_a", "scene.cups=5", *STANDARD], scene="tray_a", solved=False)
    result = json.loads((tmp_path / "0" / "result.json").read_text())
    refused = {"status": "error", "objects": {}, "plan": None, "failures": [{"stage": "setup", "reason": "bad_input"}]}
    (tmp_path / "0" / "result.json").write_text(json.dumps({**result, **refused}))
    summarise(tmp_path)
    [row] = read(tmp_path, "summary")
    assert (row["cups"], row["status"], row["reason"]) == ("5", "error", "setup: bad_input")


def test_a_job_whose_result_cannot_be_read_costs_only_its_own_row(tmp_path):
    backtracking_sweep(tmp_path)
    whole = (tmp_path / "1" / "result.json").read_text()
    (tmp_path / "1" / "result.json").write_text(whole[: len(whole) // 2])  # killed while writing
    summarise(tmp_path)
    rows = read(tmp_path, "summary")
    assert [row["status"] for row in rows] == ["no_plan", "missing", "no_plan", "solved"]
    assert rows[1]["reason"].startswith("its result.json cannot be read (JSONDecodeError")
    assert [row["outcome"] for row in read(tmp_path, "table3")] == ["failed", "failed", "individual"]  # the others


def test_a_job_whose_result_lacks_a_key_costs_only_its_own_row(tmp_path):
    backtracking_sweep(tmp_path)
    document = json.loads((tmp_path / "1" / "result.json").read_text())
    del document["times"]
    (tmp_path / "1" / "result.json").write_text(json.dumps(document))
    summarise(tmp_path)
    rows = read(tmp_path, "summary")
    assert [row["status"] for row in rows] == ["no_plan", "missing", "no_plan", "solved"]
    assert rows[1]["reason"] == "its result.json cannot be read (KeyError: 'times')"
    assert [row["outcome"] for row in read(tmp_path, "table3")] == ["failed", "failed", "individual"]


def test_table3_gives_the_papers_outcome_of_each_of_its_runs(tmp_path):
    make_job(tmp_path, 0, ["+robot=kuka", "+scene=tray_f", "scene.cups=4"], scene="tray_f")
    make_job(tmp_path, 1, ["+robot=kuka", "+scene=tray_a", "scene.cups=1"], scene="tray_a", cups=1)
    summarise(tmp_path)
    rows = {row["tray"]: row for row in read(tmp_path, "table3")}
    assert rows["F"]["paper_backtracks"] == "6,4 / 1,0 / 1,1"
    assert rows["F"]["paper_outcome"] == "failed / individual / nested"
    assert rows["A"]["paper_outcome"] == "individual"


def test_the_sweeps_last_line_names_the_tables_it_wrote(tmp_path, capsys):
    trays, saucer = tmp_path / "trays", tmp_path / "saucer"
    backtracking_sweep(trays)
    make_job(saucer, 0, ["+robot=kuka", "+scene=saucer"], scene="saucer", cups=1)
    for sweep in (trays, saucer):
        SweepSummary().on_multirun_end(OmegaConf.create({"hydra": {"sweep": {"dir": str(sweep)}}}))
    lines = capsys.readouterr().out.splitlines()
    tables = "summary, table3 (the paper's Table 3) and table4 (time per stage)"
    assert lines == [
        f"tampkit: 4 jobs: {tables}, as .md and .csv, in {trays}/",
        f"tampkit: 1 job: summary, as .md and .csv, in {saucer}/",
    ]
    assert {path.name for path in saucer.iterdir() if path.is_file()} == {"summary.md", "summary.csv"}
    assert {"table3.md", "table3.csv", "table4.md", "table4.csv"} <= {path.name for path in trays.iterdir()}


def test_the_overrides_column_shows_booleans_as_typed(tmp_path):
    make_job(
        tmp_path, 0, ["+robot=kuka", "+scene=tray_d", "scene.cups=4", "output.pictures=False", "output.animation=True"]
    )
    summarise(tmp_path)
    [row] = read(tmp_path, "summary")
    assert row["overrides"] == "+robot=kuka +scene=tray_d scene.cups=4 output.pictures=false output.animation=true"
