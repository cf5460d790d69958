# Google Benchmark programs (results go to docs/benchmarks.md with machine and command).
