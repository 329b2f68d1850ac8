"""Output: what people look at.

Owns the figures (`figures`: matplotlib on the Agg canvas, PNG bytes), the browser playback
(`playback`: a meshcat animation as a self-contained HTML page) and the live meshcat server
(`server`). Imports the chain, the simulation's `Trajectory` and the analysis; never the
scenarios, which hand it what to draw through small protocols.
"""
