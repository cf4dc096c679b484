"""What tests and reports share: manufactured solutions, the extremes table, the paper-claim and
regime checks, and the mutation catalogue with its runner.

Importable from the repository root (the test suite and reports run from there) and installed
with the package."""
