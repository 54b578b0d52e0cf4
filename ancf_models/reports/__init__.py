"""Reports: what studies measured, as figures, tables and files.

- :mod:`.files`: the one atomic writer (CSV, JSON, PNG);
- :mod:`.figures`: time histories and comparisons of results;
- :mod:`.validation`, :mod:`.bench`, :mod:`.stress`: each study's text, tables and figures.
"""
