"""Comparison studies: metrics, a study runner, datasets and figures.

:func:`growmorph.study.compare.compare` measures many pairs x many methods;
it runs here, on a process pool, or on any :class:`concurrent.futures.Executor`
(a Dask cluster's: :mod:`growmorph.study.cluster`), in chunks of pairs
(:mod:`growmorph.study.rows`, :mod:`growmorph.study.dispatch`), and resumes
from the CSV it keeps while it runs (:mod:`growmorph.study.checkpoint`).
"""
