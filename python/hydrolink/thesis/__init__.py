"""The thesis' own studies on top of the library: Chapter 4's manoeuvres and sweeps
(`studies`), Chapter 5's dampers and roads (`chapter5`), the reproduction report
(`reproduction`), its lost inputs identified from the thesis' numbers (`identification`), the
causes of its gaps checked (`causes`) and its two readings counted (`readings`), the two
fidelities compared (`fidelity`), the full vehicle's layouts
(`layouts`), the design search (`optimization`) and their figures (`figures`).

It imports the library; nothing in the library imports it (tests/python/test_layers.py)."""
