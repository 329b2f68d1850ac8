"""Output: what people look at.

Owns the figures (`figures`: matplotlib on the Agg canvas, PNG bytes), the browser playback
(`playback`: a meshcat animation as a self-contained HTML page, laid out by `page_template`,
its colours explained by `legend`), the live meshcat server (`server`), videos (`video`: MP4
or GIF of the chain over its phase plot) and inline playback in notebooks (`notebook`).
Imports the chain, the simulation's `Trajectory` and the analysis; never the scenarios, which
hand it what to draw through small protocols.
"""
