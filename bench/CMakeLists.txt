# solver and tool benchmarks
