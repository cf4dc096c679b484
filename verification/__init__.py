"""What tests and reports share: manufactured solutions, the extremes table, the paper-claim checks.

Importable from the repository root (the test suite and reports run from there) and installed
with the package."""
