"""Limits on the size of input, checked where the input is made: a model's classes, the run
settings, the mechanism files (docs/limits.md, "Input limits").

Each bounds what would otherwise exhaust memory or time before any solver could report a
failure (``elements = 1000000000``, ``step = 1e-300``, a 50 MB file, arrays nested 1000 deep).
"""
from __future__ import annotations

#: Elements in all the beams of a mechanism together.
MAX_ELEMENTS = 1000
#: Time steps of a dynamic run (t_end / step).
MAX_STEPS = 10_000_000
#: Samples a dynamic run reports (t_end / sample + 1).
MAX_SAMPLES = 1_000_000
#: Values a run reports in all (samples x nodes x 4 coordinates).
MAX_VALUES = 100_000_000
#: Load steps of a static solve.
MAX_LOAD_STEPS = 100_000
#: Breakpoints of a Piecewise law.
MAX_BREAKPOINTS = 1000
#: Characters of a name (a beam's, an output's).
MAX_NAME = 100
#: Bytes of a mechanism file.
MAX_FILE_BYTES = 1 << 20
#: Arrays and inline tables inside each other in a mechanism file (or a --set value).
MAX_NESTING = 16
#: The finest spacing of doubles a mechanism's coordinates may have, as a fraction of its shortest
#: element's length: farther from the origin (``|x|`` above about this fraction times the element
#: length over 2.2e-16), strains below it are lost to round-off in every engine.
POSITION_RESOLUTION = 1e-8
#: Places nearer than this fraction of a mechanism's longest beam (or than the rounding of doubles
#: there) are one place: the ends of a chord, the places a joint joins.
ONE_PLACE = 1e-9
