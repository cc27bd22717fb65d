# Per-ISA kernel translation units: each is compiled with its own flags and
# explicitly instantiates the kernels for one xsimd architecture.
# (Filled in by the SIMD runtime; see simd/README.md.)
