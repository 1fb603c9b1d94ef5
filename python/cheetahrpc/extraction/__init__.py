"""Heuristic extraction (thesis chapter 4, 4.1-4.2 and 4.5): exploration runs of cheetah-run on the sweep engine,
the variable set V from their plan traces, polynomial and sum-of-sines fits of every pair with the weighted R^2
of (4.10), candidate selection, validation on another command pattern with overfit and false-dependency flags,
and the report.  docs/extraction.md describes the method; scripts/extract.py is the command line.

Modules: patterns (command patterns), variables (V from a plan trace), fitting (models and R^2), analysis
(pairs, candidates, verdicts), thesis (the Table 4.1 relations), report (figures, markdown, JSON), pipeline
(the whole run).  Needs numpy, scipy and matplotlib; the runs need the sweep engine's dask and tqdm."""
