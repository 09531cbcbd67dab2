# Benchmarks: results as CSV under bench/results/ (see README). Not tests.
