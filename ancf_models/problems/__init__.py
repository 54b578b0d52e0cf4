"""The problems: the paper's specifications, the named cases and their exact answers.

- :mod:`.paper`: ``Pendulum``, ``SliderCrank``, ``Cantilever`` with the paper's values;
- :mod:`.cases`: the one registry of named cases, end times and validation tolerances;
- :mod:`.exact`: the rigid pendulum, Euler-Bernoulli frequencies; :mod:`.elastica`: the elastica;
- :mod:`.fields`: changing a specification's fields by name (``--set``).
"""
