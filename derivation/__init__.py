"""SymPy derivation of the Gaurav–Banik–Sharma–Dutt (2021) model.

Each module is a percent-format notebook (``# %%`` cells) that reads top to bottom like §2–§5
of the paper and asserts every identity it claims. ``python -m derivation.build`` turns the
expressions each notebook exports (its ``EXPORTS`` list) into the NumPy module
``regolith_ref/_generated/<notebook>.py`` of the same name.
"""
