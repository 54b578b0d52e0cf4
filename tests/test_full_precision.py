"""Files keep every bit: a CSV the package writes reads back as the same doubles, far from the
origin and for changes far below a value's size (issue: `%.12g` wrote 1e12 + 0.196 as 1e+12)."""
import csv

import numpy as np

from ancf_models.result import Result
from ancf_models.runtime.atomic import cell, csv_text


def _values():
    rng = np.random.default_rng(1)
    far = 1e12 + np.cumsum(rng.uniform(1e-3, 2e-3, 50))          # a body 1e12 m out, moving by 1-2 mm
    tiny = 1.0 + rng.uniform(-1e-15, 1e-15, 50)                    # changes of a few ulp
    return np.column_stack([np.linspace(0.0, 1.0, 50), far, tiny, rng.standard_normal(50) * 1e-300])


def test_every_cell_reads_back_as_the_same_double():
    table = _values()
    rows = list(csv.reader(csv_text(["t", "far", "tiny", "small"], table.tolist()).splitlines()))[1:]
    assert np.array_equal(np.array(rows, dtype=float), table)
    assert cell(float("nan")) == "" and cell(np.float32(0.1)) == repr(float(np.float32(0.1)))


def test_a_results_csv_keeps_every_bit(tmp_path):
    table = _values()
    result = Result(times=table[:, 0], outputs={"far": table[:, 1], "tiny": table[:, 2], "small": table[:, 3]},
                    units=dict.fromkeys(("far", "tiny", "small"), "m"), coordinates={}, engine="test", step=0.02,
                    steps=50, newton_iterations=0, solve_time=0.0)
    result.write_csv(tmp_path / "x.csv")
    back = np.loadtxt(tmp_path / "x.csv", delimiter=",", skiprows=1)
    assert np.array_equal(back, table)
    assert len(np.unique(back[:, 1])) == len(table)        # every step of the far body is there
