# Benchmark programs: speed and memory are measured here, never asserted in tests.
# Results and the commands that reproduce them are recorded in docs/benchmarks.md.
