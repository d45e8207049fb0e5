# The benchmark tool sht_bench (issue 6).
