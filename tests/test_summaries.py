"""What the summaries and messages tell a newcomer: units on every number, one convention for
relative errors (``% of peak``), the summary with ``--output`` too, the case a file or a CSV is
of, and the nearest valid name where a name is wrong (issue 28)."""
import csv
import json
import shutil
import tempfile
import tracemalloc
from pathlib import Path

import pytest

from ancf_models.cli import main
from ancf_models.problems.cases import Tolerance
from ancf_models.reports.score import read_history
from ancf_models.reports.validation import format_accuracy, format_table
from ancf_models.result import of_peak, percent, statement
from ancf_models.studies.validate import Accuracy, Row
from messages import assert_names

FOUR_BAR = Path(__file__).resolve().parent.parent / "examples" / "four_bar.toml"


def _errors(relative=0.099):
    return {"source": "the converged solution of pendulum", "case": "pendulum",
            "outputs": {"angle": {"error": 4.2e-4, "relative": 1.3e-4, "bar": 1.1e-6, "time": 0.9},
                        "tip_deflection": {"error": 5.0e-4, "relative": relative, "bar": 5.6e-6, "time": 0.95}}}


def test_a_relative_error_is_a_percentage_of_peak():
    assert percent(1.3e-4) == "0.013 %" and of_peak(0.099) == "9.9 % of peak"
    assert percent(float("inf")) == "n/a (peak 0)"


def test_the_accuracy_lines_give_each_error_in_its_unit_and_in_percent_of_peak():
    lines = statement(_errors(), {"angle": "rad", "tip_deflection": "m"})
    angle = next(line for line in lines if "angle" in line)
    assert "4.20e-04 rad" in angle and "0.013 % of peak" in angle and "1.1e-06 rad" in angle
    tip = next(line for line in lines if "tip_deflection" in line)
    assert "5.00e-04 m" in tip and "9.9 % of peak" in tip and "OFF BY" not in tip
    assert "OFF BY MORE THAN 10 % OF PEAK" in statement(_errors(relative=0.2), {})[-1]


def test_run_output_prints_the_summary_and_quiet_silences_it(in_tmp, capsys):
    assert main(["run", "pendulum", "--t-end", "0.01", "--output", "p.csv"]) == 0
    out = capsys.readouterr().out
    assert "time 0 .. 0.01 s, 11 samples" in out                   # the span in seconds
    assert "accuracy, against the converged solution of pendulum" in out and "% of peak" in out
    assert " rad (" in out and out.rstrip().endswith("wrote p.csv and its record p.csv.json")
    assert main(["run", "pendulum", "--t-end", "0.01", "--output", "q.csv", "--quiet"]) == 0
    assert capsys.readouterr().out.splitlines() == ["wrote q.csv and its record q.csv.json"]


def test_a_file_of_a_shipped_cases_mechanism_gets_that_cases_accuracy(in_tmp, capsys):
    """``examples/four_bar.toml`` is the four-bar case's mechanism: its run is compared with the
    shipped converged solution, wherever the file is."""
    shutil.copy(FOUR_BAR, in_tmp / "mine.toml")
    assert main(["run", "mine.toml", "--t-end", "0.01", "--output", "f.csv"]) == 0
    out = capsys.readouterr().out
    assert "against the converged solution of four-bar" in out and "accuracy not estimated" not in out
    assert "coupler_deflection" in out and "% of peak" in out
    assert json.loads((in_tmp / "f.csv.json").read_text())["case"] == "four-bar"
    assert main(["run", "mine.toml", "--t-end", "0.01", "--set", "beams.coupler.youngs_modulus=1e8"]) == 0
    assert "accuracy not estimated" in capsys.readouterr().out   # another problem: no converged solution


def test_score_takes_the_case_from_the_csvs_record(in_tmp, capsys):
    assert main(["run", "pendulum", "--t-end", "0.05", "--output", "pend.csv", "--quiet"]) == 0
    capsys.readouterr()
    assert main(["score", "pend.csv"]) == 0
    out = capsys.readouterr().out
    assert "against the converged solution of pendulum" in out
    angle = next(line for line in out.splitlines() if line.strip().startswith("angle"))
    assert angle.count("rad") == 2 and " %" in angle and " s " in angle
    shutil.copy(in_tmp / "pend.csv", in_tmp / "bare.csv")               # no record beside it
    assert main(["score", "bare.csv"]) == 2
    err = capsys.readouterr().err
    assert "bare.csv.json" in err and "--case" in err
    assert main(["score", "pend.csv", "--case", "slider-crank-eq45"]) == 2      # the record says pendulum
    err = capsys.readouterr().err
    assert_names(err, "--case", "slider-crank-eq45", "pend.csv.json", "pendulum")
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert main(["score", "pend.csv", "--case", "pendulum"]) == 0 and "note" not in capsys.readouterr().out


def _score_error(capsys, *argv) -> str:
    """The one line ``score`` writes on stderr, exiting with 2 (bad input), no traceback."""
    assert main(["score", *argv]) == 2
    out, err = capsys.readouterr()
    assert len(err.splitlines()) == 1 and err.startswith("error: "), err[-2000:]
    return err


