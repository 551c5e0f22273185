# Google Benchmark programs; each records its figures in docs/benchmarks.md.
