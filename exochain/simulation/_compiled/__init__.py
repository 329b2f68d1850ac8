"""The compiled path of the semi-implicit loop (private to `exochain.simulation`).

`tracer` records arithmetic on symbols (folded, shared), `aba` traces Featherstone's
articulated-body algorithm on it with a model's numbers folded in, `laws` traces the forces,
`codegen` writes the whole run as C, `build` compiles and caches it, `stepper` runs it.
Imported by `exochain.simulation.integrators.compiled_path` only.
"""
