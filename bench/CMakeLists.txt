# benchmarks come with the kernels issue
