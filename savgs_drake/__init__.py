"""savgs-drake: SAVGS controller design and testing on Drake."""

import os

# One BLAS thread in every process that imports savgs_drake before numpy loads its BLAS: a
# multi-threaded BLAS reorders its sums, so a serial study and the dask workers (single-threaded,
# studies/parallel.py) would differ in the last bits (tests/test_parallel.py). Set the variables
# before importing savgs_drake to choose otherwise.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

__version__ = "0.1.0"
