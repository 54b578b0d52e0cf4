"""Studies: each a plan -> measure -> analyse pipeline that returns plain data.

- :mod:`.sweeps`: running many cases through an Executor (a process pool or a cluster);
- :mod:`.validate`: the engines against each other on the named cases;
- :mod:`.convergence`: mesh convergence, the elastica, where the formulations part;
- :mod:`.stress`: where each engine stops working;
- :mod:`.bench`: run time against error for every engine and setting.

Their reports (text, tables, figures) are :mod:`ancf_models.reports`.
"""
