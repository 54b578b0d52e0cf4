"""Results of a run: sample times, named outputs and run metadata."""
from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from .reports.files import write_csv, write_json


@dataclass(eq=False)   # holds arrays: compared by identity
class Result:
    """Outputs of a dynamic run (``times`` in s) or a static solve (``times`` = load factors).

    outputs: output name -> NumPy array, one value per entry of ``times``
        (units as in :mod:`ancf_models.outputs`).
    units: output name -> unit string.
    coordinates: NodeRef -> absolute nodal coordinates ``[x, y, x', y']``, shape (n, 4).
    engine: engine name; step: time step (s, None for static); steps: steps
    taken; newton_iterations: Newton iterations in total; solve_time: wall
    time of the solver alone (s); info: engine-specific counters; run: how it
    was made (``function``, ``engine``, ``specification``, ``settings``, set by
    :func:`~ancf_models.simulate` and :func:`~ancf_models.solve_static`), which
    :meth:`write_csv` records beside the CSV.
    """

    times: np.ndarray
    outputs: dict
    units: dict
    coordinates: dict
    engine: str
    step: float | None
    steps: int
    newton_iterations: int
    solve_time: float
    time_label: str = "time"
    info: dict = field(default_factory=dict)
    run: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.outputs[name]

    def summary(self) -> str:
        """A few lines: run metadata, then each output's final, min and max value."""
        head = (f"engine {self.engine}: {self.steps} steps"
                + (f" of {self.step:g} s" if self.step else "")
                + f", {self.newton_iterations} Newton iterations, solver {self.solve_time:.3f} s")
        lines = [head, f"{self.time_label} {self.times[0]:g} .. {self.times[-1]:g}, {len(self.times)} samples"]
        for name, values in self.outputs.items():
            lines.append(f"  {name:<26} final {values[-1]: .6e}  min {values.min(): .6e}  "
                         f"max {values.max(): .6e}  {self.units[name]}")
        return "\n".join(lines)

    def write_csv(self, path) -> None:
        """Write a CSV (header ``time`` then the output names; one row per sample).

        Written to a temporary file in the same folder, then renamed, so a
        failed write leaves nothing half-done.  Beside it, ``<path>.json`` records
        the run (:func:`ancf_models.provenance.record`: specification, settings,
        engine, versions); the CSV itself holds only the table.
        """
        from .provenance import record

        names = list(self.outputs)
        table = np.column_stack([self.times] + [self.outputs[n] for n in names])
        write_csv(path, [self.time_label] + names, table.tolist())
        write_json(f"{os.fspath(path)}.json", record(self.run, os.path.basename(os.fspath(path))))