def test_score_refuses_a_cell_longer_than_csv_s_limit_in_one_line(in_tmp, capsys):
    (in_tmp / "x.csv").write_text("time,angle\n0,0\n0.1," + "1" * (csv.field_size_limit() + 1) + "\n0.2,0\n")
    assert_names(_score_error(capsys, "x.csv", "--case", "pendulum"), "x.csv", "line 3", csv.field_size_limit())


def test_score_refuses_a_file_where_no_column_names_an_output(in_tmp, capsys):
    (in_tmp / "x.csv").write_text("time,foo,bar\n0,0,0\n0.1,0,0\n0.2,0,0\n")
    assert_names(_score_error(capsys, "x.csv", "--case", "pendulum"), "x.csv", "pendulum", "angle",
                 "tip_deflection", "foo")


def test_score_keeps_only_the_columns_it_scores():
    """The CSV is read row by row, keeping the scored columns: 5000 rows of 10 columns, one kept, peak
    memory a fraction of the file's size (all its rows as lists of strings took about 8 times it)."""
    rows = 5000
    path = Path(tempfile.mkdtemp()) / "wide.csv"
    path.write_text("time," + ",".join(f"c{i}" for i in range(9)) + "\n"
                    + "".join(f"{k * 1e-3:.6f}" + ",0.123456789" * 9 + "\n" for k in range(rows)))
    tracemalloc.start()
    times, outputs = read_history(path, keep={"c4"})
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert list(outputs) == ["c4"] and len(times) == rows and outputs["c4"][-1] == 0.123456789
    assert peak < path.stat().st_size / 2, (peak, path.stat().st_size)


def test_a_wrong_case_of_score_gets_the_nearest_name_not_advice_to_converge_it(in_tmp, capsys):
    (in_tmp / "x.csv").write_text("time,angle\n0,0\n0.1,0\n0.2,0\n")
    assert main(["score", "x.csv", "--case", "pendulm"]) == 2
    err = capsys.readouterr().err
    assert "'pendulum'" in err and "converge pendulm" not in err
    assert main(["converged", "pendulm"]) == 2
    assert "'pendulum'" in capsys.readouterr().err


@pytest.mark.parametrize("argv, words", [
    (["run", "pendulm"], ["NAME.toml", "did you mean 'pendulum'"]),
    (["run", "pendulum", "--set", "elemnts=4"], ["did you mean 'elements'"]),
    (["run", str(FOUR_BAR), "--set", "youngs_modulus=1e8"], ["beams.NAME.youngs_modulus", "crank", "coupler"]),
    (["run", str(FOUR_BAR), "--set", "t_end=2"], ["run.t_end"]),
])
def test_a_wrong_name_gets_the_nearest_one(capsys, argv, words):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and all(word in err for word in words), err


@pytest.mark.parametrize("argv", [["run", "pendulum", "--set", "elements=0"],
                                  ["run", str(FOUR_BAR), "--set", "beams.crank.elements=0"]])
def test_an_integer_field_is_shown_as_an_integer(capsys, argv):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.rstrip().endswith("got 0") and "0.0" not in err, err


def test_the_validate_tables_line_up_and_explain_their_entries():
    rows = [Row("pendulum", "exudyn", "angle", "rad", 2.46e-5, 3.14, Tolerance(absolute=5e-5)),
            Row("hub-beam", "ffr", "hub_rate", "rad/s", 1.7e-3, 1.2, Tolerance(absolute=3.5e-3)),
            Row("slider-crank-eq45-slider-mass", "exudyn", "rod_midpoint_deflection", "m", 1.41e-5, 3.8e-3,
                Tolerance(relative=0.008))]
    accuracy = [Accuracy("slider-crank-eq46", "reference", "crank_angle", "rad", 1e-4, 1.0, 7.0, 2.2e-4),
                Accuracy("hub-beam", "exudyn", "hub_rate", "rad/s", 7.7e-3, 1.0, 1.21, 2.6e-4),
                Accuracy("slider-crank-eq45-slider-mass", "ffr", "slider_x", "m", 5.5e-5, 1.0, 0.45, 5.4e-8)]
    for text, n, columns in ((format_table(rows), len(rows), ("engine", "output", "unit", "tolerance", "result")),
                             (format_accuracy(accuracy), len(accuracy), ("engine", "output", "unit"))):
        lines = text.splitlines()
        head = next(i for i, line in enumerate(lines) if line.startswith("benchmark"))
        body = lines[head + 2:head + 2 + n]
        for column in columns:                           # every left-aligned column starts at its heading
            at = lines[head].index(column)
            assert all(line[at - 2:at] == "  " and line[at] != " " for line in body), (column, body)
        ends = [len(line[:lines[head].index("of peak") + len("of peak")]) for line in body]
        assert all(line[:end].endswith("%") for line, end in zip(body, ends)), body   # right-aligned, in %
        assert "of peak:" in text                          # the note under the table
    assert "<= 2.2e-04 rad" in format_accuracy(accuracy) and "<= BAR" in format_accuracy(accuracy)
