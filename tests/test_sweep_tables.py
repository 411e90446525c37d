"""Table 3 sets each of our runs beside the paper's run with the same outcome."""

from tampkit.sweep import paper_time


def test_tray_f_runs_are_compared_with_the_papers_run_of_the_same_outcome():
    assert paper_time(("F", 4), "nested") == 270.08
    assert paper_time(("F", 4), "individual") == 110.85
    assert paper_time(("F", 4), "failed") == 528.60
    assert paper_time(("D", 4), "nested") == 246.26
    # an outcome the paper never had on that tray: its fastest run
    assert paper_time(("D", 4), "individual") == 246.26
    assert paper_time(("A", 1), "nested") == 6.01
    assert paper_time(("G", 1), "individual") is None
