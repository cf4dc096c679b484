"""SymPy derivation of the Gaurav–Banik–Sharma–Dutt (2021) model.

Each notebook is a percent-format module (``# %%`` cells) that reads top to bottom like one
chapter of the paper and asserts every identity it claims: ``geometry`` (§2.3), ``gravity``
(§2.2, §3.1–3.2), ``statics`` (§2.5, §3.2–3.3), ``closure`` (2.39), ``conservation`` (4.1)–(4.3)
with the flux Jacobian, ``at_rest`` ((4.4), the static deposit, the yield criterion (3.6)),
``variables`` (the solver's q₁ and m), ``mixture`` (5.6), ``kernels`` (the straight-line programs
the KT operator calls per face and cell), ``shallow_water`` (the plain shallow-water core) and the
manufactured solutions ``mms`` and ``mixture_mms``. ``python -m derivation.build`` turns the
expressions each notebook exports (its ``EXPORTS`` list) into the NumPy module of the same name,
``regolith_ref/_generated/<notebook>.py`` (the manufactured solutions, which only tests and
reports use, ``verification/_generated/<notebook>.py``). ``algebra``, ``program`` and
``special`` are the notebooks' tools, not chapters.
"""
