"""Layouts of the kernels' arrays, JIT flags, SIMD decision and SIMD elementary functions.

The lowest layer: it imports nothing else from shipland.
"""
