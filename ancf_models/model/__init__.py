"""The model description: what a planar mechanism of ANCF beams is, as checked data.

- :mod:`.mechanism`: beams, joints, loads, gravity and the mechanism itself;
- :mod:`.refs`: places on it (a node, a point along a beam);
- :mod:`.laws`: time laws of loads;
- :mod:`.outputs`: output definitions, evaluated from nodal coordinates;
- :mod:`.kinematics`: the element's shape functions (eq. 2);
- :mod:`.modes`: which natural modes are bending modes;
- :mod:`.checks`: input checks that raise BadInput naming the parameter;
- :mod:`.mechanism_files`: a mechanism saved to and loaded from a TOML file.

Nothing here imports a solver.
"""
