"""The discrete-element cross-check of §6 on an unmodified LAMMPS (the optional extra ``.[dem]``).

``params`` (the ``[dem]`` scene table, validated like every scene key) → ``system`` (where the
grains start: the body lined by fixed grains, a uniform layer of flowing ones) → ``simulation``
(LAMMPS through its input commands and Python interface: contacts, the co-rotating field of
``_generated.particles``, shedding) → ``mapping`` (grains back to the continuum: H(ν), sides,
time to rest) → ``run`` (the driver ``regolith dem`` calls). ``heap`` is the heap test of §6.1.
"""
