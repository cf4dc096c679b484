"""reports/derivation.md (derivation.document): every export of every notebook build lists, with
its LaTeX and the paper's equation; each declared printed form; every assert of a notebook; the
errata entries whose proof cites it. (Freshness and byte-stability: tests/test_generated_fresh.py.)"""

import ast
import importlib
import pathlib
import re

import sympy as sp

from derivation import build, document

NOTEBOOKS = [n for names in build.TARGETS.values() for n in names]
TEXT = (build.ROOT / document.TARGET).read_text()


def _section(name):
    return TEXT.split(f"\n## {name}\n", 1)[1].split("\n## ", 1)[0]


def test_every_notebook_and_every_export_has_its_section():
    for name in NOTEBOOKS:
        section = _section(name)
        for export in importlib.import_module(f"derivation.{name}").EXPORTS:
            assert f"#### `{export[0]}(" in section, (name, export[0])


def test_each_declared_printed_form_is_printed_by_sympy_beside_its_equation_number():
    declared = 0
    for name in NOTEBOOKS:
        module = importlib.import_module(f"derivation.{name}")
        exports = {e[0] for e in module.EXPORTS}
        for export, equation, printed in getattr(module, "PAPER", ()):
            assert export in exports, (name, export)  # a table entry names a real export
            entry = _section(name).split(f"#### `{export}(", 1)[1].split("#### ", 1)[0]
            assert f"Paper: {equation}" in entry
            if printed is not None:
                assert sp.latex(printed) in entry
                declared += 1
    assert declared >= 12


def test_every_export_has_a_paper_entry_and_one_without_an_equation_says_why():
    """Each export stands beside the paper's equation, or "—" and a reason in parentheses (the
    solver's own construction, a manufactured field): then no printed form either."""
    for name in NOTEBOOKS:
        module = importlib.import_module(f"derivation.{name}")
        entries = {entry[0]: entry[1:] for entry in module.PAPER}
        for export in module.EXPORTS:
            equation, printed = entries[export[0]]  # KeyError: an export without an entry
            if equation.startswith("—"):
                assert printed is None and equation.startswith("— (") and equation.endswith(")"), (name, export[0])
            else:
                cited = document._EQUATION.search(equation) or re.match(r"§\d", equation)
                assert equation.startswith(("(", "§")) and cited, (name, export[0])


def test_a_derived_quantity_is_its_export_in_sympy_latex():
    from derivation import geometry

    assert f"$$\n{sp.latex(geometry.metric_g)}\n$$" in _section("geometry")


def test_every_assert_of_a_notebook_is_listed():
    for name in NOTEBOOKS:
        source = pathlib.Path(importlib.import_module(f"derivation.{name}").__file__).read_text()
        tree = ast.parse(source)
        functions = [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.Lambda))]
        top = [n for n in ast.walk(tree) if isinstance(n, ast.Assert)
               and not any(n in ast.walk(f) for f in functions)]
        section = _section(name)
        assert f"### Identities asserted ({len(top)})" in section
        for node in top:
            assert " ".join(ast.get_source_segment(source, node.test).split()) in section


def test_the_errata_appear_under_the_notebook_that_proves_them():
    assert "(3.9) The static band" in _section("statics") and "**Printed:**" in _section("statics")
    assert "(2.5) K[s], E[s]" in _section("gravity")


def test_every_notebook_is_in_jupytext_percent_format():
    """Jupyter (through jupytext) opens them as notebooks: a Markdown cell first (the title the
    document shows), then `# %%` code cells; no code before the first cell marker."""
    for name in NOTEBOOKS:
        lines = (build.ROOT / "derivation" / f"{name}.py").read_text().splitlines()
        assert lines[0] == "# %% [markdown]" and lines[1].startswith("# # "), name
        assert sum(line.startswith("# %%") and "[markdown]" not in line for line in lines) >= 1, name
