"""The fused fast path of the semi-implicit loop (private to `exochain.simulation`).

`fused` writes a system's elementwise forces as straight-line code, `stepper` runs the loop
around it. Imported by `exochain.simulation.integrators.semi_implicit` only.
"""
