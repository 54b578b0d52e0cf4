"""Run-time support that plain runs, sweeps and the command line share; nothing here knows a
mechanism or an engine:

- :mod:`.interrupts`: SIGINT and SIGTERM recorded, not raised, while a sweep waits;
- :mod:`.progress`: one progress line on a terminal, drawn by a thread of its own;
- :mod:`.path_checks`: the file-system checks made before anything runs;
- :mod:`.atomic`: the one atomic writer of CSV, JSON, NPZ and PNG files;
- :mod:`.provenance`: a run's record (specification, settings, versions, the CSV's checksum);
- :mod:`.pools`: local process pools whose workers ignore Ctrl-C and die with their parent;
- :mod:`.journal`: the journal of a sweep's finished cases, for ``--resume``;
- :mod:`.cluster`: a sweep's executor on a dask cluster (``--scheduler``), dask imported only there;
- :mod:`.moved_modules`: the old names of modules that moved, with a deprecation warning.
"""
